# Training tests; train_command drives `rpr train` through the app layer.
# rpr_train's precompiled header was built with spdlog's definitions (SPDLOG_FMT_EXTERNAL);
# without them GCC rejects it (-Winvalid-pch) and recompiles the torch headers per file.
rpr_add_tests(LAYER train LINK rpr_app rpr_train spdlog::spdlog
  SRCS trainer_test.cpp trainer_state_test.cpp distributed_test.cpp train_command_test.cpp)
target_precompile_headers(train_tests REUSE_FROM rpr_train)
rpr_skip_pch_without_torch(train_tests)
rpr_unity_build(train_tests 4)
