# Model tests; they reuse rpr_model's precompiled torch header.
rpr_add_tests(LAYER model LINK rpr_model
  SRCS backbone_test.cpp checkpoint_test.cpp decoder_test.cpp loss_test.cpp naive_model_test.cpp
       pretrained_test.cpp rpr_model_test.cpp fuzz_regressions_test.cpp shipped_model_test.cpp)
target_precompile_headers(model_tests REUSE_FROM rpr_model)
rpr_skip_pch_without_torch(model_tests)
rpr_unity_build(model_tests 4)
