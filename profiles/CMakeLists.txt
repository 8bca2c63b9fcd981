# Profiles as data (profiles.def), device caps files (caps/*.toml, read at run time) and the checker.
find_path(TOMLPP_INCLUDE_DIR toml++/toml.h REQUIRED)
add_library(hlslc_profiles STATIC profiles.cpp caps.cpp check.cpp)
hlslc_headers(hlslc_profiles profiles)
target_include_directories(hlslc_profiles PRIVATE ${TOMLPP_INCLUDE_DIR})
target_link_libraries(hlslc_profiles PUBLIC hlslc_isa)
