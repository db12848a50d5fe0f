// SPDX-License-Identifier: MIT
// The search a tracker uses over a bank, opened the way `track` and `live` open it: the exact
// scan, or an approximate index loaded from a given file, loaded from the one saved beside the
// bank (BANK.<kind>), or built (and then saved there when asked). Shared by the CLI
// (app/index_flags.h) and the Python module (python/).
#pragma once

#include <memory>
#include <string>

#include "core/bank.h"
#include "core/status.h"
#include "tracker/search/ann.h"
#include "tracker/search/knn.h"

namespace gazebank::tracker {

// What the tracking commands (`track`, `live`, `calibrate`, `bench track`, the Python Tracker)
// search with unless told otherwise, chosen by `bench knn` and the clips
// (docs/results/search-speed.md): hnswlib's graph with 64 candidates re-ranked by the exact SAD
// (hnswlib widens its search list to the candidates asked for, so efSearch is then 64 too).
inline constexpr const char* kTrackingIndex = "hnsw";
inline constexpr int kTrackingRerank = 64;
inline AnnOptions TrackingAnnOptions() {
  AnnOptions o;
  o.kind = kTrackingIndex;
  o.rerank = kTrackingRerank;
  return o;
}

struct IndexChoice {
  std::string kind = kTrackingIndex;      // exact, or one of AnnKinds()
  AnnOptions ann = TrackingAnnOptions();  // the approximate index's options (its kind is `kind`)
  int threads = 0;                        // <= 0: all hardware threads
  // A saved index to load (refused unless it was built for this bank); empty: BANK.<kind> when
  // that exists and was built with these options (any options with any_saved_build), else a
  // fresh build.
  std::string index_file;
  bool use_saved = true;
  bool any_saved_build = false;
  bool save_built = false;  // after a fresh build, save it as BANK.<kind> for the next run

  AnnOptions Ann() const;  // `ann` with this kind and thread count
  Status Check() const;    // OK, or what is wrong (an unknown kind, a file for the exact scan...)
};

// The index of `choice` over `bank`, saying in the log where it came from (loaded, built, saved).
// Lifetime: the index refers to `bank`, which must outlive it.
StatusOr<std::unique_ptr<KnnIndex>> OpenIndex(const Bank& bank, const IndexChoice& choice);

}  // namespace gazebank::tracker
