# Scoring other methods' outputs (rpr score) and the protocol card (rpr compare). Torch-free.
rpr_add_library(NAME rpr_protocol
  SRCS score.cpp score_relative.cpp score_absolute.cpp score_report.cpp field_metrics.cpp protocol_record.cpp compare.cpp
       compare_schema.cpp compare_protocol.cpp compare_output.cpp
  PUBLIC_LINK rpr_eval rpr_metrics rpr_report rpr_data rpr_geometry rpr_util
  PRIVATE_LINK nlohmann_json::nlohmann_json PkgConfig::LIBZIP)
# The VCRE loop (vcre_px) vectorises only when sqrt need not set errno (its argument is a sum of
# squares, never negative): the results are the same.
set_source_files_properties(field_metrics.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
