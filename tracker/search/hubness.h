// SPDX-License-Identifier: MIT
// Hub-aware matching: some bank crops are near far more queries than others (hubs: smooth,
// mid-grey crops close to the middle of the descriptor cloud), and a real eye that resembles no
// crop well is drawn to them whatever its gaze. The correction divides each candidate's distance
// by the square root of its row's local scale, the mean distance from that row to its own K
// nearest bank rows: a row in a dense part of the cloud (a hub) has a small scale and is pushed
// back, a row in a sparse part is brought forward. This is the query-side-free form of the
// non-iterative contextual dissimilarity measure (Jegou et al., CVPR 2007; for hubness in kNN
// see Radovanovic et al., JMLR 2010): the query's own scale divides every candidate alike and so
// does not change the order.
//
// The scales are computed once per bank and descriptor by an exact search (every row against the
// first kMaxReferenceRows rows; for a bank that size or smaller, the exact self-kNN) and cached
// beside the bank as BANK.hubs-K. The re-ranking is done on the `pool` nearest candidates of the
// inner index; reported distances stay the raw ones (the paper's pixel error), only their order
// changes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/bank.h"
#include "core/status.h"
#include "tracker/search/knn.h"

namespace gazebank::tracker {

// Rows compared with when scales are computed (the bank's first rows: banks are rendered in
// random order, so a prefix is a fair sample of the whole).
inline constexpr uint64_t kMaxReferenceRows = 100000;
// A floor on a scale, so that a row with K exact duplicates does not get an infinite weight.
inline constexpr float kMinLocalScale = 1e-3f;

struct LocalScales {
  int k = 0;                    // bank neighbours averaged
  uint64_t reference_rows = 0;  // rows each row was compared with
  bool domain = false;          // compared with query-domain eyes (domain_hubs.h), not bank rows
  std::vector<float> scale;     // per bank row: mean distance to its k nearest other rows
};

using ScaleProgress = std::function<void(double fraction)>;

// Exact; deterministic whatever the thread count. k >= 1 and the bank must have more than k rows.
StatusOr<LocalScales> ComputeLocalScales(const Bank& bank, int k, int threads = 0,
                                         const ScaleProgress& progress = {});

// BANK.hubs-K beside the bank.
std::filesystem::path DefaultScalesPath(const std::filesystem::path& bank_path, int k);
// Written atomically; the file names the bank (payload hash, rows, descriptor) it belongs to.
Status SaveLocalScales(const std::filesystem::path& path, const Bank& bank,
                       const LocalScales& scales);
// Refused (with the reason) for another bank or descriptor, another k, or a corrupt file.
StatusOr<LocalScales> LoadLocalScales(const std::filesystem::path& path, const Bank& bank, int k);
// Loads the cached scales, or computes them (logging progress) and tries to cache them.
StatusOr<std::shared_ptr<const LocalScales>> LocalScalesFor(const Bank& bank, int k,
                                                            int threads = 0);

// Lifetime: keeps a reference to `bank`; `scales` must be the bank's.
class HubCorrectedIndex final : public KnnIndex {
 public:
  HubCorrectedIndex(const Bank& bank, std::unique_ptr<KnnIndex> inner,
                    std::shared_ptr<const LocalScales> scales, int pool);
  void Search(QueryBatch queries, int k, std::vector<std::vector<Neighbor>>* out) const override;
  std::string Describe() const override;
  size_t memory_bytes() const override;
  const KnnIndex& inner() const { return *inner_; }

 private:
  const Bank& bank_;
  std::unique_ptr<KnnIndex> inner_;
  std::shared_ptr<const LocalScales> scales_;
  int pool_;
};

// The order key of a candidate: its distance over the square root of its row's scale.
float HubCorrectedDistance(float distance, float row_scale);

}  // namespace gazebank::tracker
