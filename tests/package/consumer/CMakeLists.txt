# A project that uses an installed hlslc: find_package(hlslc) and hlslc_add_shaders (tests/package/run.py).
cmake_minimum_required(VERSION 3.20)
project(consumer LANGUAGES CXX)
find_package(hlslc 0.1 REQUIRED)

add_executable(consumer main.cpp)
# Headers: tint.h (g_tint) and plain.h (g_plain), found through the include directory the function adds.
hlslc_add_shaders(consumer SOURCES shaders/tint.hlsl ENTRY main PROFILE ps_2_0 DEFINES SCALE=2 HEADER)
hlslc_add_shaders(consumer SOURCES shaders/plain.hlsl ENTRY VS PROFILE vs_2_0 HEADER)
# An object file: tint_ps30.cso.
hlslc_add_shaders(consumer SOURCES shaders/tint.hlsl PROFILE ps_3_0 DEFINES SCALE=3 SUFFIX _ps30
                  OUTPUT_VARIABLE objects)
target_compile_definitions(consumer PRIVATE TINT_PS30="${objects}")
