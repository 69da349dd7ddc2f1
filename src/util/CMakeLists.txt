rpr_add_library(NAME rpr_util
  SRCS allocator.cpp blas_threads.cpp cpu_features.cpp files.cpp float_env.cpp gnuplot.cpp npy.cpp parallel.cpp progress.cpp run_lock.cpp text.cpp
  PUBLIC_LINK Threads::Threads ${CMAKE_DL_LIBS})
