rpr_add_tests(LAYER util LINK rpr_util
  SRCS text_test.cpp files_test.cpp run_lock_test.cpp allocator_test.cpp float_env_test.cpp
       cpu_features_test.cpp install_paths_test.cpp progress_test.cpp)
