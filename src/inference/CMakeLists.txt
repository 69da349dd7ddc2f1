# Running a model over a dataset's images: image codes, decoded pairs, the relative evaluation
# and relocalization by retrieval + regression. Needs libtorch (rpr_model).
rpr_add_library(NAME rpr_inference
  SRCS evaluate.cpp
  PUBLIC_LINK rpr_eval rpr_model rpr_data rpr_geometry rpr_util)
target_precompile_headers(rpr_inference REUSE_FROM rpr_model)
