# rpr score and rpr compare: the library, and the commands end to end through rpr_app.
set(protocol_tests score_test.cpp compare_test.cpp field_metrics_test.cpp)
if(RPR_WITH_TORCH)
  list(APPEND protocol_tests score_reloc_test.cpp)  # rpr reloc's poses scored end to end
endif()
rpr_add_tests(LAYER protocol LINK rpr_app rpr_protocol nlohmann_json::nlohmann_json PkgConfig::LIBZIP
  SRCS ${protocol_tests})
rpr_unity_build(protocol_tests 4)
