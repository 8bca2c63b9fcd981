add_library(hlslc_profiles STATIC profiles.cpp)
target_include_directories(hlslc_profiles PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hlslc_profiles PUBLIC hlslc_isa)
