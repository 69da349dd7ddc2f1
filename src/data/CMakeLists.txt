# Datasets (7-Scenes, Cambridge, pose lists, pose files), pair mining and pair files, images and
# the pair loader. Torch-free.
rpr_add_library(NAME rpr_data
  SRCS cambridge.cpp dataset.cpp pair_file.cpp pair_mining.cpp pair_stats.cpp pose_file.cpp
       pose_line.cpp pose_list.cpp seven_scenes.cpp
       image.cpp pair_loader.cpp depth_overlap.cpp pair_compare.cpp pair_plots.cpp pair_calibrate.cpp
  PUBLIC_LINK rpr_geometry rpr_util
  PRIVATE_LINK nlohmann_json::nlohmann_json PkgConfig::LIBZIP opencv_core opencv_imgproc opencv_imgcodecs)
