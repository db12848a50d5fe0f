// SPDX-License-Identifier: MIT
// `gazebank bench knn`: the speed/accuracy trade of the matcher. For each bank size (prefixes of
// one bank), exact search and each approximate index (tracker/search/ann.h) over a grid of PCA
// sizes and its search knob (FLANN checks, IVF nprobe, HNSW efSearch), and k = 1..K blended
// neighbours: median ms per query and per two-eye batch, recall@1 against exact search, gaze error
// on a held-out labelled set, memory and build time. A benchmark, not a test: numbers depend on the
// machine, which the report names.
#pragma once

#include <opencv2/core/mat.hpp>

#include <map>
#include <string>
#include <vector>

#include "core/bank.h"
#include "tracker/search/ann.h"
#include "tracker/studies/eval.h"

namespace gazebank::tracker {

struct KnnStudyOptions {
  std::vector<uint64_t> sizes;  // empty: 10k, 30k, 100k, ... up to the bank's size
  std::vector<int> ks = {1, 2, 3, 5, 10};
  std::vector<int> pca_dims = {64};
  std::vector<std::string> methods = AnnKinds();  // approximate kinds (exact always runs)
  // Search-knob values per kind; a kind missing here gets DefaultEfforts(kind).
  std::map<std::string, std::vector<int>> efforts;
  AnnOptions build;  // build options (branching, nlist, hnsw_m, pq_m, seed) of every index
  int rerank = 32;
  // Re-rank depths the reduced space's recall bound is reported at (RerankBounds).
  std::vector<int> bound_reranks = {1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024};
  int threads = 0;
  int timed_queries = 60;  // queries timed one by one (and in pairs)
  // The same for exact search (0: timed_queries): on a bank larger than RAM each exact query
  // reads the disk, so a few are enough.
  int exact_timed_queries = 0;
  bool progress = true;
};

// The search-knob values a study sweeps for `kind` by default.
std::vector<int> DefaultEfforts(const std::string& kind);

struct KnnStudyRow {
  uint64_t bank_size = 0;
  std::string index;  // "exact" or an AnnKinds() kind
  int pca_dims = 0;
  std::string knob;  // "checks", "nprobe", "efSearch" ("" for exact)
  int effort = 0;    // the knob's value
  int rerank = 0, k = 1;
  double ms_per_query = 0, ms_per_pair = 0;
  double recall_at_1 = 1;
  double median_error_deg = 0, mean_error_deg = 0;
  double memory_mb = 0;  // bank rows searched + index
  // The process's anonymous resident memory after the index was built and searched (the
  // mapped bank's pages are the page cache's, not counted): what the index costs in RAM.
  double resident_mb = 0;
  double build_s = 0;
  bool accuracy_measured = true;  // false for timing-only (tiled) banks
  std::string Name() const;       // "exact", "faiss-ivf pca64 nprobe16"
};

// The recall@1 the reduced space allows (issue 32). Every approximate index finds candidates by
// L2 distance in the reduced space (tracker/search/reduction.h) and re-ranks `rerank` of them by
// the exact SAD; an index that found the reduced space's true `rerank` nearest rows would find the
// exact nearest row whenever that row ranks below `rerank` there. So the share of queries whose
// exact nearest row (full descriptor) has fewer than R rows nearer in the reduced space bounds
// every index's recall@1 at re-rank depth R: what PCA and the re-rank depth cost, apart from the
// graph or cells.
struct RerankBoundRow {
  uint64_t bank_size = 0;
  int pca_dims = 0, rerank = 0;
  double recall_bound = 0;
};

// `bounds`, when given, receives the bound for each bank size, options.pca_dims and each of
// options.bound_reranks (not for timing-only banks).
std::vector<KnnStudyRow> RunKnnStudy(const Bank& bank, const GazeQueries& queries,
                                     const KnnStudyOptions& options, bool timing_only = false,
                                     std::vector<RerankBoundRow>* bounds = nullptr);
// The bound for one bank (all its rows) and PCA size, from each query's exact nearest row.
std::vector<RerankBoundRow> RerankBounds(const Bank& bank, const GazeQueries& queries,
                                         const std::vector<uint64_t>& exact_nearest_rows,
                                         int pca_dims, int pca_sample,
                                         const std::vector<int>& reranks);
std::string RerankBoundCsv(const std::vector<RerankBoundRow>& rows);
// One curve per (bank size, PCA size): the bound against the re-rank depth (log).
cv::Mat RerankBoundPlot(const std::vector<RerankBoundRow>& rows, const std::string& title);

std::string KnnStudyCsv(const std::vector<KnnStudyRow>& rows);
// One curve per method (kind and PCA size) through its search-knob values, at one bank size,
// k = 1: `metric` "recall" (recall@1) or "error" (median gaze error) against ms per query (log).
cv::Mat KnnStudyPlot(const std::vector<KnnStudyRow>& rows, uint64_t bank_size,
                     const std::string& metric, const std::string& title);

// The median GB/s of reading every descriptor row of `bank` once on `threads` threads (a plain
// streaming read of the mapping: the floor under an exact scan).
double ReadBandwidthGBps(const Bank& bank, int threads);

// A bank of `rows` samples made by repeating `bank`'s rows (timing only: repeated rows make
// recall and error meaningless), written to `path`.
Status WriteTiledBank(const Bank& bank, uint64_t rows, const std::filesystem::path& path);

// A bank of `rows` samples for studying search at sizes no render here reaches (10M rows): row
// i is row i mod n of `bank`, with its labels, and every copy after the first is moved by a
// sub-pixel shift (uniform, up to `shift_px` in x and y), a contrast gain (1 +- `gain`), an offset
// (+- `bias` grey levels) and Gaussian noise (sigma `noise` levels), all drawn from (seed, i), so
// rows differ as renders of nearby eyes do. Not a render: gaze figures on it are the source
// bank's; what it measures is search (time, recall, memory) at its size.
struct JitterOptions {
  uint64_t seed = 1;
  double shift_px = 1.0, gain = 0.1, bias = 6, noise = 2;
  Status Check() const;
};
Status WriteJitteredBank(const Bank& bank, uint64_t rows, const JitterOptions& options,
                         const std::filesystem::path& path, bool progress = true);

// The process's anonymous resident memory in MB (RssAnon of /proc/self/status; 0 if unknown).
double ResidentAnonMb();

}  // namespace gazebank::tracker
