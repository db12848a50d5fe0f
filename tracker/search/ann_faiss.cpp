// SPDX-License-Identifier: MIT
// The FAISS backends: IVF (flat), HNSW (flat) and IVF-PQ over the reduced rows.
#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>

#include <faiss/IndexFlat.h>
#include <faiss/IndexHNSW.h>
#include <faiss/IndexIVFFlat.h>
#include <faiss/IndexIVFPQ.h>
#include <faiss/impl/FaissException.h>
#include <faiss/impl/io.h>
#include <faiss/index_io.h>
#include <fmt/format.h>

#include "core/log.h"
#include "tracker/search/ann_backend.h"

namespace gazebank::tracker {
namespace {

// FAISS asks for at least 39 training points per k-means cell.
constexpr int kMinRowsPerCell = 39;
// The IVF cells' k-means (recorded in a saved index's build options, tracker/search/ann.cpp).
constexpr int kCellIterations = 10;
constexpr int kCellTrainingRows = 64;

int CellsFor(const AnnOptions& o, uint64_t n) {
  const uint64_t most = std::max<uint64_t>(1, n / kMinRowsPerCell);
  const uint64_t want =
      o.nlist > 0 ? o.nlist : static_cast<uint64_t>(std::lround(4 * std::sqrt(double(n))));
  return static_cast<int>(std::clamp<uint64_t>(want, 1, most));
}

// FAISS reads an index through this view of the saved file's bytes, without copying them.
struct ViewReader final : faiss::IOReader {
  explicit ViewReader(std::string_view bytes) : bytes_(bytes) {}
  size_t operator()(void* ptr, size_t size, size_t nitems) override {
    if (size == 0) return 0;
    const size_t items = std::min(nitems, (bytes_.size() - at_) / size);
    if (items == 0) return 0;  // FAISS asks for empty arrays with a null pointer
    std::memcpy(ptr, bytes_.data() + at_, items * size);
    at_ += items * size;
    return items;
  }

 private:
  std::string_view bytes_;
  size_t at_ = 0;
};

class FaissBackend final : public AnnBackend {
 public:
  FaissBackend(const AnnOptions& o, uint64_t n, int dims) : options_(o), n_(n), dims_(dims) {}

  // Adds rows in chunks (the order, and so the index, is that of one call), telling `progress`.
  void AddInChunks(faiss::Index* index, const std::vector<float>& reduced,
                   const AnnIndex::Progress& progress) {
    constexpr uint64_t kChunk = 16384;
    for (uint64_t b = 0; b < n_; b += kChunk) {
      const uint64_t e = std::min(n_, b + kChunk);
      index->add(static_cast<faiss::Index::idx_t>(e - b), reduced.data() + b * dims_);
      if (progress) progress("adding", 0.6 + 0.4 * double(e) / double(n_));
    }
  }

  Status Build(const std::vector<float>& reduced, const AnnIndex::Progress& progress) {
    try {
      // HNSW links depend on the order of concurrent inserts: it is built on one thread. The
      // k-means of IVF and PQ give the same result on any thread count (each centroid is summed
      // by one thread, in row order), so they use them all.
      OmpThreads limit(options_.kind == "faiss-hnsw" ? 1 : options_.threads);
      const auto nn = static_cast<faiss::Index::idx_t>(n_);
      if (options_.kind == "faiss-hnsw") {
        auto h = std::make_unique<faiss::IndexHNSWFlat>(dims_, options_.hnsw_m);
        h->hnsw.efConstruction = options_.ef_construction;
        h->hnsw.rng = faiss::RandomGenerator(static_cast<int64_t>(options_.seed));
        if (progress) progress("adding", 0.6);
        AddInChunks(h.get(), reduced, progress);
        index_ = std::move(h);
      } else {
        cells_ = CellsFor(options_, n_);
        auto* quantizer = new faiss::IndexFlatL2(dims_);
        std::unique_ptr<faiss::IndexIVF> ivf;
        if (options_.kind == "faiss-ivf") {
          ivf = std::make_unique<faiss::IndexIVFFlat>(quantizer, dims_, cells_);
        } else {
          auto pq = std::make_unique<faiss::IndexIVFPQ>(quantizer, dims_, cells_, options_.pq_m, 8);
          pq->pq.cp.seed = static_cast<int>(options_.seed);
          // FAISS would print its own warning for small banks; ours goes through the log.
          pq->pq.cp.min_points_per_centroid = 1;
          if (n_ < kMinRowsPerCell * 256u)
            GB_LOG_WARN(
                "faiss-ivfpq: codebooks of 256 codes trained on {} rows ({} or more "
                "fit them well)",
                n_, kMinRowsPerCell * 256);
          ivf = std::move(pq);
        }
        ivf->own_fields = true;
        ivf->cp.seed = static_cast<int>(options_.seed);
        // Coarse cells need not be fine k-means: fewer iterations on fewer rows make the build
        // several times faster for no measurable recall.
        ivf->cp.niter = kCellIterations;
        ivf->cp.max_points_per_centroid = kCellTrainingRows;
        if (progress) progress("training", 0.5);
        ivf->train(nn, reduced.data());
        if (progress) progress("adding", 0.6);
        AddInChunks(ivf.get(), reduced, progress);
        index_ = std::move(ivf);
      }
    } catch (const std::exception& e) {
      return Status::Error(fmt::format("FAISS {}: {}", options_.kind, e.what()));
    }
    return Status::Ok();
  }

