// SPDX-License-Identifier: MIT
#include "tracker/search/hubness.h"

#include <xxhash.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/bytes.h"
#include "core/file_io.h"
#include "core/json_limits.h"
#include "core/log.h"
#include "tracker/search/ann.h"

namespace gazebank::tracker {

namespace {

constexpr char kScalesMagic[8] = {'G', 'Z', 'B', 'H', 'U', 'B', '1', '\n'};
constexpr int kScalesFormat = 1;
// Queries per pass over the reference rows: enough that the scan is bound by arithmetic rather
// than by reading the rows, few enough that the batch stays in the core's L2 cache.
constexpr size_t kQueriesPerPass = 128;

}  // namespace

float HubCorrectedDistance(float distance, float row_scale) {
  return distance / std::sqrt(std::max(row_scale, kMinLocalScale));
}

StatusOr<LocalScales> ComputeLocalScales(const Bank& bank, int k, int threads,
                                         const ScaleProgress& progress) {
  if (k < 1) return Status::Error(fmt::format("local scales need k >= 1, not {}", k));
  const uint64_t n = bank.size();
  if (n <= static_cast<uint64_t>(k))
    return Status::Error(
        fmt::format("local scales over {} neighbours need a bank of more rows than {}", k, n));
  std::unique_ptr<Bank> reference = bank.Prefix(std::min(n, kMaxReferenceRows));
  const uint64_t m = reference->size();
  ExactIndex exact(*reference, threads);
  LocalScales out;
  out.k = k;
  out.reference_rows = m;
  out.scale.resize(n);
  std::vector<const uint8_t*> batch;
  std::vector<std::vector<Neighbor>> found;
  for (uint64_t start = 0; start < n; start += kQueriesPerPass) {
    const uint64_t end = std::min(n, start + kQueriesPerPass);
    batch.clear();
    for (uint64_t r = start; r < end; ++r) batch.push_back(bank.descriptor(r));
    // One more than k: a row inside the reference set finds itself (at distance 0, or tied with
    // an exact duplicate), and that one is not its neighbour.
    exact.Search(batch, k + 1, &found);
    for (uint64_t r = start; r < end; ++r) {
      std::vector<Neighbor>& v = found[r - start];
      auto self = std::find_if(v.begin(), v.end(), [&](const Neighbor& nb) { return nb.row == r; });
      if (self != v.end())
        v.erase(self);
      else if (static_cast<int>(v.size()) > k)
        v.pop_back();
      double sum = 0;
      for (const Neighbor& nb : v) sum += nb.distance;
      out.scale[r] = static_cast<float>(v.empty() ? 0.0 : sum / static_cast<double>(v.size()));
    }
    if (progress) progress(static_cast<double>(end) / static_cast<double>(n));
  }
  return out;
}

std::filesystem::path DefaultScalesPath(const std::filesystem::path& bank_path, int k) {
  return bank_path.string() + fmt::format(".hubs-{}", k);
}

Status SaveLocalScales(const std::filesystem::path& path, const Bank& bank,
                       const LocalScales& scales) {
  if (scales.scale.size() != bank.size())
    return Status::Error(
        fmt::format("local scales of {} rows for a bank of {}", scales.scale.size(), bank.size()));
  const size_t bytes = scales.scale.size() * sizeof(float);
  const nlohmann::json header = {
      {"format", kScalesFormat},
      {"bank", BankIdentity(bank)},
      {"k", scales.k},
      {"reference_rows", scales.reference_rows},
      {"scales_hash", fmt::format("{:016x}", XXH3_64bits(scales.scale.data(), bytes))}};
  const std::string h = header.dump();
  std::string file(kScalesMagic, sizeof kScalesMagic);
  AppendBytes(&file, static_cast<uint64_t>(h.size()));
  file += h;
  file.append(reinterpret_cast<const char*>(scales.scale.data()), bytes);
  return WriteFileAtomic(path, file);
}

StatusOr<LocalScales> LoadLocalScales(const std::filesystem::path& path, const Bank& bank, int k) {
  auto fail = [&](const std::string& why) {
    return Status::Error(fmt::format("local scales {}: {}", path.string(), why));
  };
  StatusOr<std::string> read = ReadFile(path);
  if (!read.ok()) return read.status();
  const std::string& file = *read;
  if (file.size() < sizeof kScalesMagic ||
      std::memcmp(file.data(), kScalesMagic, sizeof kScalesMagic) != 0)
    return fail("not a gazebank local-scales file (wrong magic bytes)");
  size_t off = sizeof kScalesMagic;
  uint64_t hlen = 0;
  if (!TakeBytes(file, &off, &hlen) || hlen > file.size() - off) return fail("truncated header");
  auto parsed = ParseJsonLimited(std::string_view(file).substr(off, hlen), "the header");
  if (!parsed.ok()) return fail(parsed.message());
  off += hlen;
  const nlohmann::json header = std::move(parsed).value();
  if (!header.is_object() || header.value("format", nlohmann::json(0)) != kScalesFormat)
    return fail(fmt::format("not format {}", kScalesFormat));
  const nlohmann::json want = BankIdentity(bank);
  if (!header.contains("bank") || header["bank"] != want)
    return fail(fmt::format("they were computed for another bank ({}), not this one ({})",
                            header.contains("bank") ? header["bank"].dump() : "unknown",
                            want.dump()));
  LocalScales out;
  try {
    out.k = header.at("k").get<int>();
    out.reference_rows = header.at("reference_rows").get<uint64_t>();
    const std::string hash = header.at("scales_hash").get<std::string>();
    if (out.k != k) return fail(fmt::format("computed over {} neighbours, not {}", out.k, k));
    const size_t bytes = bank.size() * sizeof(float);
    if (file.size() - off != bytes)
      return fail(fmt::format("{} bytes of scales for {} rows", file.size() - off, bank.size()));
    out.scale.resize(bank.size());
    std::memcpy(out.scale.data(), file.data() + off, bytes);
    if (fmt::format("{:016x}", XXH3_64bits(out.scale.data(), bytes)) != hash)
      return fail("the contents are corrupt (hash mismatch)");
  } catch (const nlohmann::json::exception& e) {
    return fail(fmt::format("bad header: {}", e.what()));
  }
  if (out.reference_rows < 1 || out.reference_rows > bank.size())
    return fail(fmt::format("reference_rows {} out of range", out.reference_rows));
  for (size_t i = 0; i < out.scale.size(); ++i)
    if (!std::isfinite(out.scale[i]) || out.scale[i] < 0)
      return fail(fmt::format("row {} has scale {}", i, out.scale[i]));
  return out;
}

StatusOr<std::shared_ptr<const LocalScales>> LocalScalesFor(const Bank& bank, int k, int threads) {
  const std::filesystem::path path = DefaultScalesPath(bank.path(), k);
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    auto loaded = LoadLocalScales(path, bank, k);
    if (loaded.ok()) {
      GB_LOG_INFO("hub correction: local scales over {} neighbours loaded from {}", k,
                  path.string());
      return std::make_shared<const LocalScales>(std::move(loaded).value());
    }
    GB_LOG_WARN("recomputing the local scales: {}", loaded.message());
  }
  GB_LOG_INFO(
      "hub correction: computing each of {} rows' mean distance to its {} nearest rows "
      "(once per bank; cached as {})",
      bank.size(), k, path.string());
  const auto t0 = std::chrono::steady_clock::now();
  double last = 0;
  GB_ASSIGN_OR_RETURN(LocalScales scales, ComputeLocalScales(bank, k, threads, [&](double f) {
                        if (f - last >= 0.1 || f >= 1.0) {
                          last = f;
                          GB_LOG_INFO("  local scales {:.0f}%", 100 * f);
                        }
                      }));
  GB_LOG_INFO("local scales computed in {:.1f} s",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  if (Status s = SaveLocalScales(path, bank, scales); !s.ok())
    GB_LOG_WARN("could not cache the local scales (they are recomputed next time): {}",
                s.message());
  return std::make_shared<const LocalScales>(std::move(scales));
}

HubCorrectedIndex::HubCorrectedIndex(const Bank& bank, std::unique_ptr<KnnIndex> inner,
                                     std::shared_ptr<const LocalScales> scales, int pool)
    : bank_(bank), inner_(std::move(inner)), scales_(std::move(scales)), pool_(pool) {
  GB_CHECK(inner_ != nullptr && scales_ != nullptr);
  GB_CHECK(scales_->scale.size() == bank_.size());
  GB_CHECK(pool_ >= 1);
}

void HubCorrectedIndex::Search(QueryBatch queries, int k,
                               std::vector<std::vector<Neighbor>>* out) const {
  GB_CHECK(k >= 1);
  inner_->Search(queries, std::max(k, pool_), out);
  const std::vector<float>& scale = scales_->scale;
  struct Keyed {
    float key;
    Neighbor n;
  };
  std::vector<Keyed> keyed;
  for (std::vector<Neighbor>& v : *out) {
    keyed.clear();
    for (const Neighbor& n : v)
      keyed.push_back({HubCorrectedDistance(n.distance, scale[n.row]), n});
    std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) {
      return a.key != b.key ? a.key < b.key : a.n.row < b.n.row;
    });
    const size_t keep = std::min(keyed.size(), static_cast<size_t>(k));
    v.resize(keep);
    for (size_t i = 0; i < keep; ++i) v[i] = keyed[i].n;
  }
}

std::string HubCorrectedIndex::Describe() const {
  if (scales_->domain)
    return fmt::format("{}, hub-corrected (scales over the {} nearest of {} domain eyes, pool {})",
                       inner_->Describe(), scales_->k, scales_->reference_rows, pool_);
  return fmt::format("{}, hub-corrected (local scales over {} rows, pool {})", inner_->Describe(),
                     scales_->k, pool_);
}

size_t HubCorrectedIndex::memory_bytes() const {
  return inner_->memory_bytes() + scales_->scale.size() * sizeof(float);
}

}  // namespace gazebank::tracker
