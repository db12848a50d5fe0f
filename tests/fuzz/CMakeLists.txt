# SPDX-License-Identifier: MIT
# libFuzzer targets, one per reader of outside data (built with GAZEBANK_FUZZ=ON and clang; see
# scripts/fuzz). The whole build then carries AddressSanitizer and UndefinedBehaviorSanitizer
# (top-level CMakeLists.txt); these link libFuzzer's main.
foreach(target fuzz_bank fuzz_sample_json fuzz_values)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE gazebank_core)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# The eye-model pack's readers (.3ds meshes; pack.json, PCA and subdivision text).
foreach(target fuzz_3ds fuzz_model_pack)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE gazebank_synth)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# The saved-index reader and the FAISS/FLANN deserialisers behind it.
add_executable(fuzz_saved_index fuzz_saved_index.cpp)
target_link_libraries(fuzz_saved_index PRIVATE gazebank_tracker xxhash)
target_link_options(fuzz_saved_index PRIVATE -fsanitize=fuzzer)
