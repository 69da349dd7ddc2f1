# The command layer: configuration parsing (the one place that sees yaml-cpp) and the rpr
# subcommands. Sits above every library layer.
rpr_add_library(NAME rpr_app
  SRCS cli.cpp config.cpp options_io.cpp pairs_command.cpp
  PUBLIC_LINK rpr_data rpr_geometry rpr_util
  PRIVATE_LINK yaml-cpp spdlog::spdlog CLI11::CLI11 nlohmann_json::nlohmann_json)
