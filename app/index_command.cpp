// SPDX-License-Identifier: MIT
// `gazebank index-build --bank FILE --index KIND`: builds an approximate index once and saves it
// beside the bank (FILE.<kind>), where track, live, eval and bench track find it.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "app/commands.h"
#include "app/index_flags.h"
#include "core/exit_code.h"
#include "core/log.h"
#include "core/progress.h"
#include "tracker/search/ann.h"

namespace gazebank::app {
namespace {

struct IndexBuildFlags {
  std::string bank, out;
  IndexFlags index;
  bool quiet = false;
};

StatusOr<ExitCode> RunIndexBuild(const IndexBuildFlags& f) {
  const auto& kinds = tracker::AnnKinds();
  if (std::find(kinds.begin(), kinds.end(), f.index.kind) == kinds.end())
    return UsageError(Status::Error(fmt::format(
        "--index {}: index-build makes the approximate indexes (flann, hnsw, faiss-ivf, "
        "faiss-hnsw, faiss-ivfpq); exact search needs none",
        f.index.kind)));
  const tracker::AnnOptions o = f.index.Ann();
  if (Status s = o.Check(); !s.ok()) return UsageError(s.WithContext("--index " + o.kind));
  GB_ASSIGN_OR_RETURN(auto bank, f.index.OpenForMatching(f.bank));
  const std::filesystem::path out =
      f.out.empty() ? tracker::DefaultIndexPath(f.bank, o.kind) : std::filesystem::path(f.out);
  // The bar counts rows: the reduction is the first half of the work, the build the second.
  const uint64_t kUnits = std::max<uint64_t>(1, bank->size());
  ProgressOptions po;
  po.label = "index " + o.kind;
  po.enabled = !f.quiet;
  ProgressReporter progress(kUnits, po);
  uint64_t reported = 0;
  auto index = tracker::AnnIndex::Build(*bank, o, [&](const std::string&, double fraction) {
    const auto target = static_cast<uint64_t>(std::clamp(fraction, 0.0, 1.0) * kUnits);
    if (target > reported) progress.Add(target - reported), reported = target;
  });
  progress.Done();
  if (!index.ok()) return index.status();
  GB_RETURN_IF_ERROR((*index)->Save(out));
  // A check a user can read: each of up to 200 evenly spaced bank rows, as a query, should find
  // itself (distance 0).
  const uint64_t n = bank->size(), probes = std::min<uint64_t>(200, n);
  uint64_t found = 0;
  for (uint64_t j = 0; j < probes; ++j) {
    const uint8_t* q = bank->descriptor(j * n / probes);
    std::vector<std::vector<tracker::Neighbor>> nb;
    (*index)->Search(tracker::QueryBatch(&q, 1), 1, &nb);
    found += !nb[0].empty() && nb[0][0].sad == 0;
  }
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(out, ec);
  fmt::print(
      "{}: {} over {} samples, built in {:.1f} s, {:.1f} MB; {} of {} bank rows find "
      "themselves\n",
      out.string(), (*index)->Describe(), n, (*index)->build_seconds(), ec ? 0.0 : bytes / 1e6,
      found, probes);
  return kExitOk;
}

}  // namespace

Runner RegisterIndexBuild(CLI::App& app) {
  auto f = std::make_shared<IndexBuildFlags>();
  auto* cmd = app.add_subcommand(
      "index-build",
      "build an approximate index for a bank once and save it beside the bank (BANK.<index>)");
  cmd->add_option("--bank", f->bank, "bank file")->required();
  f->index.kind = IndexFlags::ForTracking().kind;
  f->index.Add(cmd);
  cmd->add_option("--out", f->out, "index file (default: BANK.<index>, where searches look)");
  cmd->add_flag("--quiet", f->quiet, "no progress bar");
  return [f] { return ExitCodeOf(RunIndexBuild(*f)); };
}

}  // namespace gazebank::app
