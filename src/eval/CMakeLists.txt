# Evaluation without the network: retrieval (FAISS optional), relocalization maths, per-pair
# prediction files, generalization tables, eval options, and the eval / reloc / generalize
# reports. Torch-free.
rpr_add_library(NAME rpr_eval
  SRCS retrieval.cpp predictions.cpp relocalization.cpp generalize.cpp sweep_report.cpp
       eval_report.cpp reloc_report.cpp generalize_report.cpp eval_options.cpp calibration_report.cpp
  PUBLIC_LINK rpr_metrics rpr_report rpr_data rpr_geometry rpr_util
  PRIVATE_LINK nlohmann_json::nlohmann_json)
if(RPR_WITH_FAISS)
  target_link_libraries(rpr_eval PRIVATE faiss)
  target_compile_definitions(rpr_eval PRIVATE RPR_WITH_FAISS)
endif()
