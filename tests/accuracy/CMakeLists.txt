# hlslc_accuracy (docs/accuracy.md): the VM's arithmetic against MPFR. Optional: without MPFR (libmpfr-dev) the
# tool and its test are skipped; nothing else needs it.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(MPFR QUIET IMPORTED_TARGET mpfr)
endif()
find_package(nlohmann_json QUIET)
if(NOT MPFR_FOUND OR NOT nlohmann_json_FOUND)
  message(STATUS "MPFR (libmpfr-dev) or nlohmann-json not found: hlslc_accuracy and the 'accuracy' test are skipped")
  return()
endif()
add_executable(hlslc_accuracy main.cpp ops.cpp formats.cpp bounds.cpp)
target_link_libraries(hlslc_accuracy PRIVATE hlslc_vm hlslc_isa PkgConfig::MPFR nlohmann_json::nlohmann_json)
# A small sample count: every op, domain and model with its bound, and the special-value rules (seconds, also
# under ASan). scripts/accuracy.sh runs the full count and regenerates docs/accuracy.md.
add_test(NAME accuracy COMMAND hlslc_accuracy --check --samples 512)
