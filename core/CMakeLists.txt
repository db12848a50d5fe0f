# SPDX-License-Identifier: MIT
add_library(gazebank_core
  angles.cpp
  eye.cpp
  bank.cpp
  descriptor.cpp
  eye_crop.cpp
  exit_code.cpp
  eye_sample.cpp
  file_io.cpp
  index_set.cpp
  geometry.cpp
  log.cpp
  progress.cpp
  random.cpp
)
target_include_directories(gazebank_core PUBLIC ${GAZEBANK_ROOT})
target_link_libraries(gazebank_core
  PUBLIC opencv_core opencv_imgproc opencv_imgcodecs glm::glm nlohmann_json::nlohmann_json
         spdlog::spdlog fmt::fmt
  PRIVATE xxhash gazebank_warnings)
