rpr_add_test(LAYER app NAME config SRCS config_test.cpp LINK rpr_app)
rpr_add_test(LAYER app NAME cli SRCS cli_test.cpp LINK rpr_app)
