set(app_tests cli_test.cpp synth_command_test.cpp pairs_depth_test.cpp output_lock_test.cpp
              fuzz_regressions_test.cpp pairs_calibrate_test.cpp)
if(RPR_WITH_TORCH)
  list(APPEND app_tests eval_command_test.cpp)
endif()
rpr_add_tests(LAYER app LINK rpr_app opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json
  SRCS ${app_tests})
if(RPR_WITH_TORCH)
  target_precompile_headers(app_tests REUSE_FROM rpr_model)
  rpr_skip_pch_without_torch(app_tests)
endif()
rpr_unity_build(app_tests 4)
