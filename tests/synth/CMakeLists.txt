rpr_add_tests(LAYER synth LINK rpr_synth opencv_core opencv_imgcodecs
  SRCS synth_test.cpp synth_corpus_test.cpp synth_paths_test.cpp synth_fields_test.cpp)
