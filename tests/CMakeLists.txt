# SPDX-License-Identifier: MIT
include(GoogleTest)

# Where the data beside the project lives (../shared by default); tests that need it say so
# and are reported as skipped, never as passed, when it is absent.
set(GAZEBANK_SHARED_DIR "${GAZEBANK_ROOT}/../shared" CACHE PATH "The shared data folder")

# gazebank_test(NAME SOURCES... LIBS ...)
function(gazebank_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main gazebank_warnings)
  gtest_discover_tests(${name}
    PROPERTIES
      ENVIRONMENT "GAZEBANK_SHARED=${GAZEBANK_SHARED_DIR};GAZEBANK_SOURCE_DIR=${GAZEBANK_ROOT}"
      SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
    DISCOVERY_TIMEOUT 60)
endfunction()

gazebank_test(core_test
  SOURCES core/angles_test.cpp core/geometry_test.cpp core/eye_sample_test.cpp
          core/random_test.cpp core/progress_test.cpp core/file_io_test.cpp core/status_test.cpp
          core/eye_crop_test.cpp core/bank_test.cpp
  LIBS gazebank_core)

gazebank_test(synth_geometry_test
  SOURCES synth/geometry_test.cpp
  LIBS gazebank_synth)

gazebank_test(synth_render_test
  SOURCES synth/render_test.cpp
  LIBS gazebank_synth)

gazebank_test(synth_bank_test
  SOURCES synth/bank_job_test.cpp
  LIBS gazebank_synth)

gazebank_test(tracker_knn_test
  SOURCES tracker/knn_test.cpp
  LIBS gazebank_tracker)

gazebank_test(tracker_eval_test
  SOURCES tracker/eval_test.cpp
  LIBS gazebank_tracker gazebank_synth)
