rpr_add_tests(LAYER metrics LINK rpr_metrics SRCS metrics_test.cpp sweep_test.cpp)
