# SPDX-License-Identifier: MIT
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(dlib REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
find_path(FLANN_INCLUDE_DIR flann/flann.hpp REQUIRED)
find_library(LZ4_LIBRARY lz4 REQUIRED)  # FLANN's headers use LZ4 for index serialisation
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # HMAC-SHA256 of saved indexes
find_package(cppzmq REQUIRED)  # Debian's cppzmq-dev (header-only) over libzmq3-dev
find_package(faiss REQUIRED)  # Debian's libfaiss-dev: a static CPU build with its CMake config

add_library(gazebank_tracker
  ann.cpp
  ann_faiss.cpp
  ann_flann.cpp
  bank_build.cpp
  calibration.cpp
  calibration_session.cpp
  camera.cpp
  corner_noise_study.cpp
  dataset.cpp
  eval.cpp
  frame_source.cpp
  heatmap.cpp
  landmarks.cpp
  one_euro.cpp
  overlay.cpp
  pipeline.cpp
  pose_match.cpp
  eye_size_match.cpp
  neighbor_preferences.cpp
  domain_hubs.cpp
  publisher.cpp
  screen.cpp
  track_outputs.cpp
  v4l2_source.cpp
  video_eval.cpp
  gaze.cpp
  head_pose.cpp
  hubness.cpp
  index_key.cpp
  knn.cpp
  knn_study.cpp
  reduction.cpp
)
target_include_directories(gazebank_tracker PUBLIC $<BUILD_INTERFACE:${GAZEBANK_ROOT}>
                           $<INSTALL_INTERFACE:${GAZEBANK_INSTALL_INCLUDEDIR}>)
set_target_properties(gazebank_tracker PROPERTIES EXPORT_NAME tracker)
target_include_directories(gazebank_tracker SYSTEM PRIVATE ${FLANN_INCLUDE_DIR})
target_link_libraries(gazebank_tracker
  PUBLIC gazebank_core opencv_videoio opencv_calib3d
  PRIVATE dlib::dlib OpenMP::OpenMP_CXX OpenSSL::Crypto cppzmq faiss xxhash ${LZ4_LIBRARY} $<BUILD_INTERFACE:gazebank_warnings>)
