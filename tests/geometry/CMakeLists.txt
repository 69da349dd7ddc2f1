rpr_add_test(LAYER geometry NAME rigid3 SRCS rigid3_test.cpp LINK rpr_geometry)
rpr_add_test(LAYER geometry NAME frustum SRCS frustum_test.cpp LINK rpr_geometry)
rpr_add_test(LAYER geometry NAME rotation SRCS rotation_test.cpp LINK rpr_geometry)
rpr_add_test(LAYER geometry NAME camera SRCS camera_test.cpp LINK rpr_geometry)
