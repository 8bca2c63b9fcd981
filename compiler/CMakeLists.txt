# One library per stage; the links below are the layering.
add_library(hlslc_support STATIC support/diag.cpp support/files.cpp)
target_include_directories(hlslc_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hlslc_support PUBLIC fmt::fmt)

add_library(hlslc_pp STATIC pp/lexer.cpp pp/preprocessor.cpp)
target_link_libraries(hlslc_pp PUBLIC hlslc_support)

add_library(hlslc_parse STATIC parse/parser.cpp)
target_link_libraries(hlslc_parse PUBLIC hlslc_pp)

add_library(hlslc_ir STATIC ir/ir.cpp)
target_link_libraries(hlslc_ir PUBLIC hlslc_support hlslc_isa)

add_library(hlslc_sema STATIC sema/types.cpp sema/lower.cpp sema/lower_expr.cpp sema/intrinsics.cpp)
target_link_libraries(hlslc_sema PUBLIC hlslc_parse hlslc_ir)

add_library(hlslc_opt STATIC opt/const_fold.cpp opt/copy_prop.cpp opt/swizzle_fold.cpp opt/cse.cpp opt/dce.cpp
            opt/mad_fusion.cpp opt/pow_expand.cpp opt/legalize.cpp opt/pipeline.cpp)
target_link_libraries(hlslc_opt PUBLIC hlslc_ir hlslc_profiles)

add_library(hlslc_codegen STATIC codegen/select.cpp codegen/regalloc.cpp codegen/emit.cpp)
target_link_libraries(hlslc_codegen PUBLIC hlslc_ir hlslc_profiles)

add_library(hlslc_driver STATIC driver/driver.cpp driver/options.cpp driver/fit.cpp)
target_link_libraries(hlslc_driver PUBLIC hlslc_sema hlslc_opt hlslc_codegen)

add_executable(hlslc tool/main.cpp)
target_link_libraries(hlslc PRIVATE hlslc_driver)
set_target_properties(hlslc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Scenes for the virtual GPU: composes the compiler (for sources) with the VM (vm/ never includes compiler/).
find_package(PNG REQUIRED)
# toml++ is used header-only (without exceptions), so only its headers are needed.
find_path(TOMLPP_INCLUDE_DIR toml++/toml.h REQUIRED)
add_library(hlslc_render STATIC render/render.cpp render/math_mesh.cpp render/textures.cpp render/obj.cpp)
target_include_directories(hlslc_render PRIVATE ${TOMLPP_INCLUDE_DIR})
find_path(TINYOBJ_INCLUDE_DIR tiny_obj_loader.h REQUIRED)
find_library(TINYOBJ_LIBRARY tinyobjloader REQUIRED)
target_include_directories(hlslc_render PRIVATE ${TINYOBJ_INCLUDE_DIR})
target_link_libraries(hlslc_render PUBLIC hlslc_driver hlslc_vm PRIVATE PNG::PNG ${TINYOBJ_LIBRARY})
target_link_libraries(hlslc PRIVATE hlslc_render)
