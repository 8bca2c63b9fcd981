cmake_minimum_required(VERSION 3.25)
project(hlslc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(HLSLC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HLSLC_TESTS "Build the tests" ON)
# Warnings are errors for us (scripts/setup.sh and CI turn this on), never for users: a plain
# `cmake -DCMAKE_BUILD_TYPE=Release` must build with any supported compiler, whatever it warns about.
option(HLSLC_WERROR "Treat compiler warnings as errors (developers and CI)" OFF)

# Portable baseline: never -march=native (machines differ between sessions).
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wno-missing-field-initializers)
if(HLSLC_WERROR)
  add_compile_options(-Werror)
endif()
# clang 19 over Debian 12's libstdc++ 12 flags std::stable_sort's own use of the deprecated
# std::get_temporary_buffer (bits/stl_tempbuf.h) at every call site: the library's, not ours.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_compile_options(-Wno-deprecated-declarations)
endif()
# GCC 12 reports false -Wrestrict warnings inside libstdc++'s std::string at -O3 (GCC bug 105329, fixed in 13):
# not a defect of ours, and it would stop a Release build with HLSLC_WERROR.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()

# Each library sees only the headers of the libraries it links: its own folder is staged (as a symbolic link)
# under build/include/<target>/ and that root is its PUBLIC include directory, so the include paths follow the
# target_link_libraries graph. `#include "compiler/ir/ir.h"` from a target that does not link hlslc_ir fails.
function(hlslc_headers target)
  set(root ${PROJECT_BINARY_DIR}/include/${target})
  foreach(dir ${ARGN})
    get_filename_component(parent ${root}/${dir} DIRECTORY)
    file(MAKE_DIRECTORY ${parent})
    if(NOT EXISTS ${root}/${dir})
      file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${dir} ${root}/${dir} SYMBOLIC)
    endif()
  endforeach()
  target_include_directories(${target} PUBLIC ${root})
endfunction()
if(HLSLC_SANITIZE)
  # gcc 12 reports false maybe-uninitialized warnings inside libstdc++ (std::regex) under ASan
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer targets (tests/fuzz, docs/fuzzing.md): clang only; every library is instrumented for coverage and
# built with ASan + UBSan, the targets link libFuzzer's main. Configure with CC=clang-19 CXX=clang++-19.
option(HLSLC_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; instruments the whole build)" OFF)
if(HLSLC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HLSLC_FUZZ needs clang (CC=clang-19 CXX=clang++-19)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(tests/fuzz)
endif()

find_package(fmt REQUIRED)

# Layering (each arrow is an explicit target_link_libraries):
#   hlslc_isa (vm/isa) <- hlslc_profiles <- compiler stages <- hlslc tool
add_subdirectory(vm)
add_subdirectory(profiles)
add_subdirectory(compiler)
include(cmake/package.cmake)  # cmake --install: the hlslc executable and find_package(hlslc) (hlslc_add_shaders)

if(HLSLC_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
