// SPDX-License-Identifier: MIT
// Google Benchmark of one two-eye search per approximate index (tracker/search/ann.h) and of exact
// search, on a real bank: GAZEBANK_BENCH_BANK=FILE.bank build/bench/gazebank_ann_bench. The
// queries are bank rows (every 997th), so this times the search, not its accuracy (`gazebank
// bench knn` measures that on held-out eyes).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>
#include <memory>

#include "core/bank.h"
#include "tracker/search/ann.h"
#include "tracker/search/knn.h"

namespace gazebank::tracker {
namespace {

const Bank* TheBank() {
  static std::unique_ptr<Bank> bank = [] {
    const char* path = std::getenv("GAZEBANK_BENCH_BANK");
    if (!path) return std::unique_ptr<Bank>();
    auto b = Bank::Open(path, false);
    if (!b.ok()) return std::unique_ptr<Bank>();
    auto matched = (*b)->WithOwnDescriptor();
    return matched.ok() ? std::move(matched).value() : std::unique_ptr<Bank>();
  }();
  return bank.get();
}

const KnnIndex* IndexFor(const std::string& kind) {
  static std::map<std::string, std::unique_ptr<KnnIndex>> built;
  auto& slot = built[kind];
  if (!slot && TheBank()) {
    if (kind == "exact") {
      slot = std::make_unique<ExactIndex>(*TheBank());
    } else {
      AnnOptions o;
      o.kind = kind;
      auto index = AnnIndex::Build(*TheBank(), o);
      if (index.ok()) slot = std::move(index).value();
    }
  }
  return slot.get();
}

void BM_TwoEyeSearch(benchmark::State& state, const std::string& kind) {
  const KnnIndex* index = IndexFor(kind);
  if (!index) {
    state.SkipWithError("set GAZEBANK_BENCH_BANK to a bank file");
    return;
  }
  const Bank& bank = *TheBank();
  state.SetLabel(index->Describe());
  uint64_t q = 0;
  std::vector<std::vector<Neighbor>> out;
  for (auto _ : state) {
    const uint8_t* pair[2] = {bank.descriptor(q % bank.size()),
                              bank.descriptor((q + 1) % bank.size())};
    q += 997 * 2;
    index->Search(QueryBatch(pair, 2), 5, &out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK_CAPTURE(BM_TwoEyeSearch, exact, std::string("exact"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TwoEyeSearch, flann, std::string("flann"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TwoEyeSearch, faiss_ivf, std::string("faiss-ivf"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TwoEyeSearch, faiss_hnsw, std::string("faiss-hnsw"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TwoEyeSearch, faiss_ivfpq, std::string("faiss-ivfpq"))
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace gazebank::tracker

BENCHMARK_MAIN();
