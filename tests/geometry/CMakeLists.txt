rpr_add_tests(LAYER geometry LINK rpr_geometry
  SRCS rigid3_test.cpp frustum_test.cpp rotation_test.cpp camera_test.cpp vector_angle_test.cpp)
