rpr_add_tests(LAYER inference LINK rpr_inference rpr_synth SRCS evaluate_test.cpp)
target_precompile_headers(inference_tests REUSE_FROM rpr_model)
