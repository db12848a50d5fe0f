// SPDX-License-Identifier: MIT
// The hnswlib backend (Debian's libhnswlib-dev, header-only): an HNSW graph over the reduced rows,
// compiled with the project's flags so that hnswlib's L2 kernels use the host's AVX-512 or AVX2.
#include <hnswlib/hnswlib.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <span>
#include <sstream>

#include <unistd.h>

#include <fmt/format.h>

#include "core/file_io.h"
#include "tracker/search/ann_backend.h"

namespace gazebank::tracker {
namespace fs = std::filesystem;
namespace {

// hnswlib saves to and loads from a file path only: its bytes go through a private temporary file
// (removed when done), so that the saved index can carry them inside its own signed file.
class ScratchFile {
 public:
  ScratchFile() {
    static std::atomic<uint64_t> counter{0};
    path_ = fs::temp_directory_path() /
            fmt::format("gazebank-hnsw-{}-{}.bin", ::getpid(), counter.fetch_add(1));
  }
  ~ScratchFile() {
    std::error_code ec;
    fs::remove(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

class HnswBackend final : public AnnBackend {
 public:
  HnswBackend(const AnnOptions& o, uint64_t n, int dims)
      : options_(o), n_(n), dims_(static_cast<size_t>(dims)), space_(dims_) {}

  // Rows inserted one after another, in row order, on one thread, with the level generator
  // seeded by the options' seed: the same graph on any machine and thread count.
  Status Build(const std::vector<float>& reduced, const AnnIndex::Progress& progress) {
    try {
      graph_ = std::make_unique<hnswlib::HierarchicalNSW<float>>(
          &space_, n_, options_.hnsw_m, options_.ef_construction, options_.seed);
      const uint64_t step = std::max<uint64_t>(1, n_ / 100);
      for (uint64_t i = 0; i < n_; ++i) {
        graph_->addPoint(reduced.data() + i * dims_, static_cast<hnswlib::labeltype>(i));
        if (progress && (i + 1) % step == 0) progress("adding", 0.5 + 0.5 * double(i + 1) / n_);
      }
    } catch (const std::exception& e) {
      return Status::Error(fmt::format("hnswlib: {}", e.what()));
    }
    return Status::Ok();
  }

  Status Load(std::string_view bytes) {
    ScratchFile scratch;
    GB_RETURN_IF_ERROR(
        WriteFileAtomic(scratch.path(), std::as_bytes(std::span(bytes.data(), bytes.size()))));
    try {
      graph_ = std::make_unique<hnswlib::HierarchicalNSW<float>>(&space_, scratch.path().string(),
                                                                 false, n_);
    } catch (const std::exception& e) {
      return Status::Error(fmt::format("the hnswlib index is corrupt: {}", e.what()));
    }
    if (graph_->cur_element_count != n_ || graph_->data_size_ != dims_ * sizeof(float))
      return Status::Error("the hnswlib index does not match the bank's size");
    return Status::Ok();
  }

  void Candidates(const AnnOptions& search, const float* queries, int nq, int count,
                  std::vector<std::vector<uint64_t>>* rows) const override {
    rows->assign(nq, {});
    // ef is the graph's, not the query's: set under a lock so views with other settings cannot
    // interleave.
    std::lock_guard<std::mutex> lock(mutex_);
    graph_->setEf(static_cast<size_t>(std::max(search.ef_search, count)));
    OmpThreads limit(search.threads);
#pragma omp parallel for schedule(dynamic, 4) if (nq > 8)
    for (int i = 0; i < nq; ++i) {
      auto found = graph_->searchKnn(queries + static_cast<size_t>(i) * dims_, count);
      std::vector<uint64_t>& out = (*rows)[i];
      out.resize(found.size());
      for (size_t j = found.size(); j-- > 0; found.pop()) out[j] = found.top().second;
    }
  }

  std::string Describe(const AnnOptions& search) const override {
    return fmt::format("hnswlib (M {}, efConstruction {}, seed {}), efSearch {}", options_.hnsw_m,
                       options_.ef_construction, options_.seed, search.ef_search);
  }

  size_t memory_bytes() const override {
    return graph_ ? graph_->max_elements_ * graph_->size_data_per_element_ +
                        graph_->cur_element_count * graph_->size_links_per_element_ / 2
                  : 0;
  }

  StatusOr<std::string> Serialize() const override {
    ScratchFile scratch;
    try {
      graph_->saveIndex(scratch.path().string());
    } catch (const std::exception& e) {
      return Status::Error(fmt::format("hnswlib: {}", e.what()));
    }
    std::ifstream in(scratch.path(), std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (!in) return Status::Error("hnswlib: cannot read back the saved graph");
    return bytes.str();
  }

 private:
  AnnOptions options_;
  uint64_t n_;
  size_t dims_;
  hnswlib::L2Space space_;  // outlives graph_ (declared first), which refers to it
  std::unique_ptr<hnswlib::HierarchicalNSW<float>> graph_;
  mutable std::mutex mutex_;
};

}  // namespace

StatusOr<std::unique_ptr<AnnBackend>> BuildHnswBackend(const AnnOptions& o,
                                                       std::vector<float> reduced, uint64_t n,
                                                       int dims,
                                                       const AnnIndex::Progress& progress) {
  auto b = std::make_unique<HnswBackend>(o, n, dims);
  GB_RETURN_IF_ERROR(b->Build(reduced, progress));
  return std::unique_ptr<AnnBackend>(std::move(b));
}

StatusOr<std::unique_ptr<AnnBackend>> LoadHnswBackend(const AnnOptions& o, std::string_view bytes,
                                                      uint64_t n, int dims) {
  auto b = std::make_unique<HnswBackend>(o, n, dims);
  GB_RETURN_IF_ERROR(b->Load(bytes));
  return std::unique_ptr<AnnBackend>(std::move(b));
}

}  // namespace gazebank::tracker
