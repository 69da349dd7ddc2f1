rpr_add_test(LAYER app NAME config SRCS config_test.cpp LINK rpr_app)
rpr_add_test(LAYER app NAME cli SRCS cli_test.cpp LINK rpr_app)
rpr_add_test(LAYER app NAME synth_command SRCS synth_command_test.cpp LINK rpr_app)
rpr_add_test(LAYER app NAME pairs_depth SRCS pairs_depth_test.cpp LINK rpr_app opencv_core opencv_imgcodecs)
