# Evaluation: metrics and retrieval (torch-free; FAISS optional).
rpr_add_library(NAME rpr_eval
  SRCS metrics.cpp retrieval.cpp sweep.cpp predictions.cpp relocalization.cpp generalize.cpp
       report_writer.cpp sweep_report.cpp eval_report.cpp reloc_report.cpp generalize_report.cpp
       eval_options.cpp pose_file.cpp score.cpp score_report.cpp compare.cpp
  PUBLIC_LINK rpr_data rpr_geometry rpr_util
  PRIVATE_LINK nlohmann_json::nlohmann_json PkgConfig::LIBZIP)
# report.md -> report.html (eval/report_writer.cpp).
target_include_directories(rpr_eval PRIVATE ${RPR_CMARK_GFM_INCLUDE_DIR})
target_link_libraries(rpr_eval PRIVATE ${RPR_CMARK_GFM_EXTENSIONS} ${RPR_CMARK_GFM})
if(RPR_WITH_FAISS)
  target_link_libraries(rpr_eval PRIVATE faiss)
  target_compile_definitions(rpr_eval PRIVATE RPR_WITH_FAISS)
endif()
# Evaluation on images (descriptors, decoder, relocalization) needs the model layer.
if(TARGET rpr_model)
  target_sources(rpr_eval PRIVATE evaluate.cpp)
  target_link_libraries(rpr_eval PUBLIC rpr_model)
endif()
