# Small helpers in the way of COLMAP's CMakeHelper.cmake: one library target per source
# folder, one test executable per test file, CTest names "layer/name".

set(RPR_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter -Wno-psabi)

function(rpr_apply_common target)
  target_compile_options(${target} PRIVATE ${RPR_WARNINGS})
  if(RPR_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
    # GCC 12's SLP vectoriser miscompiles copies of small double structs when tuning for this
    # CPU (4 consecutive doubles {a, a, 0, 0} copied as {a, a, a, a}; reproduced here). The
    # overlap kernel uses explicit vector types and does not need SLP.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      target_compile_options(${target} PRIVATE -fno-tree-slp-vectorize)
      # GCC 12 reports -Wmaybe-uninitialized and -Warray-bounds inside its own AVX/AVX-512
      # intrinsic headers (avx512fintrin.h: `__m512 __Y = __Y;`, GCC PR 105593) once libtorch's
      # and Eigen's vector code is inlined into ours: several hundred false positives per build
      # on an AVX-512 machine, none of them in our code. GCC 13 fixed it.
      target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized -Wno-array-bounds)
    endif()
  endif()
  if(RPR_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(RPR_FUZZ)  # libFuzzer's coverage instrumentation; fuzz/ links the fuzzer's main
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

# rpr_add_library(NAME rpr_geometry SRCS a.cpp b.cpp PUBLIC_LINK ... PRIVATE_LINK ...)
function(rpr_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;PUBLIC_LINK;PRIVATE_LINK" ${ARGN})
  add_library(${ARG_NAME} STATIC ${ARG_SRCS})
  target_include_directories(${ARG_NAME} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${ARG_NAME} PUBLIC ${ARG_PUBLIC_LINK} PRIVATE ${ARG_PRIVATE_LINK})
  rpr_apply_common(${ARG_NAME})
  if(RPR_SANITIZE)
    target_link_options(${ARG_NAME} INTERFACE -fsanitize=address,undefined)
  endif()
endfunction()

# rpr_add_test(LAYER geometry NAME rigid3 SRCS rigid3_test.cpp LINK rpr_geometry)
# creates the executable <layer>_<name>_test and the CTest test "<layer>/<name>".
function(rpr_add_test)
  cmake_parse_arguments(ARG "" "LAYER;NAME" "SRCS;LINK" ${ARGN})
  set(target ${ARG_LAYER}_${ARG_NAME}_test)
  add_executable(${target} ${ARG_SRCS})
  target_link_libraries(${target} PRIVATE ${ARG_LINK} rpr_test_main)
  rpr_apply_common(${target})
  add_test(NAME ${ARG_LAYER}/${ARG_NAME} COMMAND ${target})
  set_tests_properties(${ARG_LAYER}/${ARG_NAME} PROPERTIES
    ENVIRONMENT "RPR_SOURCE_DIR=${PROJECT_SOURCE_DIR};RPR_BINARY_DIR=${PROJECT_BINARY_DIR}")
endfunction()
