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
endfunction()

# libFuzzer's coverage instrumentation (RPR_FUZZ), for the libraries (and the harnesses' helpers)
# only: the harnesses in fuzz/ link the fuzzer's main, and the test executables need no coverage.
# The numeric kernels no harness reaches (fuzz/coverage_kernels.txt) keep their edge counters but
# not the comparison tracing, which made the sanitizer suite's brute-force checks several times
# slower. Leaving them out entirely would cost the parsers their coverage: the linker keeps one
# copy of each inline function (std::string's, say), possibly the kernel's uninstrumented one.
function(rpr_apply_fuzz_coverage target)
  if(NOT RPR_FUZZ)
    return()
  endif()
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  file(STRINGS ${PROJECT_SOURCE_DIR}/fuzz/coverage_kernels.txt kernels REGEX "^[^#]")
  get_target_property(sources ${target} SOURCES)
  get_target_property(dir ${target} SOURCE_DIR)
  foreach(src ${sources})
    file(RELATIVE_PATH path ${PROJECT_SOURCE_DIR} ${dir}/${src})
    if(path IN_LIST kernels)
      set_source_files_properties(${src} TARGET_DIRECTORY ${target} PROPERTIES
                                  COMPILE_OPTIONS -fno-sanitize-coverage=trace-cmp)
    endif()
  endforeach()
endfunction()

# rpr_add_library(NAME rpr_geometry SRCS a.cpp b.cpp PUBLIC_LINK ... PRIVATE_LINK ...)
function(rpr_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;PUBLIC_LINK;PRIVATE_LINK" ${ARGN})
  add_library(${ARG_NAME} STATIC ${ARG_SRCS})
  target_include_directories(${ARG_NAME} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${ARG_NAME} PUBLIC ${ARG_PUBLIC_LINK} PRIVATE ${ARG_PRIVATE_LINK})
  rpr_apply_common(${ARG_NAME})
  rpr_apply_fuzz_coverage(${ARG_NAME})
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

# Whether FILE includes a libtorch header (<torch/...>, <ATen/...>, <c10/...>) itself or through
# the project's own headers ("room/name.h" under src/, or beside FILE, or under tests/), read at
# configure time; sets OUT to TRUE or FALSE. A wrong answer costs only compile time: the
# precompiled header is an optimisation, every file includes what it uses.
function(rpr_includes_torch file out)
  get_property(done GLOBAL PROPERTY "rpr_torch:${file}" SET)
  if(done)
    get_property(result GLOBAL PROPERTY "rpr_torch:${file}")
    set(${out} ${result} PARENT_SCOPE)
    return()
  endif()
  set_property(GLOBAL PROPERTY "rpr_torch:${file}" FALSE)  # include cycles end here
  set(result FALSE)
  file(STRINGS ${file} includes REGEX "^#include [<\"]")
  foreach(line ${includes})
    if(line MATCHES "^#include <(torch|ATen|c10)/")
      set(result TRUE)
      break()
    endif()
    if(line MATCHES "^#include \"([A-Za-z0-9_/]+\\.h)\"")
      set(name ${CMAKE_MATCH_1})
      get_filename_component(here ${file} DIRECTORY)
      foreach(base ${PROJECT_SOURCE_DIR}/src ${here} ${PROJECT_SOURCE_DIR}/tests)
        if(EXISTS ${base}/${name})
          rpr_includes_torch(${base}/${name} nested)
          if(nested)
            set(result TRUE)
          endif()
          break()
        endif()
      endforeach()
      if(result)
        break()
      endif()
    endif()
  endforeach()
  set_property(GLOBAL PROPERTY "rpr_torch:${file}" ${result})
  set(${out} ${result} PARENT_SCOPE)
endfunction()

# rpr_skip_pch_without_torch(TARGET): the target's sources that include no libtorch header are
# compiled without its precompiled torch header, whose load alone costs a few seconds a file.
function(rpr_skip_pch_without_torch target)
  get_target_property(sources ${target} SOURCES)
  get_target_property(dir ${target} SOURCE_DIR)
  foreach(src ${sources})
    if(NOT src MATCHES "\\.cpp$")
      continue()
    endif()
    if(IS_ABSOLUTE ${src})
      set(path ${src})
    else()
      set(path ${dir}/${src})
    endif()
    rpr_includes_torch(${path} torch)
    if(NOT torch)
      set_source_files_properties(${src} TARGET_DIRECTORY ${target} PROPERTIES
                                  SKIP_PRECOMPILE_HEADERS ON)
    endif()
  endforeach()
endfunction()

# rpr_unity_build(TARGET BATCH): the target's sources compile BATCH at a time as one unity file
# (CMake's UNITY_BUILD), so that the torch, gtest, json and CLI11 code they share is
# instantiated once per batch instead of once per file: for the torch commands 62 -> 23 s on
# two cores. Sources with their own compile definitions stay alone (CMake's rule).
function(rpr_unity_build target batch)
  if(NOT RPR_UNITY)
    return()
  endif()
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch})
endfunction()
