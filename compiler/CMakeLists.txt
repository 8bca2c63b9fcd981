# One library per stage; the links below are the layering.
find_package(nlohmann_json REQUIRED)
add_library(hlslc_support STATIC support/diag.cpp support/sarif.cpp support/files.cpp support/progress.cpp)
hlslc_headers(hlslc_support compiler/support)
target_link_libraries(hlslc_support PUBLIC fmt::fmt PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(hlslc_support PRIVATE HLSLC_VERSION="${PROJECT_VERSION}")

add_library(hlslc_pp STATIC pp/lexer.cpp pp/preprocessor.cpp)
hlslc_headers(hlslc_pp compiler/pp)
target_link_libraries(hlslc_pp PUBLIC hlslc_support)

add_library(hlslc_parse STATIC parse/parser.cpp parse/literals.cpp parse/switch_lower.cpp)
hlslc_headers(hlslc_parse compiler/parse)
target_link_libraries(hlslc_parse PUBLIC hlslc_pp)

add_library(hlslc_ir STATIC ir/ir.cpp ir/verify.cpp)
hlslc_headers(hlslc_ir compiler/ir)
target_link_libraries(hlslc_ir PUBLIC hlslc_support hlslc_isa)

add_library(hlslc_sema STATIC sema/types.cpp sema/lower.cpp sema/lower_flow.cpp sema/lower_expr.cpp sema/intrinsics.cpp sema/intrinsics_math.cpp sema/intrinsics_tex.cpp sema/structured.cpp sema/unroll_loop.cpp
            sema/flow_choice.cpp)
hlslc_headers(hlslc_sema compiler/sema)
target_link_libraries(hlslc_sema PUBLIC hlslc_parse hlslc_ir)

add_library(hlslc_opt STATIC opt/unroll.cpp opt/const_fold.cpp opt/copy_prop.cpp opt/swizzle_fold.cpp opt/cse.cpp opt/dce.cpp opt/store_elim.cpp
            opt/mad_fusion.cpp opt/pow_expand.cpp opt/legalize.cpp opt/select_fold.cpp opt/index_fold.cpp opt/promote.cpp opt/flatten.cpp opt/pipeline.cpp opt/target.cpp)
hlslc_headers(hlslc_opt compiler/opt)
target_link_libraries(hlslc_opt PUBLIC hlslc_ir hlslc_profiles)

add_library(hlslc_codegen STATIC codegen/select.cpp codegen/lanes.cpp codegen/flow.cpp codegen/regalloc.cpp codegen/emit.cpp)
hlslc_headers(hlslc_codegen compiler/codegen)
target_link_libraries(hlslc_codegen PUBLIC hlslc_ir hlslc_profiles)

add_library(hlslc_driver STATIC driver/driver.cpp driver/options.cpp driver/fit.cpp)
hlslc_headers(hlslc_driver compiler/driver)
target_link_libraries(hlslc_driver PUBLIC hlslc_sema hlslc_opt hlslc_codegen PRIVATE nlohmann_json::nlohmann_json)

# The scene layer (compiler/scene): above both the compiler driver (it compiles .fx sources) and the VM (it
# draws with vm/raster). Nothing below it includes it; only the tool and the tests link it. vm/ never includes
# compiler/.
find_package(PNG REQUIRED)
# toml++ is used header-only (without exceptions), so only its headers are needed.
find_path(TOMLPP_INCLUDE_DIR toml++/toml.h REQUIRED)
add_library(hlslc_scene STATIC scene/scene.cpp scene/scene_load.cpp scene/scene_write.cpp scene/math_mesh.cpp
            scene/textures.cpp scene/obj.cpp)
hlslc_headers(hlslc_scene compiler/scene)
target_include_directories(hlslc_scene PRIVATE ${TOMLPP_INCLUDE_DIR})
find_path(TINYOBJ_INCLUDE_DIR tiny_obj_loader.h REQUIRED)
find_library(TINYOBJ_LIBRARY tinyobjloader REQUIRED)
target_include_directories(hlslc_scene PRIVATE ${TINYOBJ_INCLUDE_DIR})
target_link_libraries(hlslc_scene PUBLIC hlslc_driver hlslc_vm PRIVATE PNG::PNG ${TINYOBJ_LIBRARY})

# hlslc trade (compiler/trade): variants of a scene, their cost and their error against a reference render;
# above the scene layer. The tool and a playground server link it.
find_package(nlohmann_json REQUIRED)
add_library(hlslc_trade STATIC trade/trade.cpp trade/plot.cpp trade/sweep.cpp)
hlslc_headers(hlslc_trade compiler/trade)
target_link_libraries(hlslc_trade PUBLIC hlslc_scene nlohmann_json::nlohmann_json)

# Reflection (compiler/reflect, docs/reflection.md): parameters, techniques and constant tables as data and JSON.
add_library(hlslc_reflect STATIC reflect/source.cpp reflect/bytecode.cpp reflect/json.cpp)
hlslc_headers(hlslc_reflect compiler/reflect)
target_link_libraries(hlslc_reflect PUBLIC hlslc_driver hlslc_isa nlohmann_json::nlohmann_json)

# The effect binary (compiler/effect, docs/effects.md): fx_2_0 .fxo writing from the reflected effect, reading
# and listing; above reflection.
add_library(hlslc_effect STATIC effect/states.cpp effect/fxo_write.cpp effect/fxo_read.cpp effect/fxo_list.cpp
            effect/fxlc.cpp effect/fxlc_list.cpp)
hlslc_headers(hlslc_effect compiler/effect)
target_link_libraries(hlslc_effect PUBLIC hlslc_reflect hlslc_isa)

# The playground (compiler/serve, hlslc serve): HTTP with Debian's cpp-httplib (a shared library; its pkg-config
# file carries the feature macros the library was built with), JSON with nlohmann-json. The page
# (compiler/serve/page) is embedded at build time by embed.cmake: no network and no files at run time.
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
set(HLSLC_PAGE_FILES serve/page/index.html serve/page/app.js serve/page/style.css)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/serve_assets.cpp
                   COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/serve_assets.cpp
                           -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/serve/page -P ${CMAKE_CURRENT_SOURCE_DIR}/serve/embed.cmake
                   DEPENDS serve/embed.cmake ${HLSLC_PAGE_FILES}
                   COMMENT "Embedding the playground page")
