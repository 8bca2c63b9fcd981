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

# Portable baseline: never -march=native (machines differ between sessions).
add_compile_options(-Wall -Wextra -Wpedantic -Werror -Wshadow -Wno-missing-field-initializers)
if(HLSLC_SANITIZE)
  # gcc 12 reports false maybe-uninitialized warnings inside libstdc++ (std::regex) under ASan
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(fmt REQUIRED)

# Layering (each arrow is an explicit target_link_libraries):
#   hlslc_isa (vm/isa) <- hlslc_profiles <- compiler stages <- hlslc tool
add_subdirectory(vm)
add_subdirectory(profiles)
add_subdirectory(compiler)

if(HLSLC_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
