# The commands: flag parsing, one call into a library, printing. Sits above every library room.
rpr_add_library(NAME rpr_app
  SRCS cli.cpp command_keys.cpp pairs_command.cpp synth_command.cpp compare_command.cpp
  PUBLIC_LINK rpr_config rpr_protocol rpr_eval rpr_synth rpr_data rpr_geometry rpr_util
  PRIVATE_LINK spdlog::spdlog CLI11::CLI11 nlohmann_json::nlohmann_json)
# rpr train, export, eval, reloc, generalize and score where the torch rooms are built.
if(RPR_WITH_TORCH)
  target_sources(rpr_app PRIVATE train_command.cpp export_command.cpp eval_common.cpp
                                 eval_command.cpp reloc_command.cpp generalize_command.cpp
                                 score_command.cpp)
  target_link_libraries(rpr_app PUBLIC rpr_config_train rpr_inference rpr_train)
  target_compile_definitions(rpr_app PUBLIC RPR_WITH_TRAIN RPR_WITH_EVAL)
endif()
# Every command includes CLI11 and spdlog, and some the torch headers: one precompiled header for
# the commands that include torch (CLI11's header alone takes several seconds per file); the
# others compile without it, as loading the torch header costs more than parsing CLI11. Without
# the torch rooms, one of CLI11 and spdlog for all.
if(RPR_WITH_TORCH)
  target_precompile_headers(rpr_app PRIVATE <torch/torch.h> <CLI/CLI.hpp> <spdlog/spdlog.h>)
  rpr_skip_pch_without_torch(rpr_app)
else()
  target_precompile_headers(rpr_app PRIVATE <CLI/CLI.hpp> <spdlog/spdlog.h>)
endif()
if(RPR_WITH_TORCH AND RPR_UNITY)
  # The torch commands compile as two unity files of three: the torch, json and CLI11 code they
  # share is instantiated once per group instead of once per file.
  set_target_properties(rpr_app PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  set_source_files_properties(eval_common.cpp eval_command.cpp reloc_command.cpp
                              TARGET_DIRECTORY rpr_app PROPERTIES UNITY_GROUP evaluation)
  set_source_files_properties(score_command.cpp train_command.cpp export_command.cpp
                              TARGET_DIRECTORY rpr_app PROPERTIES UNITY_GROUP training)
endif()
