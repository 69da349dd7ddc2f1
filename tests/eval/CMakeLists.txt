rpr_add_test(LAYER eval NAME metrics SRCS metrics_test.cpp LINK rpr_eval)
rpr_add_test(LAYER eval NAME retrieval SRCS retrieval_test.cpp LINK rpr_eval)
foreach(name sweep predictions relocalization generalize report)
  rpr_add_test(LAYER eval NAME ${name} SRCS ${name}_test.cpp LINK rpr_eval)
endforeach()
target_link_libraries(eval_predictions_test PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(eval_report_test PRIVATE nlohmann_json::nlohmann_json)
rpr_add_test(LAYER eval NAME score SRCS score_test.cpp LINK rpr_eval PkgConfig::LIBZIP)
# rpr compare: the library, and the command end to end through rpr_app's compare_main.
rpr_add_test(LAYER eval NAME compare SRCS compare_test.cpp
             LINK rpr_app nlohmann_json::nlohmann_json)
# report.html, and the eval report opened in headless Chromium (two runs of ~3 s each).
rpr_add_test(LAYER eval NAME html_report SRCS html_report_test.cpp LINK rpr_eval)
set_tests_properties(eval/html_report PROPERTIES TIMEOUT 180)
if(TARGET rpr_model)
  rpr_add_test(LAYER eval NAME evaluate SRCS evaluate_test.cpp LINK rpr_eval)
  target_precompile_headers(eval_evaluate_test REUSE_FROM rpr_model)
endif()
rpr_add_test(LAYER eval NAME fuzz_regressions SRCS fuzz_regressions_test.cpp LINK rpr_eval PkgConfig::LIBZIP)
