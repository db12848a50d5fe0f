// SPDX-License-Identifier: MIT
// `gazebank bench knn`: the speed/accuracy trade of the matcher. For each bank size (prefixes of
// one bank), exact search and FLANN over a grid of PCA sizes and checks, and k = 1..K blended
// neighbours: median ms per query and per two-eye batch, recall@1 against exact search, gaze
// error on a held-out labelled set, and memory. A benchmark, not a test: numbers depend on the
// machine, which the report names.
#pragma once

#include <opencv2/core/mat.hpp>

#include <string>
#include <vector>

#include "core/bank.h"
#include "tracker/eval.h"

namespace gazebank::tracker {

struct KnnStudyOptions {
  std::vector<uint64_t> sizes;  // empty: 10k, 30k, 100k, ... up to the bank's size
  std::vector<int> ks = {1, 2, 3, 5, 10};
  std::vector<int> pca_dims = {32, 64};
  std::vector<int> checks = {16, 64, 256};
  int trees = 4;
  int rerank = 32;
  int threads = 0;
  int timed_queries = 60;  // queries timed one by one (and in pairs)
  bool progress = true;
};

struct KnnStudyRow {
  uint64_t bank_size = 0;
  std::string index;  // "exact" or "flann"
  int pca_dims = 0, trees = 0, checks = 0, rerank = 0, k = 1;
  double ms_per_query = 0, ms_per_pair = 0;
  double recall_at_1 = 1;
  double median_error_deg = 0, mean_error_deg = 0;
  double memory_mb = 0;  // bank rows searched + index
  double build_s = 0;
  bool accuracy_measured = true;  // false for timing-only (tiled) banks
};

std::vector<KnnStudyRow> RunKnnStudy(const Bank& bank, const GazeQueries& queries,
                                     const KnnStudyOptions& options, bool timing_only = false);

std::string KnnStudyCsv(const std::vector<KnnStudyRow>& rows);
// Median gaze error against ms per query (log scale), k = 1, one curve per setting through its
// bank sizes.
cv::Mat KnnStudyPlot(const std::vector<KnnStudyRow>& rows, const std::string& title);

// A bank of `rows` samples made by repeating `bank`'s rows (timing only: repeated rows make
// recall and error meaningless), written to `path`.
Status WriteTiledBank(const Bank& bank, uint64_t rows, const std::filesystem::path& path);

}  // namespace gazebank::tracker
