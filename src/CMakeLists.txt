# One library per room, listed bottom to top; a room links only to the rooms listed before it
# (README.md, Layout):
#   util -> geometry -> data -> synth -> report -> metrics -> model -> train -> eval
#        -> inference -> protocol -> config -> app -> tools/rpr
# model, train and inference need libtorch; RPR_WITH_TORCH=OFF builds every other room (the
# sanitizer build), each with the same sources either way.
add_subdirectory(util)
add_subdirectory(geometry)
add_subdirectory(data)
add_subdirectory(synth)
add_subdirectory(report)
add_subdirectory(metrics)
if(RPR_WITH_TORCH)
  add_subdirectory(model)
  add_subdirectory(train)
endif()
add_subdirectory(eval)
if(RPR_WITH_TORCH)
  add_subdirectory(inference)
endif()
add_subdirectory(protocol)
add_subdirectory(config)
add_subdirectory(app)
