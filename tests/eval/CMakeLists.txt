rpr_add_test(LAYER eval NAME metrics SRCS metrics_test.cpp LINK rpr_eval)
