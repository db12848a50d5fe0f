# SPDX-License-Identifier: MIT
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL GLX)

add_library(gazebank_synth
  eye_geometry.cpp
  mesh.cpp
  model_pack.cpp
  scene.cpp
  environment.cpp
  gl_context.cpp
  renderer.cpp
  shaders.cpp
  render_job.cpp
  bank_job.cpp
  bench.cpp
)
target_include_directories(gazebank_synth PUBLIC ${GAZEBANK_ROOT})
target_compile_definitions(gazebank_synth PRIVATE GAZEBANK_SOURCE_DIR="${GAZEBANK_ROOT}")
target_link_libraries(gazebank_synth
  PUBLIC gazebank_core OpenGL::OpenGL OpenGL::EGL
  PRIVATE gazebank_warnings)

# The interactive window (GLFW, legacy GL to show the off-screen render); left out, with a
# warning, where GLFW is missing.
find_package(glfw3 QUIET)
if(glfw3_FOUND)
  target_sources(gazebank_synth PRIVATE interactive.cpp)
  target_link_libraries(gazebank_synth PRIVATE glfw OpenGL::GL)
  target_compile_definitions(gazebank_synth PUBLIC GAZEBANK_HAVE_INTERACTIVE)
  set(GAZEBANK_HAVE_INTERACTIVE_BUILT ON PARENT_SCOPE)
else()
  message(WARNING "gazebank-synth interactive is not built: it needs libglfw3-dev")
endif()

add_executable(gazebank-synth synth_main.cpp)
target_link_libraries(gazebank-synth PRIVATE gazebank_synth CLI11::CLI11 gazebank_warnings)
