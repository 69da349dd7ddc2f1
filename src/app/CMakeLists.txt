# The command layer: configuration parsing (the one place that sees yaml-cpp) and the rpr
# subcommands. Sits above every library layer.
rpr_add_library(NAME rpr_app
  SRCS cli.cpp command_keys.cpp config.cpp config_keys.cpp options_io.cpp pairs_command.cpp synth_command.cpp compare_command.cpp
  PUBLIC_LINK rpr_eval rpr_data rpr_geometry rpr_util
  PRIVATE_LINK yaml-cpp spdlog::spdlog CLI11::CLI11 nlohmann_json::nlohmann_json)
# rpr train (and its torch-side option readers) when the training layer is built.
if(TARGET rpr_train)
  target_sources(rpr_app PRIVATE train_command.cpp train_options_io.cpp export_command.cpp)
  target_link_libraries(rpr_app PUBLIC rpr_train)
  target_compile_definitions(rpr_app PUBLIC RPR_WITH_TRAIN)
endif()
# rpr eval, reloc and generalize: the evaluation drivers need the model and training layers.
if(TARGET rpr_train AND TARGET rpr_model)
  target_sources(rpr_app PRIVATE eval_common.cpp eval_command.cpp reloc_command.cpp
                                 generalize_command.cpp
                                 score_command.cpp)
  target_compile_definitions(rpr_app PUBLIC RPR_WITH_EVAL)
endif()
