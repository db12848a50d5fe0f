// SPDX-License-Identifier: MIT
#include "tracker/search/index_open.h"

#include <algorithm>
#include <chrono>
#include <filesystem>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/log.h"

namespace gazebank::tracker {

AnnOptions IndexChoice::Ann() const {
  AnnOptions o = ann;
  o.kind = kind;
  o.threads = threads;
  return o;
}

Status IndexChoice::Check() const {
  if (kind == "exact") {
    if (!index_file.empty())
      return Status::Error("a saved index file needs an approximate index, not exact");
    return Status::Ok();
  }
  const auto& kinds = AnnKinds();
  if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end())
    return Status::Error(
        fmt::format("unknown index '{}' (exact, {})", kind, fmt::join(kinds, ", ")));
  return Ann().Check().WithContext("index " + kind);
}

namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// BANK.<kind> when it is there, was built for this bank and (unless any build will do) with
// these options; null otherwise (a warning says why when it is there but refused).
std::unique_ptr<AnnIndex> LoadSaved(const Bank& bank, const IndexChoice& c) {
  const std::filesystem::path saved = DefaultIndexPath(bank.path(), c.kind);
  std::error_code ec;
  if (!c.use_saved || !std::filesystem::exists(saved, ec)) return nullptr;
  const AnnOptions o = c.Ann();
  const auto t0 = std::chrono::steady_clock::now();
  auto loaded = AnnIndex::Load(bank, saved, o);
  if (!loaded.ok()) {
    GB_LOG_WARN("not using the saved index: {}", loaded.message());
    return nullptr;
  }
  if (!c.any_saved_build && (*loaded)->options().BuildKey() != o.BuildKey()) {
    GB_LOG_WARN("not using the saved index {}: built with {}, asked for {}", saved.string(),
                (*loaded)->options().BuildKey(), o.BuildKey());
    return nullptr;
  }
  GB_LOG_INFO("loaded {} from {} in {:.2f} s", (*loaded)->Describe(), saved.string(),
              SecondsSince(t0));
  return std::move(loaded).value();
}

}  // namespace

StatusOr<std::unique_ptr<KnnIndex>> OpenIndex(const Bank& bank, const IndexChoice& c) {
  GB_RETURN_IF_ERROR(c.Check());
  if (c.kind == "exact") return std::unique_ptr<KnnIndex>(new ExactIndex(bank, c.threads));
  const AnnOptions o = c.Ann();
  if (!c.index_file.empty()) {
    const auto t0 = std::chrono::steady_clock::now();
    GB_ASSIGN_OR_RETURN(auto index, AnnIndex::Load(bank, c.index_file, o));
    GB_LOG_INFO("loaded {} from {} in {:.2f} s", index->Describe(), c.index_file, SecondsSince(t0));
    return std::unique_ptr<KnnIndex>(std::move(index));
  }
  if (auto saved = LoadSaved(bank, c)) return std::unique_ptr<KnnIndex>(std::move(saved));
  GB_ASSIGN_OR_RETURN(auto index, AnnIndex::Build(bank, o));
  if (!c.save_built) {
    GB_LOG_INFO("built {} over {} samples in {:.1f} s (save it with `gazebank index-build`)",
                index->Describe(), bank.size(), index->build_seconds());
    return std::unique_ptr<KnnIndex>(std::move(index));
  }
  GB_LOG_INFO("built {} over {} samples in {:.1f} s", index->Describe(), bank.size(),
              index->build_seconds());
  const std::filesystem::path saved = DefaultIndexPath(bank.path(), c.kind);
  if (Status st = index->Save(saved); st.ok())
    GB_LOG_INFO("saved it as {} for the next run", saved.string());
  else
    GB_LOG_WARN("could not save the index for the next run: {}", st.message());
  return std::unique_ptr<KnnIndex>(std::move(index));
}

}  // namespace gazebank::tracker
