// SPDX-License-Identifier: MIT
// gazebank_example BANK: renders a small bank of eye crops with gazebank's synthesizer (headless,
// EGL), opens it, and asks the tracker's exact nearest-neighbour index which bank row is nearest
// to row 5's own descriptor, which must be row 5. Prints what it did; exits 0 when it all works.
#include <cstdio>
#include <vector>

#include "core/angles.h"
#include "core/bank.h"
#include "synth/bank_job.h"
#include "tracker/search/knn.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s BANK_FILE\n", argv[0]);
    return 2;
  }
  namespace gb = gazebank;
  gb::synth::BankJobOptions job;
  job.out = argv[1];
  job.indices = {.start = 1, .count = 12};
  job.seed = 7;
  job.assets_dir = EXAMPLE_PACK_DIR;
  job.preset = gb::synth::Preset::kFast;
  job.progress = false;
  auto rendered = gb::synth::RunBankJob(job);
  if (!rendered.ok()) {
    std::fprintf(stderr, "rendering failed: %s\n", rendered.message().c_str());
    return 1;
  }
  auto bank = gb::Bank::Open(job.out);
  if (!bank.ok()) {
    std::fprintf(stderr, "%s\n", bank.message().c_str());
    return 1;
  }
  const gb::tracker::ExactIndex index(**bank);
  const std::vector<const uint8_t*> query = {(*bank)->descriptor(5)};
  std::vector<std::vector<gb::tracker::Neighbor>> found;
  index.Search(query, 1, &found);
  const gb::BankRecord& r = (*bank)->record(found.at(0).at(0).row);
  std::printf(
      "rendered %llu crops on %s; row 5's nearest row: %llu (gaze pitch %.1f, yaw %.1f deg)\n",
      static_cast<unsigned long long>((*bank)->size()), rendered->gl_description.c_str(),
      static_cast<unsigned long long>(found[0][0].row), gb::RadToDeg(r.gaze_pitch_rad),
      gb::RadToDeg(r.gaze_yaw_rad));
  return found[0][0].row == 5 ? 0 : 1;
}
