# Some reader tests read a synthetic scene written by rpr_synth (the fixture of every image path).
rpr_add_tests(LAYER data LINK rpr_data rpr_synth opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json
  SRCS dataset_test.cpp reader_errors_test.cpp pair_file_test.cpp pair_mining_test.cpp pair_mining_reference_test.cpp
       image_test.cpp pair_loader_test.cpp depth_overlap_test.cpp pair_compare_test.cpp
       fuzz_regressions_test.cpp pose_line_test.cpp pair_calibrate_test.cpp)
rpr_unity_build(data_tests 4)
