# Shared test main: seeds every RNG before each test (COLMAP's PRNG listener).
add_library(rpr_test_main STATIC test_main.cpp test_util.cpp)
target_include_directories(rpr_test_main PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(rpr_test_main PUBLIC GTest::gtest GTest::gmock rpr_geometry rpr_util)
rpr_apply_common(rpr_test_main)
target_compile_definitions(rpr_test_main PRIVATE RPR_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")

add_subdirectory(util)
add_subdirectory(geometry)
add_subdirectory(data)
if(TARGET rpr_app)
  add_subdirectory(app)
endif()
