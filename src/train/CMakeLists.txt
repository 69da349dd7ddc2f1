# The training layer: options, train/validation pairs, the trainer (checkpoints, resume) and
# distributed data-parallel on c10d (ProcessGroupGloo, when the libgloo-dev headers exist).
rpr_add_library(NAME rpr_train
  SRCS compute_policy.cpp csv_log.cpp distributed.cpp lr_schedule.cpp train_data.cpp train_options.cpp
       train_setup.cpp
       run_status.cpp trainer.cpp trainer_state.cpp
  PUBLIC_LINK rpr_model rpr_metrics rpr_data rpr_geometry rpr_util ${TORCH_LIBRARIES}
  PRIVATE_LINK spdlog::spdlog)
target_precompile_headers(rpr_train PRIVATE <torch/torch.h>)
rpr_skip_pch_without_torch(rpr_train)
if(RPR_GLOO_INCLUDE_DIR)
  # ProcessGroupGloo.hpp compiles only with USE_C10D_GLOO; only distributed.cpp includes it.
  set_source_files_properties(distributed.cpp PROPERTIES
    COMPILE_DEFINITIONS "USE_C10D_GLOO;RPR_WITH_GLOO" SKIP_PRECOMPILE_HEADERS ON)
  target_include_directories(rpr_train PRIVATE ${RPR_GLOO_INCLUDE_DIR})
endif()
rpr_unity_build(rpr_train 4)
