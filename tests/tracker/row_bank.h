// SPDX-License-Identifier: MIT
// Banks of hand-made descriptor rows for tests of search and re-ranking.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/bank.h"

namespace gazebank::testing {

// A path in the temporary folder unique to this process: gazebank_<test>_<pid>_<name>.
inline std::filesystem::path ProcessTempPath(const std::string& test, const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("gazebank_" + test + "_" + std::to_string(::getpid()) + "_" + name);
}

// A bank at `path` whose rows are `rows` (records zero but for the index).
inline std::unique_ptr<Bank> WriteRowBank(const std::filesystem::path& path,
                                          const CropGeometry& crop,
                                          const std::vector<std::vector<uint8_t>>& rows) {
  auto w = BankWriter::Create(path, crop);
  EXPECT_TRUE(w.ok());
  for (size_t i = 0; i < rows.size(); ++i) {
    BankRecord r{};
    r.index = i;
    EXPECT_TRUE((*w)->Add(rows[i], r).ok());
  }
  EXPECT_TRUE((*w)->Finish({}).ok());
  auto b = Bank::Open(path);
  EXPECT_TRUE(b.ok()) << b.message();
  return std::move(b).value();
}

// A row whose every descriptor value is `v`: the distance of two such rows is |v - w| in
// quantised units times a constant, so the geometry can be laid out on a line.
inline std::vector<uint8_t> FlatRow(const CropGeometry& crop, int v) {
  std::vector<uint8_t> row(DescriptorStride(crop), 0);
  std::fill(row.begin(), row.begin() + crop.descriptor_length(), static_cast<uint8_t>(v));
  return row;
}

}  // namespace gazebank::testing