add_library(hlslc_serve STATIC serve/server.cpp serve/api.cpp serve/controls.cpp ${CMAKE_CURRENT_BINARY_DIR}/serve_assets.cpp)
hlslc_headers(hlslc_serve compiler/serve)
target_link_libraries(hlslc_serve PUBLIC hlslc_driver hlslc_scene
                      PRIVATE hlslc_trade nlohmann_json::nlohmann_json PkgConfig::HTTPLIB Threads::Threads)

# The tool: the top layer. main.cpp dispatches; compile_job.cpp compiles; cmd_*.cpp are the subcommands.
add_executable(hlslc tool/main.cpp tool/compile_job.cpp tool/cmd_batch.cpp tool/cmd_asm.cpp tool/cmd_fit.cpp
               tool/cmd_render.cpp tool/cmd_reflect.cpp tool/cmd_trade.cpp tool/cmd_serve.cpp)
hlslc_headers(hlslc compiler/tool)
target_link_libraries(hlslc PRIVATE hlslc_driver hlslc_scene hlslc_reflect hlslc_effect hlslc_trade hlslc_serve Threads::Threads
                      nlohmann_json::nlohmann_json)
if(TARGET hlslc_jit)
  target_link_libraries(hlslc PRIVATE hlslc_jit)  # hlslc render --jit (HLSLC_JIT=ON)
endif()
set_target_properties(hlslc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
