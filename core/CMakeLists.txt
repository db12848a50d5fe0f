# SPDX-License-Identifier: MIT
add_library(gazebank_core
  angles.cpp
  default_bank.cpp
  paths.cpp
  eye.cpp
  bank.cpp
  descriptor.cpp
  eye_crop.cpp
  exit_code.cpp
  eye_sample.cpp
  file_io.cpp
  image_io.cpp
  index_set.cpp
  json_limits.cpp
  geometry.cpp
  log.cpp
  progress.cpp
  random.cpp
  version.cpp
)
target_include_directories(gazebank_core PUBLIC $<BUILD_INTERFACE:${GAZEBANK_ROOT}>
                           $<INSTALL_INTERFACE:${GAZEBANK_INSTALL_INCLUDEDIR}>)
set_target_properties(gazebank_core PROPERTIES EXPORT_NAME core)
# The version header, re-stamped at every build (cmake/version.cmake).
set(GAZEBANK_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/gazebank_version.h)
add_custom_target(gazebank_version_header
  COMMAND ${CMAKE_COMMAND} -DSRC=${GAZEBANK_ROOT} -DOUT=${GAZEBANK_VERSION_HEADER}
          -DVERSION=${PROJECT_VERSION} -P ${GAZEBANK_ROOT}/cmake/version.cmake
  BYPRODUCTS ${GAZEBANK_VERSION_HEADER}
  COMMENT "Stamping the gazebank version"
  VERBATIM)
add_dependencies(gazebank_core gazebank_version_header)
target_include_directories(gazebank_core PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(gazebank_core
  PUBLIC opencv_core opencv_imgproc opencv_imgcodecs glm::glm nlohmann_json::nlohmann_json
         spdlog::spdlog fmt::fmt
  PRIVATE xxhash $<BUILD_INTERFACE:gazebank_warnings>)
