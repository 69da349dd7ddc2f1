# report.html and the eval report opened in headless Chromium (html_report: two runs of ~3 s).
rpr_add_tests(LAYER eval LINK rpr_eval nlohmann_json::nlohmann_json PkgConfig::LIBZIP
  SRCS retrieval_test.cpp predictions_test.cpp relocalization_test.cpp generalize_test.cpp
       report_test.cpp html_report_test.cpp fuzz_regressions_test.cpp)
set_tests_properties(eval/html_report PROPERTIES TIMEOUT 180)
rpr_unity_build(eval_tests 4)
