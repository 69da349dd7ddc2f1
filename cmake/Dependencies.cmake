# Every find_package of the project lives here. All of them come from Debian packages
# (scripts/install_deps.sh installs them).
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
if(RPR_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(RPR_WITH_TORCH)
  find_package(Torch REQUIRED)
  # Gloo's headers (Debian libgloo-dev) for torch.distributed's ProcessGroupGloo (rpr_train);
  # without them distributed training is disabled and single-process training still works.
  find_path(RPR_GLOO_INCLUDE_DIR gloo/context.h)
endif()
# FAISS (optional approximate retrieval for large maps): used when Debian's libfaiss-dev is there.
find_package(OpenMP QUIET)
find_package(BLAS QUIET)
if(OpenMP_CXX_FOUND)
  find_package(faiss QUIET)
endif()
if(faiss_FOUND)
  set(RPR_WITH_FAISS ON)
  message(STATUS "rpr: FAISS found, approximate retrieval enabled")
else()
  set(RPR_WITH_FAISS OFF)
endif()
# libzip (Debian libzip-dev): reading map-free's submission archives in rpr score.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
# cmark-gfm (Debian libcmark-gfm-dev, libcmark-gfm-extensions-dev): report.md -> report.html.
find_library(RPR_CMARK_GFM cmark-gfm REQUIRED)
find_library(RPR_CMARK_GFM_EXTENSIONS cmark-gfm-extensions REQUIRED)
find_path(RPR_CMARK_GFM_INCLUDE_DIR cmark-gfm.h REQUIRED)
