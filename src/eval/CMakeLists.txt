# Evaluation: metrics (torch-free).
rpr_add_library(NAME rpr_eval
  SRCS metrics.cpp
  PUBLIC_LINK rpr_data rpr_geometry rpr_util)
