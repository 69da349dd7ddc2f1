# Training tests; they reuse rpr_train's precompiled torch header. train_command drives
# `rpr train` through the app layer.
foreach(name trainer distributed)
  rpr_add_test(LAYER train NAME ${name} SRCS ${name}_test.cpp LINK rpr_train)
  # rpr_train's precompiled header was built with spdlog's definitions (SPDLOG_FMT_EXTERNAL);
  # without them GCC rejects it (-Winvalid-pch) and recompiles the torch headers per file.
  target_link_libraries(train_${name}_test PRIVATE spdlog::spdlog)
  target_precompile_headers(train_${name}_test REUSE_FROM rpr_train)
endforeach()
if(TARGET rpr_app)
  rpr_add_test(LAYER train NAME train_command SRCS train_command_test.cpp LINK rpr_app)
endif()
