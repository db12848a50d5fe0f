# SPDX-License-Identifier: MIT
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_path(FLANN_INCLUDE_DIR flann/flann.hpp REQUIRED)
find_library(LZ4_LIBRARY lz4 REQUIRED)  # FLANN's headers use LZ4 for index serialisation

add_library(gazebank_tracker
  bank_build.cpp
  dataset.cpp
  eval.cpp
  gaze.cpp
  knn.cpp
  knn_study.cpp
)
target_include_directories(gazebank_tracker PUBLIC ${GAZEBANK_ROOT})
target_include_directories(gazebank_tracker SYSTEM PRIVATE ${FLANN_INCLUDE_DIR})
target_link_libraries(gazebank_tracker
  PUBLIC gazebank_core
  PRIVATE OpenMP::OpenMP_CXX ${LZ4_LIBRARY} gazebank_warnings)
