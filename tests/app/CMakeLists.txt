rpr_add_test(LAYER app NAME config SRCS config_test.cpp LINK rpr_app)
rpr_add_test(LAYER app NAME cli SRCS cli_test.cpp LINK rpr_app)
rpr_add_test(LAYER app NAME synth_command SRCS synth_command_test.cpp LINK rpr_app)
rpr_add_test(LAYER app NAME pairs_depth SRCS pairs_depth_test.cpp LINK rpr_app opencv_core opencv_imgcodecs)
if(TARGET rpr_train AND TARGET rpr_model)
  rpr_add_test(LAYER app NAME eval_command SRCS eval_command_test.cpp
               LINK rpr_app nlohmann_json::nlohmann_json)
  target_precompile_headers(app_eval_command_test REUSE_FROM rpr_model)
endif()
