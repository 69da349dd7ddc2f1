# The metrics of SPEC section 6 (per-pair errors, MAPE / MASE / MAPSE, subspace diameter) and the
# sweep over overlap thresholds with its AUC. Torch-free; training and evaluation both use it.
rpr_add_library(NAME rpr_metrics
  SRCS metrics.cpp sweep.cpp
  PUBLIC_LINK rpr_data rpr_geometry rpr_util)
