# SPDX-License-Identifier: MIT
# libFuzzer targets, one per reader of outside data (built with GAZEBANK_FUZZ=ON and clang; see
# scripts/fuzz). The whole build then carries AddressSanitizer and UndefinedBehaviorSanitizer
# (top-level CMakeLists.txt); these link libFuzzer's main.
foreach(target fuzz_bank fuzz_sample_json fuzz_values)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE gazebank_core)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
