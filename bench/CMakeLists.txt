# SPDX-License-Identifier: MIT
# Google Benchmark programs (benchmarks, not tests: ctest does not run them).
find_package(benchmark REQUIRED)
add_executable(gazebank_kernels_bench knn_kernels_bench.cpp)
target_link_libraries(gazebank_kernels_bench PRIVATE gazebank_tracker benchmark::benchmark
                      gazebank_warnings)
add_executable(gazebank_ann_bench ann_bench.cpp)
target_link_libraries(gazebank_ann_bench PRIVATE gazebank_tracker benchmark::benchmark
                      gazebank_warnings)
