# SPDX-License-Identifier: MIT
# A project outside gazebank that uses its libraries from an installed tree:
#   cmake -S examples/consumer -B build-example -DCMAKE_PREFIX_PATH=<gazebank prefix>
#   cmake --build build-example && build-example/gazebank_example /tmp/example.bank
# (tests/app/install_test.sh does exactly this against `cmake --install` and the .deb).
cmake_minimum_required(VERSION 3.25)
project(gazebank_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(gazebank 0.1 REQUIRED)

add_executable(gazebank_example main.cpp)
target_link_libraries(gazebank_example PRIVATE gazebank::synth gazebank::tracker)
# The installed built-in eye model pack (set by gazebank's package config).
target_compile_definitions(gazebank_example PRIVATE
  EXAMPLE_PACK_DIR="${gazebank_BUILTIN_PACK_DIR}")
