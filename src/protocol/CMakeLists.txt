# Scoring other methods' outputs (rpr score) and the protocol card (rpr compare). Torch-free.
rpr_add_library(NAME rpr_protocol
  SRCS score.cpp score_report.cpp field_metrics.cpp protocol_record.cpp compare.cpp
       compare_schema.cpp compare_protocol.cpp compare_output.cpp
  PUBLIC_LINK rpr_eval rpr_metrics rpr_report rpr_data rpr_geometry rpr_util
  PRIVATE_LINK nlohmann_json::nlohmann_json PkgConfig::LIBZIP)
