# rpr score and rpr compare: the library, and the commands end to end through rpr_app.
rpr_add_tests(LAYER protocol LINK rpr_app rpr_protocol nlohmann_json::nlohmann_json PkgConfig::LIBZIP
  SRCS score_test.cpp compare_test.cpp field_metrics_test.cpp)
