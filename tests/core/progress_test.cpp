// SPDX-License-Identifier: MIT
#include "core/progress.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace gazebank {
namespace {

TEST(ProgressTest, LineShowsCountRateAndEta) {
  const std::string line = ProgressReporter::FormatLine("render", 250, 1000, 10.0, false);
  EXPECT_NE(line.find("250/1000"), std::string::npos) << line;
  EXPECT_NE(line.find("25.0%"), std::string::npos) << line;
  EXPECT_NE(line.find("25.0/s"), std::string::npos) << line;
  EXPECT_NE(line.find("ETA 30s"), std::string::npos) << line;
  const std::string bar = ProgressReporter::FormatLine("render", 500, 1000, 1.0, true, 10);
  EXPECT_NE(bar.find("[#####.....]"), std::string::npos) << bar;
  const std::string unknown = ProgressReporter::FormatLine("frames", 42, 0, 2.0, false);
  EXPECT_NE(unknown.find("21.0/s"), std::string::npos) << unknown;
  EXPECT_EQ(ProgressReporter::FormatLine("x", 0, 10, 0.0, false).find("nan"), std::string::npos);
}

TEST(ProgressTest, ResumedWorkIsLeftOutOfTheRate) {
  // 600 of 1000 kept from an earlier run, 100 rendered in 10 s: 10/s, 300 left, ETA 30 s (not
  // the 70/s and 4 s that counting the kept work would claim).
  const std::string line = ProgressReporter::FormatLine("bank", 700, 1000, 10.0, false, 30, 600);
  EXPECT_NE(line.find("700/1000"), std::string::npos) << line;
  EXPECT_NE(line.find("10.0/s"), std::string::npos) << line;
  EXPECT_NE(line.find("ETA 30s"), std::string::npos) << line;
  // Everything kept and nothing new: no rate, no made-up ETA.
  const std::string kept = ProgressReporter::FormatLine("bank", 600, 1000, 1.0, false, 30, 600);
  EXPECT_NE(kept.find("ETA --"), std::string::npos) << kept;
}

TEST(ProgressTest, DurationFormat) {
  EXPECT_EQ(FormatDuration(12.4), "12s");
  EXPECT_EQ(FormatDuration(185), "3m05s");
  EXPECT_EQ(FormatDuration(3720), "1h02m");
  EXPECT_EQ(FormatDuration(std::nan("")), "--");
}

TEST(ProgressTest, PlainOutputFromThreadsCountsEverything) {
  char* buf = nullptr;
  size_t size = 0;
  FILE* out = open_memstream(&buf, &size);
  {
    ProgressReporter p(400, {.label = "work", .tty = 0, .plain_interval_s = 0.0}, out);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
      threads.emplace_back([&] {
        for (int i = 0; i < 100; ++i) p.Add();
      });
    for (auto& t : threads) t.join();
    EXPECT_EQ(p.count(), 400u);
  }
  std::fclose(out);
  const std::string text(buf, size);
  std::free(buf);
  EXPECT_NE(text.find("work: 400 done"), std::string::npos) << text;
  EXPECT_EQ(text.find('\r'), std::string::npos) << "plain mode must not redraw";
}

}  // namespace
}  // namespace gazebank
