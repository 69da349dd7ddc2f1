# Model tests; they reuse rpr_model's precompiled torch header.
foreach(name backbone checkpoint decoder loss naive_model pretrained rpr_model fuzz_regressions
             shipped_model)
  rpr_add_test(LAYER model NAME ${name} SRCS ${name}_test.cpp LINK rpr_model)
  target_precompile_headers(model_${name}_test REUSE_FROM rpr_model)
endforeach()
