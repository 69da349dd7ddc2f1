# libFuzzer harnesses, one per parser (RPR_FUZZ=ON, clang; scripts/fuzz.sh builds and runs them).
# The libraries are built with -fsanitize=fuzzer-no-link (the kernels in coverage_kernels.txt
# without comparison tracing) plus ASan and UBSan (cmake/Helpers.cmake, RPR_FUZZ implies
# RPR_SANITIZE); each harness links libFuzzer's main with -fsanitize=fuzzer.

add_library(rpr_fuzz_util STATIC fuzz_util.cpp)
target_link_libraries(rpr_fuzz_util PUBLIC rpr_util)
target_include_directories(rpr_fuzz_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
rpr_apply_common(rpr_fuzz_util)
rpr_apply_fuzz_coverage(rpr_fuzz_util)  # the harnesses' shared checks are part of what they explore

# rpr_add_fuzzer(NAME intrinsics LINK rpr_data) builds intrinsics_fuzzer from
# intrinsics_fuzzer.cpp.
function(rpr_add_fuzzer)
  cmake_parse_arguments(ARG "" "NAME" "LINK" ${ARGN})
  set(target ${ARG_NAME}_fuzzer)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE ${ARG_LINK} rpr_fuzz_util)
  rpr_apply_common(${target})
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endfunction()

rpr_add_fuzzer(NAME seven_scenes_pose LINK rpr_data)
rpr_add_fuzzer(NAME seven_scenes_split LINK rpr_data)
rpr_add_fuzzer(NAME intrinsics LINK rpr_data)
rpr_add_fuzzer(NAME cambridge LINK rpr_data)
rpr_add_fuzzer(NAME pose_list LINK rpr_data)
rpr_add_fuzzer(NAME npy LINK rpr_util)
rpr_add_fuzzer(NAME pair_file LINK rpr_data)
rpr_add_fuzzer(NAME image LINK rpr_data)
rpr_add_fuzzer(NAME pose_file LINK rpr_data)
rpr_add_fuzzer(NAME config LINK rpr_app)
rpr_add_fuzzer(NAME config_set LINK rpr_app)
# Checkpoint loading needs the model layer (libtorch; a build with RPR_WITH_TORCH=ON).
if(TARGET rpr_model)
  rpr_add_fuzzer(NAME checkpoint LINK rpr_model)
endif()

# The binary seeds (pair files, images, checkpoints), written with rpr's own writers.
add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE rpr_data rpr_fuzz_util opencv_core opencv_imgcodecs)
rpr_apply_common(make_seeds)
target_link_options(make_seeds PRIVATE -fsanitize=fuzzer-no-link)
if(TARGET rpr_model)
  target_link_libraries(make_seeds PRIVATE rpr_model)
  target_compile_definitions(make_seeds PRIVATE RPR_FUZZ_WITH_TORCH)
endif()
