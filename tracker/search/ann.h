// SPDX-License-Identifier: MIT
// Approximate nearest neighbours of eye descriptors: candidates found in a reduced space
// (tracker/search/reduction.h) by one of several backends, then re-ranked by the exact SAD on the
// bank's rows, so what comes back is always sorted by the true distance (ties to the lower row).
//
//   flann        FLANN's hierarchical k-means tree (k-means++ centres), `checks` leaves per query
//   hnsw         hnswlib's HNSW graph (compiled with the project's SIMD flags), `ef_search`
//                candidates kept while walking it; built on one thread, in row order
//   faiss-ivf    FAISS inverted file over k-means cells, `nprobe` cells per query
//   faiss-hnsw   FAISS HNSW graph, `ef_search` candidates kept while walking it
//   faiss-ivfpq  FAISS inverted file with product-quantised codes (pq_m bytes per row): only the
//                codes stay in memory; re-ranking reads the mapped bank
//
// Reproducible: every random choice of a build (the PCA sample, k-means starts, HNSW levels)
// comes from `seed`, and builds run so that their result does not depend on the thread count.
// FLANN's kd-tree forest is not offered: FLANN 1.9 shuffles each tree from std::random_device
// (flann/algorithms/kdtree_index.h), which no seed reaches.
//
// A built index can be saved beside its bank (DefaultIndexPath) and loaded in a fraction of the
// build time; the file carries the bank's payload hash, row count and descriptor, and is refused
// for any other bank.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/bank.h"
#include "core/status.h"
#include "tracker/search/knn.h"
#include "tracker/search/reduction.h"

namespace gazebank::tracker {

inline const std::vector<std::string>& AnnKinds() {
  static const std::vector<std::string> kinds = {"flann", "hnsw", "faiss-ivf", "faiss-hnsw",
                                                 "faiss-ivfpq"};
  return kinds;
}

struct AnnOptions {
  std::string kind = "flann";
  // Build (recorded in a saved index).
  int pca_dims = 64;      // reduced dimensions
  int pca_sample = 5000;  // bank rows the PCA basis is fitted on
  uint64_t seed = 1;
  int branching = 32;   // flann: k-means tree branching
  int iterations = 11;  // flann: k-means iterations per level
  int nlist = 0;        // faiss-ivf/ivfpq: cells; 0 = about 4 sqrt(rows), >= 39 rows per cell
  int hnsw_m = 32;      // hnsw, faiss-hnsw: links per node
  int ef_construction = 64;
  int pq_m = 16;  // faiss-ivfpq: sub-quantisers of 8 bits (must divide the reduced dimensions)
  // Search.
  int checks = 256;  // flann: leaves visited; -1 = every leaf
  int nprobe = 32;   // faiss-ivf/ivfpq: cells visited
  int ef_search = 64;
  int rerank = 32;  // candidates re-ranked by the exact SAD (at least k are)
  int threads = 0;  // <= 0: all hardware threads

  Status Check() const;  // OK, or what is wrong with which option
  // The build options as JSON text (what a saved index records and is compared on).
  std::string BuildKey() const;
};

class AnnBackend;  // tracker/search/ann_backend.h

// Lifetime: keeps a reference to `bank` (and re-ranks on its rows): the bank must outlive it.
class AnnIndex final : public KnnIndex {
 public:
  using Progress = std::function<void(const std::string& stage, double fraction)>;
  ~AnnIndex() override;

  static StatusOr<std::unique_ptr<AnnIndex>> Build(const Bank& bank, const AnnOptions& options,
                                                   const Progress& progress = {});
  // Loads an index saved for `bank`; its build options come from the file, the search options
  // (checks, nprobe, ef_search, rerank, threads) from `search`.
  static StatusOr<std::unique_ptr<AnnIndex>> Load(const Bank& bank,
                                                  const std::filesystem::path& path,
                                                  const AnnOptions& search);
  // Writes the index atomically (a temporary file renamed into place).
  Status Save(const std::filesystem::path& path) const;

  void Search(QueryBatch queries, int k, std::vector<std::vector<Neighbor>>* out) const override;
  std::string Describe() const override { return DescribeWith(options_); }
  size_t memory_bytes() const override;

  void SearchWith(const AnnOptions& search, QueryBatch queries, int k,
                  std::vector<std::vector<Neighbor>>* out) const;
  std::string DescribeWith(const AnnOptions& search) const;
  // The same index searched with other search options (build options ignored): for sweeps
  // without rebuilding. The view must not outlive this index.
  std::unique_ptr<KnnIndex> WithSearchOptions(const AnnOptions& search) const;

  const AnnOptions& options() const { return options_; }
  double build_seconds() const { return build_seconds_; }
  // The backend's own bytes, as a saved index carries them after its header and PCA basis: for
  // checking that builds are reproducible byte for byte (the header records the build's time).
  StatusOr<std::string> BackendBytes() const;

 private:
  AnnIndex(const Bank& bank, const AnnOptions& options);
  const Bank& bank_;
  AnnOptions options_;
  Reduction reduction_;
  std::unique_ptr<AnnBackend> backend_;
  double build_seconds_ = 0;
};

// Where an index of `kind` for the bank at `bank_path` is saved by default: BANK.<kind>.
// What a file derived from a bank records to name it (payload hash, rows, descriptor, crop size):
// saved indexes and cached local scales (tracker/search/hubness.h) are refused for any other bank.
nlohmann::json BankIdentity(const Bank& bank);

std::filesystem::path DefaultIndexPath(const std::filesystem::path& bank_path,
                                       const std::string& kind);

}  // namespace gazebank::tracker
