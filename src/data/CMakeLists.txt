rpr_add_library(NAME rpr_data
  SRCS cambridge.cpp dataset.cpp pair_file.cpp pair_mining.cpp pair_stats.cpp pose_list.cpp
       seven_scenes.cpp
       image.cpp pair_loader.cpp depth_overlap.cpp pair_compare.cpp pair_plots.cpp
       synth_options.cpp synth_preview.cpp synth_render.cpp synth_scene.cpp synth_texture.cpp
       synth_trajectory.cpp synth_write.cpp synth_corpus.cpp
  PUBLIC_LINK rpr_geometry rpr_util
  PRIVATE_LINK nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs)
