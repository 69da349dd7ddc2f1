rpr_add_library(NAME rpr_util
  SRCS allocator.cpp blas_threads.cpp cpu_features.cpp files.cpp float_env.cpp gnuplot.cpp install_paths.cpp npy.cpp parallel.cpp progress.cpp run_lock.cpp text.cpp
  PUBLIC_LINK Threads::Threads ${CMAKE_DL_LIBS})
# A build tree's rpr finds the shipped configs and model in its source tree (util/install_paths.h).
set_source_files_properties(install_paths.cpp PROPERTIES
  COMPILE_DEFINITIONS "RPR_SOURCE_TREE=\"${PROJECT_SOURCE_DIR}\"")
