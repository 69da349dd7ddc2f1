rpr_add_library(NAME rpr_geometry
  SRCS camera.cpp frustum.cpp rigid3.cpp rotation.cpp
  PUBLIC_LINK rpr_util Eigen3::Eigen)
