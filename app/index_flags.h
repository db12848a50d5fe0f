// SPDX-License-Identifier: MIT
// The kNN settings every command that searches a bank takes: --index exact | flann | faiss-ivf |
// hnsw | faiss-hnsw | faiss-ivfpq and their knobs. Parsed here, built in tracker/ (knn.h, ann.h).
#pragma once

#include <CLI/CLI.hpp>

#include <memory>
#include <optional>
#include <string>

#include "core/bank.h"
#include "core/status.h"
#include "tracker/search/ann.h"
#include "tracker/search/index_open.h"
#include "tracker/search/knn.h"

namespace gazebank::app {

struct IndexFlags {
  std::string kind = "exact";
  // The match descriptor (core/descriptor.h); empty: the bank's own (its metadata's
  // "descriptor", raw for banks without one).
  std::string descriptor;
  int threads = 0;
  tracker::AnnOptions ann;  // the approximate indexes' options (kind set from `kind`)
  // A saved index to load (refused unless it was built for this bank); empty: BANK.<kind> when
  // that exists and was built with these options, else a fresh build.
  std::string index_file;
  bool no_saved_index = false;
  // After a fresh build, save it as BANK.<kind> for the next run (set for the default bank, which
  // lives in the user's cache; other banks are saved only when asked, with `index-build`).
  bool save_built = false;
  // Set by Add(kTracking): a saved index is loaded whatever build options it records.
  bool any_saved_build = false;
  // Hub correction (tracker/search/hubness.h): 0 = off, else the bank neighbours each row's local
  // scale averages; `hub_pool` nearest candidates are re-ranked by it.
  int hub_k = 0;
  int hub_pool = 50;
  // Hubs of the query domain (tracker/gaze/domain_hubs.h): 0 = off, else the domain eyes (a folder
  // of unlabelled eyes of the kind the queries are, in `domain_crop` geometry) each row's scale
  // averages; re-ranked as --hub-k, on `hub_pool` candidates.
  int domain_hub_k = 0;
  std::string domain_eyes;
  std::string domain_crop = "mpiigaze";

  // The tracking commands' default (`track`, `live`, `bench track`, and what `eval` measures):
  // tracker::kTrackingIndex with tracker::kTrackingRerank candidates re-ranked
  // (tracker/search/index_open.h).
  static IndexFlags ForTracking() {
    IndexFlags f;
    f.kind = tracker::kTrackingIndex;
    f.ann = tracker::TrackingAnnOptions();
    return f;
  }

  // Which options a command lists. kTracking (`track`, `live`, `calibrate`): the index, its
  // search-time settings and a saved index; the match descriptor, the index build settings and
  // the bank-side hub correction are study options (`eval`, `bench`, `index-build`: kAll), since
  // the tracker matches with the bank's own descriptor and loads a saved index whatever it was
  // built with (the file records that).
  enum class Scope { kTracking, kAll };
  void Add(CLI::App* cmd, Scope scope = Scope::kAll);
  void AddStudyOptions(CLI::App* cmd);  // --no-saved-index, --hub-k, --hub-pool, --domain-crop
  tracker::AnnOptions Ann() const;      // `ann` with the kind and threads of these flags
  Status CheckHubs() const;             // --domain-hubs needs --domain-eyes and excludes --hub-k
  // Opens the bank (OpenBank) as it is matched: with --descriptor, or the bank's own, its rows
  // derived for that descriptor (Bank::WithDescriptor). Logs which descriptor is used.
  StatusOr<std::unique_ptr<Bank>> OpenForMatching(const std::string& path) const;
  StatusOr<std::unique_ptr<Bank>> ForMatching(const Bank& bank) const;  // the same, opened
  // The search: the index of --index, hub-corrected when --hub-k or --domain-hubs > 0.
  StatusOr<std::unique_ptr<tracker::KnnIndex>> Build(const Bank& bank) const;
  StatusOr<std::unique_ptr<tracker::KnnIndex>> BuildInner(const Bank& bank) const;
};

// "WxH" of a --size flag; empty text gives no size.
StatusOr<std::optional<cv::Size>> ParseSizeFlag(const std::string& text, const char* flag);

// Opens a bank, with a message that says what to do when it is missing.
StatusOr<std::unique_ptr<Bank>> OpenBank(const std::string& path);

}  // namespace gazebank::app
