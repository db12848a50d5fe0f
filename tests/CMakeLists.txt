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

# Bad input on the command line: a clear message and a non-zero exit, never a crash.
function(gazebank_cli_failure name regex)
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_failure.sh "${regex}" ${ARGN})
endfunction()
set(tmp ${CMAKE_CURRENT_BINARY_DIR}/cli_tmp)
file(MAKE_DIRECTORY ${tmp})
file(WRITE ${tmp}/not_a_bank.bank "this is not a bank file, but it is long enough to hold a header? no")
gazebank_cli_failure(bank_missing "no such file.*gazebank-synth bank" $<TARGET_FILE:gazebank> bank-info ${tmp}/missing.bank)
gazebank_cli_failure(bank_foreign "too short|magic" $<TARGET_FILE:gazebank> bank-info ${tmp}/not_a_bank.bank)
gazebank_cli_failure(eval_images_missing "no such (file|folder)" $<TARGET_FILE:gazebank> eval realism --bank ${tmp}/missing.bank --images ${tmp}/none)
gazebank_cli_failure(eval_bad_index "index" $<TARGET_FILE:gazebank> eval gaze --bank x --dataset y --index annoy)
gazebank_cli_failure(bench_bad_list "--checks.*comma-separated" $<TARGET_FILE:gazebank> bench knn --bank ${tmp}/missing.bank --dataset ${tmp} --checks 1,x)
gazebank_cli_failure(synth_bank_bad_crop "crop geometry" $<TARGET_FILE:gazebank-synth> bank --out ${tmp}/x.bank --crop 60x38:50,19,10,19)
gazebank_cli_failure(synth_bank_out_is_folder "is a folder" $<TARGET_FILE:gazebank-synth> bank --out ${tmp} --assets ${tmp})
gazebank_cli_failure(synth_merge_missing "bank .*missing.bank" $<TARGET_FILE:gazebank-synth> bank-merge ${tmp}/missing.bank --out ${tmp}/m.bank)
gazebank_cli_failure(bank_build_empty "no UnityEyes .json samples" $<TARGET_FILE:gazebank> bank-build --images ${tmp} --out ${tmp}/b.bank)
