# hlslc_add_shaders(<target> SOURCES <file>... PROFILE <profile> [ENTRY <name>] [DEFINES <A=1> <B>...]
#                   [INCLUDE_DIRS <dir>...] [HEADER] [SUFFIX <text>] [OUTPUT_DIR <dir>] [OPTIONS <arg>...]
#                   [OUTPUT_VARIABLE <var>])
#
# Compiles each source with hlslc at build time, for <target>:
#   HEADER    a C header <stem><SUFFIX>.h (hlslc /Fh) whose array is named g_<stem><SUFFIX> (/Vn), made a C
#             identifier (characters other than letters, digits and _ become _); OUTPUT_DIR is added to the
#             target's include directories, so `#include "<stem><SUFFIX>.h"` works.
#   otherwise the bytecode <stem><SUFFIX>.cso (hlslc /Fo).
# <stem> is the file name without its last extension (tint.ps.hlsl -> tint.ps). OUTPUT_DIR defaults to
# ${CMAKE_CURRENT_BINARY_DIR}/hlslc/<target>; OUTPUT_VARIABLE receives the list of generated files. ENTRY
# defaults to main; OPTIONS are passed to hlslc as they are (e.g. -O3 -Zpr -WX). The outputs are sources of
# <target>, so they are built before it. Each command writes a depfile (-MD), so editing any file a shader
# #includes rebuilds exactly that shader (Ninja; Makefiles with CMake 3.20 or later).
include_guard(GLOBAL)
if(POLICY CMP0116)
  cmake_policy(SET CMP0116 NEW)  # depfile paths relative to the current binary directory
endif()

function(hlslc_add_shaders target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "HEADER" "ENTRY;PROFILE;OUTPUT_DIR;SUFFIX;OUTPUT_VARIABLE"
                        "SOURCES;DEFINES;INCLUDE_DIRS;OPTIONS")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "hlslc_add_shaders: unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT TARGET ${target})
    message(FATAL_ERROR "hlslc_add_shaders: '${target}' is not a target")
  endif()
  if(NOT arg_SOURCES)
    message(FATAL_ERROR "hlslc_add_shaders: no SOURCES")
  endif()
  if(NOT arg_PROFILE)
    message(FATAL_ERROR "hlslc_add_shaders: PROFILE is required (e.g. PROFILE ps_2_0)")
  endif()
  if(NOT arg_ENTRY)
    set(arg_ENTRY main)
  endif()
  if(NOT arg_OUTPUT_DIR)
    set(arg_OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/hlslc/${target})
  endif()
  get_filename_component(dir "${arg_OUTPUT_DIR}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
  set(flags -nologo -T ${arg_PROFILE} -E ${arg_ENTRY})
  foreach(d IN LISTS arg_DEFINES)
    list(APPEND flags -D ${d})
  endforeach()
  foreach(i IN LISTS arg_INCLUDE_DIRS)
    get_filename_component(i "${i}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    list(APPEND flags -I ${i})
  endforeach()
  list(APPEND flags ${arg_OPTIONS})
  set(outputs "")
  foreach(src IN LISTS arg_SOURCES)
    get_filename_component(abs "${src}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    get_filename_component(stem "${src}" NAME_WLE)
    set(stem "${stem}${arg_SUFFIX}")
    if(arg_HEADER)
      set(out ${dir}/${stem}.h)
      string(MAKE_C_IDENTIFIER "g_${stem}" var)
      set(write -Fh ${out} -Vn ${var})
    else()
      set(out ${dir}/${stem}.cso)
      set(write -Fo ${out})
    endif()
    file(RELATIVE_PATH shown "${CMAKE_BINARY_DIR}" "${out}")
    add_custom_command(OUTPUT ${out}
                       COMMAND hlslc::hlslc ${flags} ${write} -MD -MF ${out}.d ${abs}
                       MAIN_DEPENDENCY ${abs}
                       DEPENDS hlslc::hlslc
                       DEPFILE ${out}.d
                       COMMENT "hlslc ${shown} (${arg_PROFILE} ${arg_ENTRY})"
                       VERBATIM)
    list(APPEND outputs ${out})
  endforeach()
  file(MAKE_DIRECTORY ${dir})
  target_sources(${target} PRIVATE ${outputs})
  if(arg_HEADER)
    target_include_directories(${target} PRIVATE ${dir})
  endif()
  if(arg_OUTPUT_VARIABLE)
    set(${arg_OUTPUT_VARIABLE} ${outputs} PARENT_SCOPE)
  endif()
endfunction()
