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

# rpr_add_tests(LAYER geometry SRCS rigid3_test.cpp frustum_test.cpp LINK rpr_geometry)
# builds one executable per layer, <layer>_tests, from all of the layer's test files (one link
# against the libraries instead of one per file), and one CTest test per file, "<layer>/<name>"
# for <name>_test.cpp, which runs that file's test suites (a --gtest_filter of the suite names
# read from the file), so `ctest -R geometry/` runs a layer and `ctest -R geometry/rigid3` a file.
function(rpr_add_tests)
  cmake_parse_arguments(ARG "" "LAYER" "SRCS;LINK" ${ARGN})
  set(target ${ARG_LAYER}_tests)
  add_executable(${target} ${ARG_SRCS})
  target_link_libraries(${target} PRIVATE ${ARG_LINK} rpr_test_main)
  rpr_apply_common(${target})
  foreach(src ${ARG_SRCS})
    get_filename_component(name ${src} NAME_WE)
    string(REGEX REPLACE "_test$" "" name ${name})
    # The suites are read at configure time: a test file's edit re-runs the configure, so that a
    # suite added to an existing file is in its CTest test's filter.
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${src})
    file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${src} lines REGEX "^(TEST|TEST_F|TEST_P|TYPED_TEST)\\(")
    set(suites "")
    foreach(line ${lines})
      string(REGEX REPLACE "^[A-Z_]+\\(([A-Za-z0-9_]+),.*" "\\1" suite "${line}")
      list(APPEND suites ${suite})
    endforeach()
    list(REMOVE_DUPLICATES suites)
    if(NOT suites)
      message(FATAL_ERROR "${src}: no TEST, TEST_F or TEST_P found")
    endif()
    set(filter "")
    foreach(suite ${suites})
      string(APPEND filter "${suite}.*:*/${suite}.*:")
    endforeach()
    add_test(NAME ${ARG_LAYER}/${name} COMMAND ${target} --gtest_filter=${filter})
    set_tests_properties(${ARG_LAYER}/${name} PROPERTIES
      ENVIRONMENT "RPR_SOURCE_DIR=${PROJECT_SOURCE_DIR};RPR_BINARY_DIR=${PROJECT_BINARY_DIR}")
  endforeach()
endfunction()
