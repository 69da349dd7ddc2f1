# config_keys checks that every reader, the torch layers' included, reads only declared keys.
set(config_tests config_test.cpp)
if(RPR_WITH_TORCH)
  list(APPEND config_tests config_keys_test.cpp)
endif()
rpr_add_tests(LAYER config LINK rpr_app SRCS ${config_tests})
if(RPR_WITH_TORCH)
  target_precompile_headers(config_tests REUSE_FROM rpr_model)
endif()
