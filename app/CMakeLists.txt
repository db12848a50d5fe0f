# SPDX-License-Identifier: MIT
add_executable(gazebank
  gazebank_main.cpp
  bank_command.cpp
  bench_command.cpp
  eval_command.cpp
  index_flags.cpp
  inspect_command.cpp
  track_command.cpp
)
target_link_libraries(gazebank PRIVATE gazebank_tracker gazebank_core CLI11::CLI11 gazebank_warnings)
