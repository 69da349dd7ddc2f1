# Shared test main: seeds every RNG before each test (COLMAP's PRNG listener).
add_library(rpr_test_main STATIC test_main.cpp test_util.cpp)
target_include_directories(rpr_test_main PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(rpr_test_main PUBLIC GTest::gtest GTest::gmock rpr_geometry rpr_util)
rpr_apply_common(rpr_test_main)
target_compile_definitions(rpr_test_main PRIVATE RPR_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")

# One test executable per room, in the rooms' order (src/CMakeLists.txt).
add_subdirectory(util)
add_subdirectory(geometry)
add_subdirectory(data)
add_subdirectory(synth)
add_subdirectory(metrics)
add_subdirectory(eval)
add_subdirectory(protocol)
add_subdirectory(config)
add_subdirectory(app)
if(RPR_WITH_TORCH)
  add_subdirectory(model)
  add_subdirectory(inference)
  add_subdirectory(train)
endif()

# The docs check (scripts/check_docs.sh) rejects a fixture with a broken command, flag, link,
# anchor and key, and passes a good one (needs the full rpr binary: every subcommand).
if(RPR_WITH_TORCH)
  add_test(NAME docs/check_docs_self_test
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_docs.sh --self-test)
  set_tests_properties(docs/check_docs_self_test PROPERTIES ENVIRONMENT "RPR=$<TARGET_FILE:rpr>")
endif()
