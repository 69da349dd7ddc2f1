# The synthetic scene renderer (rpr synth): rooms, trajectories, textures, the renderer and the
# 7-Scenes layout writer, and corpora of rooms. Torch-free.
rpr_add_library(NAME rpr_synth
  SRCS synth_options.cpp synth_preview.cpp synth_render.cpp synth_scene.cpp synth_furniture.cpp synth_posters.cpp
       synth_texture.cpp
       synth_trajectory.cpp synth_write.cpp synth_corpus.cpp synth_paths.cpp
  PUBLIC_LINK rpr_data rpr_geometry rpr_util
  PRIVATE_LINK nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs)
