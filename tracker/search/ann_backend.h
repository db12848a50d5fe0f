// SPDX-License-Identifier: MIT
// The backends behind AnnIndex (tracker/search/ann.h): each finds candidate rows for reduced
// queries. Internal to the tracker library.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"
#include "tracker/search/ann.h"

namespace gazebank::tracker {

class AnnBackend {
 public:
  virtual ~AnnBackend() = default;
  // For each of `nq` reduced queries (row-major, nq x dims), up to `count` candidate rows
  // (nearest first in the reduced space; fewer, never invalid, when the backend finds fewer).
  virtual void Candidates(const AnnOptions& search, const float* queries, int nq, int count,
                          std::vector<std::vector<uint64_t>>* rows) const = 0;
  virtual std::string Describe(const AnnOptions& search) const = 0;
  virtual size_t memory_bytes() const = 0;
  // The backend's own state as bytes (for a saved index).
  virtual StatusOr<std::string> Serialize() const = 0;
};

// `reduced`: every bank row in the reduced space (n x dims), consumed. `progress` (may be empty)
// hears the build's fraction done, from 0.5 (the reduction is the first half) to 1.
StatusOr<std::unique_ptr<AnnBackend>> BuildFlannBackend(const AnnOptions& o,
                                                        std::vector<float> reduced, uint64_t n,
                                                        int dims,
                                                        const AnnIndex::Progress& progress);
StatusOr<std::unique_ptr<AnnBackend>> LoadFlannBackend(const AnnOptions& o, std::string_view bytes,
                                                       uint64_t n, int dims);
StatusOr<std::unique_ptr<AnnBackend>> BuildFaissBackend(const AnnOptions& o,
                                                        std::vector<float> reduced, uint64_t n,
                                                        int dims,
                                                        const AnnIndex::Progress& progress);
StatusOr<std::unique_ptr<AnnBackend>> LoadFaissBackend(const AnnOptions& o, std::string_view bytes,
                                                       uint64_t n, int dims);

StatusOr<std::unique_ptr<AnnBackend>> BuildHnswBackend(const AnnOptions& o,
                                                       std::vector<float> reduced, uint64_t n,
                                                       int dims,
                                                       const AnnIndex::Progress& progress);
StatusOr<std::unique_ptr<AnnBackend>> LoadHnswBackend(const AnnOptions& o, std::string_view bytes,
                                                      uint64_t n, int dims);

// The BLAS under the index's PCA (OpenCV's gemm) and FAISS's k-means and cell search, as a saved
// index records it: OpenBLAS's configuration line, or "reference". The sums, and so the index a
// seed gives, depend on it.
std::string BlasName();

// Makes an OpenBLAS that runs its own threads (Debian's pthread build, chosen by alternatives)
// run one: its sums then depend on neither OPENBLAS_NUM_THREADS nor the machine's cores, and FAISS
// already parallelises around its calls. Once per process, from AnnIndex::Build and ::Load (every
// search goes through one); does nothing for a serial BLAS or the reference one.
void PinBlasToOneThread();

// Limits OpenMP to `threads` threads (<= 0: all hardware threads) for parallel regions this
// thread starts while it lives (FAISS parallelises with OpenMP), then restores the limit.
class OmpThreads {
 public:
  explicit OmpThreads(int threads);
  ~OmpThreads();
  OmpThreads(const OmpThreads&) = delete;
  OmpThreads& operator=(const OmpThreads&) = delete;

 private:
  int saved_;
};

}  // namespace gazebank::tracker
