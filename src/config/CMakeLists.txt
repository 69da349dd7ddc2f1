# The configuration layer: YAML files and --set overrides (the one place that sees yaml-cpp), the
# key registry, and the readers that fill each component's options struct.
# rpr_config is torch-free; rpr_config_train reads the model and training sections onto the
# torch layers' option structs and exists only where they are built. Two targets in one room, so
# that neither's sources depend on a build option.
rpr_add_library(NAME rpr_config
  SRCS config.cpp config_keys.cpp options_io.cpp
  PUBLIC_LINK rpr_eval rpr_synth rpr_data rpr_geometry rpr_util
  PRIVATE_LINK yaml-cpp)
if(RPR_WITH_TORCH)
  rpr_add_library(NAME rpr_config_train
    SRCS train_options_io.cpp
    PUBLIC_LINK rpr_config rpr_train rpr_model
    PRIVATE_LINK yaml-cpp)
endif()
