# Profiles as data (profiles.def), device caps files (caps/*.toml, read at run time) and the checker.
find_path(TOMLPP_INCLUDE_DIR toml++/toml.h REQUIRED)
add_library(hlslc_profiles STATIC profiles.cpp caps.cpp check.cpp)
target_include_directories(hlslc_profiles PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${TOMLPP_INCLUDE_DIR})
target_link_libraries(hlslc_profiles PUBLIC hlslc_isa)
