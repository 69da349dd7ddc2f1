# The model layer: ResNet backbone, Siamese regressor, loss, naive model, checkpoints.
# Headers include torch (but for model_options.h, the option structs), so libtorch is a PUBLIC
# dependency. The torch headers dominate the compile time: one precompiled header serves this
# library and the model tests (cmake/Helpers.cmake skips it for files that include no torch).
rpr_add_library(NAME rpr_model
  SRCS backbone.cpp checkpoint.cpp loss.cpp model.cpp model_options.cpp naive_model.cpp pretrained.cpp
       rpr_model.cpp
  PUBLIC_LINK rpr_geometry rpr_util ${TORCH_LIBRARIES}
  PRIVATE_LINK rpr_data nlohmann_json::nlohmann_json)
target_precompile_headers(rpr_model PRIVATE <torch/torch.h>)
rpr_skip_pch_without_torch(rpr_model)
rpr_unity_build(rpr_model 4)
