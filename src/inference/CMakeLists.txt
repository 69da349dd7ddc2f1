# Running a model over a dataset's images: image codes, decoded pairs, the relative evaluation
# and relocalization by retrieval + regression. Needs libtorch (rpr_model).
# Also the drivers' shared steps and rpr generalize's pipeline (it trains row models: rpr_train).
rpr_add_library(NAME rpr_inference
  SRCS driver_support.cpp evaluate.cpp generalize_run.cpp
  PUBLIC_LINK rpr_train rpr_eval rpr_model rpr_synth rpr_data rpr_geometry rpr_util
  PRIVATE_LINK spdlog::spdlog)
# rpr_train's precompiled header: built with spdlog's definitions, as this target compiles.
target_precompile_headers(rpr_inference REUSE_FROM rpr_train)
rpr_skip_pch_without_torch(rpr_inference)
rpr_unity_build(rpr_inference 4)
