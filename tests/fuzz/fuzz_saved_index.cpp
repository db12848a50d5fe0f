// SPDX-License-Identifier: MIT
// libFuzzer target: the saved-index reader (tracker/search/ann.h, AnnIndex::Load): its framing,
// header JSON, payload hash and signature check, and for the seeds (signed with the harness's fixed
// key) the FAISS and FLANN loads behind them. The harness makes one small bank, always the same
// bytes (seeded rows), since an index loads only for the bank it was built for. Whatever loads must
// search without reading outside the bank: every neighbour a row of it, at most k of them;
// anything else aborts as a finding.
// The backends' own deserialisers are not fuzzed past the signature: they trust what they read
// (with the hash recomputed by the harness, a crafted FAISS HNSW file crashed a search within 10
// inputs), which is why the loader hands them only files signed with the user's key
// (tracker/search/index_key.h). regression-crafted-hnsw-format1 is that input (its hash as
// mutated). GAZEBANK_FUZZ_WRITE_SEEDS=DIR writes one saved index per kind into DIR (the seeds in
// tests/fuzz/corpus/saved_index/) and exits.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/bank.h"
#include "core/eye_crop.h"
#include "tests/fuzz/scratch.h"
#include "tracker/search/ann.h"

namespace fs = std::filesystem;
namespace {

using gazebank::Bank;
using gazebank::tracker::AnnIndex;
using gazebank::tracker::AnnOptions;

constexpr const char* kKinds[] = {"flann", "faiss-ivf", "faiss-hnsw", "faiss-ivfpq"};
// Inputs that loaded and were searched (the corpus replay test checks that the seeds still do).
int saved_index_loads = 0;

// Small build options, so that the seeds stay a few kilobytes.
AnnOptions SmallOptions(const std::string& kind) {
  AnnOptions o;
  o.kind = kind;
  o.pca_dims = 8;
  o.pca_sample = 200;
  o.branching = 4;
  o.nlist = 8;
  o.hnsw_m = 4;
  o.ef_construction = 16;
  o.pq_m = 4;
  o.threads = 1;
  return o;
}

const Bank& TheBank() {
  static const std::unique_ptr<Bank> bank = [] {
    const fs::path path = gazebank::fuzz::ScratchPath("index", ".bank");
    const auto crop = gazebank::CropGeometry::Parse("16x10:3,5,12,5");
    if (!crop.ok()) std::abort();
    auto w = gazebank::BankWriter::Create(path, *crop);
    if (!w.ok()) std::abort();
    std::mt19937 rng(7);
    const int d = crop->descriptor_length();
    std::vector<uint8_t> row(gazebank::DescriptorStride(*crop), 0);
    for (uint64_t i = 0; i < 300; ++i) {
      const int centre = static_cast<int>(rng() % 10) * 25;
      for (int j = 0; j < d; ++j) row[j] = static_cast<uint8_t>(centre + rng() % 20);
      gazebank::BankRecord r{};
      r.index = i;
      if (!(*w)->Add(row, r).ok()) std::abort();
    }
    if (!(*w)->Finish({}).ok()) std::abort();
    auto b = Bank::Open(path);
    if (!b.ok()) std::abort();
    fs::remove(path);  // stays mapped
    return std::move(b).value();
  }();
  return *bank;
}

// A fixed signing key, so that the seeds in the repository load (never a user's key).
void UseFixedKey() {
  static const bool done = [] {
    const fs::path key = gazebank::fuzz::ScratchPath("index", ".key");
    {
      std::ofstream out(key, std::ios::binary | std::ios::trunc);
      for (int i = 0; i < 32; ++i) out.put(static_cast<char>(i * 7 + 1));
    }
    fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write);
    setenv("GAZEBANK_INDEX_KEY_FILE", key.c_str(), 1);
    return true;
  }();
  (void)done;
}

void WriteSeeds(const char* dir) {
  const Bank& bank = TheBank();
  for (const char* kind : kKinds) {
    auto index = AnnIndex::Build(bank, SmallOptions(kind));
    if (!index.ok()) {
      std::fprintf(stderr, "%s: %s\n", kind, index.message().c_str());
      std::exit(1);
    }
    const fs::path out = fs::path(dir) / (std::string(kind) + ".index");
    if (!(*index)->Save(out).ok()) std::exit(1);
    std::fprintf(stderr, "wrote %s (%ju bytes)\n", out.c_str(),
                 static_cast<uintmax_t>(fs::file_size(out)));
  }
  std::exit(0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  UseFixedKey();
  if (const char* seeds = std::getenv("GAZEBANK_FUZZ_WRITE_SEEDS")) WriteSeeds(seeds);
  const Bank& bank = TheBank();
  static const fs::path path = gazebank::fuzz::ScratchPath("index", ".index");
  if (!gazebank::fuzz::WriteInput(path, data, size)) return 0;
  for (const char* kind : kKinds) {
    AnnOptions search = SmallOptions(kind);
    auto index = AnnIndex::Load(bank, path, search);
    if (!index.ok()) continue;
    ++saved_index_loads;
    const uint8_t* queries[3] = {bank.descriptor(0), bank.descriptor(150), bank.descriptor(299)};
    std::vector<std::vector<gazebank::tracker::Neighbor>> found;
    constexpr int k = 5;
    (*index)->Search(queries, k, &found);
    if (found.size() != 3) std::abort();
    for (const auto& list : found) {
      if (list.size() > static_cast<size_t>(k)) std::abort();
      for (const auto& n : list)
        if (n.row >= bank.size()) std::abort();
    }
  }
  return 0;
}
