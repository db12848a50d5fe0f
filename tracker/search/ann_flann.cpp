// SPDX-License-Identifier: MIT
// The FLANN backend: a hierarchical k-means tree over the reduced rows.
#include <cstdio>
#include <cstring>
#include <mutex>

#include <fmt/format.h>
#include <flann/flann.hpp>

#include "tracker/search/ann_backend.h"

namespace gazebank::tracker {
namespace {

using Tree = flann::KMeansIndex<flann::L2<float>>;

// FLANN draws its k-means++ starts from std::rand: builds hold this lock around srand(seed) and
// the build, so two builds in one process cannot interleave their draws.
std::mutex& RandLock() {
  static std::mutex m;
  return m;
}

flann::KMeansIndexParams TreeParams(const AnnOptions& o) {
  return flann::KMeansIndexParams(o.branching, o.iterations, flann::FLANN_CENTERS_KMEANSPP);
}

class FlannBackend final : public AnnBackend {
 public:
  FlannBackend(const AnnOptions& o, std::vector<float> reduced, uint64_t n, int dims)
      : options_(o), reduced_(std::move(reduced)), n_(n), dims_(dims) {}

  Status Build() {
    try {
      tree_ = std::make_unique<Tree>(Data(), TreeParams(options_));
      std::lock_guard<std::mutex> lock(RandLock());
      flann::seed_random(static_cast<unsigned>(options_.seed));
      tree_->buildIndex();
    } catch (const std::exception& e) {
      return Status::Error(fmt::format("FLANN k-means tree: {}", e.what()));
    }
    return Status::Ok();
  }

  Status Load(std::string_view bytes) {
    FILE* f = fmemopen(const_cast<char*>(bytes.data()), bytes.size(), "rb");
    if (!f) return Status::Error("cannot read the FLANN tree from memory");
    try {
      tree_ = std::make_unique<Tree>(Data(), TreeParams(options_));
      tree_->loadIndex(f);
    } catch (const std::exception& e) {
      std::fclose(f);
      return Status::Error(fmt::format("the FLANN tree is corrupt: {}", e.what()));
    }
    std::fclose(f);
    if (tree_->size() != n_ || tree_->veclen() != static_cast<size_t>(dims_))
      return Status::Error("the FLANN tree does not match the bank's size");
    return Status::Ok();
  }

  void Candidates(const AnnOptions& search, const float* queries, int nq, int count,
                  std::vector<std::vector<uint64_t>>* rows) const override {
    flann::Matrix<float> qm(const_cast<float*>(queries), nq, dims_);
    std::vector<std::vector<size_t>> idx;
    std::vector<std::vector<float>> dist;
    flann::SearchParams params(search.checks < 0 ? flann::FLANN_CHECKS_UNLIMITED : search.checks);
    params.cores = ResolveThreadCount(search.threads);
    tree_->knnSearch(qm, idx, dist, count, params);
    rows->assign(nq, {});
    for (int i = 0; i < nq; ++i)
      for (size_t r : idx[i])
        if (r < n_) (*rows)[i].push_back(r);
  }

  std::string Describe(const AnnOptions& search) const override {
    return fmt::format(
        "flann k-means tree (branching {}, {} iterations, seed {}), {}", options_.branching,
        options_.iterations, options_.seed,
        search.checks < 0 ? std::string("every leaf") : fmt::format("{} checks", search.checks));
  }

  size_t memory_bytes() const override {
    // The reduced rows plus the tree (an index per row, and the cluster centres).
    return reduced_.size() * sizeof(float) + n_ * (sizeof(int) + sizeof(void*)) +
           n_ / std::max(1, options_.branching - 1) * dims_ * sizeof(float) * 2;
  }

  StatusOr<std::string> Serialize() const override {
    char* buf = nullptr;
    size_t len = 0;
    FILE* f = open_memstream(&buf, &len);
    if (!f) return Status::Error("cannot serialise the FLANN tree");
    try {
      tree_->saveIndex(f);
    } catch (const std::exception& e) {
      std::fclose(f);
      std::free(buf);
      return Status::Error(fmt::format("FLANN: {}", e.what()));
    }
    std::fclose(f);
    std::string out;
    out.append(reinterpret_cast<const char*>(reduced_.data()), reduced_.size() * sizeof(float));
    out.append(buf, len);
    std::free(buf);
    return out;
  }

 private:
  flann::Matrix<float> Data() { return flann::Matrix<float>(reduced_.data(), n_, dims_); }

  AnnOptions options_;
  std::vector<float> reduced_;
  uint64_t n_;
  int dims_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace

StatusOr<std::unique_ptr<AnnBackend>> BuildFlannBackend(const AnnOptions& o,
                                                        std::vector<float> reduced, uint64_t n,
                                                        int dims,
                                                        const AnnIndex::Progress& progress) {
  auto b = std::make_unique<FlannBackend>(o, std::move(reduced), n, dims);
  if (progress) progress("k-means tree", 0.5);
  GB_RETURN_IF_ERROR(b->Build());
  return std::unique_ptr<AnnBackend>(std::move(b));
}

StatusOr<std::unique_ptr<AnnBackend>> LoadFlannBackend(const AnnOptions& o, std::string_view bytes,
                                                       uint64_t n, int dims) {
  const size_t rows_bytes = n * dims * sizeof(float);
  if (bytes.size() < rows_bytes) return Status::Error("the FLANN index is truncated");
  std::vector<float> reduced(n * dims);
  std::memcpy(reduced.data(), bytes.data(), rows_bytes);
  auto b = std::make_unique<FlannBackend>(o, std::move(reduced), n, dims);
  GB_RETURN_IF_ERROR(b->Load(bytes.substr(rows_bytes)));  // a view: no copy
  return std::unique_ptr<AnnBackend>(std::move(b));
}

}  // namespace gazebank::tracker
