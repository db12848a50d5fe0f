// SPDX-License-Identifier: MIT
// libFuzzer target: the bank reader (core/bank.h) on arbitrary file contents. Bank::Open maps a
// file, so the input is written to one first; whatever it accepts is then read the way the tools
// read it (every record, the metadata dumped).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "core/bank.h"
#include "tests/fuzz/scratch.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const auto path = gazebank::fuzz::ScratchPath("bank", ".bank");
  if (!gazebank::fuzz::WriteInput(path, data, size)) return 0;
  for (const bool verify : {true, false}) {
    auto bank = gazebank::Bank::Open(path, verify);
    if (!bank.ok()) continue;
    double sum = 0;
    for (uint64_t i = 0; i < (*bank)->size(); ++i) {
      sum += (*bank)->record(i).gaze_pitch_rad;
      sum += (*bank)->descriptor(i)[0];
    }
    (void)(*bank)->info().metadata.dump();
    if (sum == 12345.678) std::fputc(' ', stderr);  // keep the reads
  }
  return 0;
}
