cmake_minimum_required(VERSION 3.18)
project(rpr VERSION 0.2.0 LANGUAGES CXX
        DESCRIPTION "Relative pose regression for camera re-localization, with an overlap-aware evaluation")

# Layers, bottom to top (a layer links only to layers below it):
#   util -> geometry -> data -> model -> train, eval -> app -> tools (the rpr binary)
# geometry and data build without torch; RPR_WITH_TORCH=OFF builds only those layers
# (used by the sanitizer build).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RPR_WITH_TORCH "Build the libtorch layers (model, train, eval) and the rpr binary" ON)
option(RPR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RPR_BUILD_TESTS "Build the GoogleTest suites" ON)
# The overlap kernel is written with 4-wide vector types; -march=native lets them use AVX
# (about 7x faster than the SSE2 baseline). Turn off to build a binary for other machines.
option(RPR_NATIVE "Compile for this machine's CPU (-march=native)" ON)
option(RPR_BUILD_BENCH "Build the benchmarks in bench/" ON)
# Unity builds of the torch rooms and the heavy test executables (cmake/Helpers.cmake
# rpr_unity_build); scripts/lint.sh configures without them for clang-tidy's per-file database.
option(RPR_UNITY "Compile the torch rooms and the larger test executables as unity files" ON)
# libFuzzer harnesses of every parser (fuzz/, scripts/fuzz.sh): clang only; instruments every
# library for coverage and builds it with ASan + UBSan (RPR_SANITIZE).
option(RPR_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang)" OFF)
if(RPR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RPR_FUZZ needs clang (-fsanitize=fuzzer); configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ (scripts/fuzz.sh does)")
  endif()
  set(RPR_SANITIZE ON)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(Helpers)
include(Dependencies)

if(RPR_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(src)
add_subdirectory(tools)
if(RPR_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(RPR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(RPR_FUZZ)
  add_subdirectory(fuzz)
endif()

# cmake --install build --prefix P: P/bin/rpr, the shipped configs and model under P/share/rpr/
# (where an installed rpr finds them: util/install_paths.h), the guide under P/share/doc/rpr/.
if(RPR_WITH_TORCH)
  install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rpr/configs)
  install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rpr/models)
  install(FILES README.md CHANGELOG.md LICENSE CITATION.cff DESTINATION ${CMAKE_INSTALL_DOCDIR})
  include(Packaging)
endif()
