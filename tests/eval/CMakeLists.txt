rpr_add_test(LAYER eval NAME metrics SRCS metrics_test.cpp LINK rpr_eval)
rpr_add_test(LAYER eval NAME retrieval SRCS retrieval_test.cpp LINK rpr_eval)