  Status Load(std::string_view bytes) {
    try {
      ViewReader reader(bytes);
      index_.reset(faiss::read_index(&reader));
    } catch (const std::exception& e) {
      return Status::Error(fmt::format("the FAISS index is corrupt: {}", e.what()));
    }
    const bool hnsw = dynamic_cast<faiss::IndexHNSWFlat*>(index_.get()) != nullptr;
    const bool pq = dynamic_cast<faiss::IndexIVFPQ*>(index_.get()) != nullptr;
    const bool flat = dynamic_cast<faiss::IndexIVFFlat*>(index_.get()) != nullptr;
    const bool right = options_.kind == "faiss-hnsw"    ? hnsw
                       : options_.kind == "faiss-ivfpq" ? pq
                                                        : flat;
    if (!right) return Status::Error(fmt::format("the file holds no {} index", options_.kind));
    if (index_->ntotal != static_cast<faiss::Index::idx_t>(n_) || index_->d != dims_)
      return Status::Error("the FAISS index does not match the bank's size");
    if (auto* ivf = dynamic_cast<faiss::IndexIVF*>(index_.get())) cells_ = ivf->nlist;
    return Status::Ok();
  }

  void Candidates(const AnnOptions& search, const float* queries, int nq, int count,
                  std::vector<std::vector<uint64_t>>* rows) const override {
    std::vector<float> dist(static_cast<size_t>(nq) * count);
    std::vector<faiss::Index::idx_t> labels(static_cast<size_t>(nq) * count, -1);
    OmpThreads limit(search.threads);
    if (options_.kind == "faiss-hnsw") {
      // FAISS 1.7.3's IndexHNSW ignores SearchParametersHNSW: efSearch is set on the graph, under
      // a lock so views with other settings cannot interleave.
      std::lock_guard<std::mutex> lock(hnsw_mutex_);
      auto* h = static_cast<faiss::IndexHNSW*>(index_.get());
      h->hnsw.efSearch = std::max(search.ef_search, count);
      index_->search(nq, queries, count, dist.data(), labels.data());
    } else {
      faiss::SearchParametersIVF p;
      p.nprobe = std::min(search.nprobe, cells_);
      index_->search(nq, queries, count, dist.data(), labels.data(), &p);
    }
    rows->assign(nq, {});
    for (int i = 0; i < nq; ++i)
      for (int j = 0; j < count; ++j) {
        const faiss::Index::idx_t r = labels[static_cast<size_t>(i) * count + j];
        if (r >= 0 && static_cast<uint64_t>(r) < n_) (*rows)[i].push_back(static_cast<uint64_t>(r));
      }
  }

  std::string Describe(const AnnOptions& search) const override {
    if (options_.kind == "faiss-hnsw")
      return fmt::format("faiss hnsw (M {}, efConstruction {}, seed {}), efSearch {}",
                         options_.hnsw_m, options_.ef_construction, options_.seed,
                         search.ef_search);
    const std::string codes =
        options_.kind == "faiss-ivfpq" ? fmt::format(", PQ {}x8 bits", options_.pq_m) : "";
    return fmt::format("faiss ivf ({} cells{}, seed {}), nprobe {}", cells_, codes, options_.seed,
                       std::min(search.nprobe, cells_));
  }

  size_t memory_bytes() const override {
    const size_t n = n_;
    if (options_.kind == "faiss-hnsw")
      return n * dims_ * sizeof(float) + n * options_.hnsw_m * 2 * sizeof(int) * 5 / 4;
    const size_t centroids = static_cast<size_t>(cells_) * dims_ * sizeof(float);
    const size_t code = options_.kind == "faiss-ivfpq" ? options_.pq_m : dims_ * sizeof(float);
    return centroids + n * (code + sizeof(faiss::Index::idx_t));
  }

  StatusOr<std::string> Serialize() const override {
    try {
      faiss::VectorIOWriter writer;
      faiss::write_index(index_.get(), &writer);
      return std::string(writer.data.begin(), writer.data.end());
    } catch (const std::exception& e) {
      return Status::Error(fmt::format("FAISS: {}", e.what()));
    }
  }

 private:
  AnnOptions options_;
  uint64_t n_;
  int dims_;
  int cells_ = 0;
  std::unique_ptr<faiss::Index> index_;
  mutable std::mutex hnsw_mutex_;
};

}  // namespace

// OpenBLAS's entry points are looked up, not linked: the project links whichever libblas.so.3
// the system's alternatives name, and only OpenBLAS has them.
void PinBlasToOneThread() {
  static std::once_flag once;
  std::call_once(once, [] {
    using SetThreads = void (*)(int);
    if (auto* set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
      set(1);
  });
}

std::string BlasName() {
  using GetConfig = char* (*)();
  if (auto* get = reinterpret_cast<GetConfig>(dlsym(RTLD_DEFAULT, "openblas_get_config")))
    if (const char* config = get()) return config;  // "OpenBLAS 0.3.21 ... SINGLE_THREADED"
  return "reference";
}

StatusOr<std::unique_ptr<AnnBackend>> BuildFaissBackend(const AnnOptions& o,
                                                        std::vector<float> reduced, uint64_t n,
                                                        int dims,
                                                        const AnnIndex::Progress& progress) {
  auto b = std::make_unique<FaissBackend>(o, n, dims);
  GB_RETURN_IF_ERROR(b->Build(reduced, progress));
  return std::unique_ptr<AnnBackend>(std::move(b));
}

StatusOr<std::unique_ptr<AnnBackend>> LoadFaissBackend(const AnnOptions& o, std::string_view bytes,
                                                       uint64_t n, int dims) {
  auto b = std::make_unique<FaissBackend>(o, n, dims);
  GB_RETURN_IF_ERROR(b->Load(bytes));
  return std::unique_ptr<AnnBackend>(std::move(b));
}

}  // namespace gazebank::tracker
