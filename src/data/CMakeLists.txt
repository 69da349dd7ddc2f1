rpr_add_library(NAME rpr_data
  SRCS cambridge.cpp dataset.cpp pair_file.cpp pair_mining.cpp pair_stats.cpp pose_list.cpp
       seven_scenes.cpp
  PUBLIC_LINK rpr_geometry rpr_util
  PRIVATE_LINK nlohmann_json::nlohmann_json)
