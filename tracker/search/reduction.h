// SPDX-License-Identifier: MIT
// The reduced space the approximate indexes search: a descriptor's 2x2 block means (a quarter of
// its dimensions; candidates only need the coarse structure, the exact re-ranking sees every
// pixel), projected on a PCA basis fitted on evenly spaced bank rows. Deterministic: the rows it
// is fitted on are fixed by the bank size, not drawn at random.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/bank.h"
#include "core/status.h"

namespace gazebank::tracker {

class Reduction {
 public:
  Reduction() = default;
  // Fits `dims` components (fewer when the block means or the sample have fewer) on `sample`
  // evenly spaced rows of `bank`.
  static Reduction Fit(const Bank& bank, int dims, int sample);

  int dims() const { return dims_; }
  int input_dims() const { return input_dims_; }
  cv::Size crop_size() const { return crop_; }

  // Rows [begin, end) of `bank`, reduced, into `out` (row-major, (end - begin) x dims()).
  void ProjectRows(const Bank& bank, uint64_t begin, uint64_t end, float* out) const;
  // Queries of the crop size it was fitted for, reduced (row-major, n x dims()).
  cv::Mat1f ProjectQueries(const uint8_t* const* queries, size_t n) const;

  // Little-endian bytes (for saved indexes) and back; Parse checks the sizes.
  void AppendTo(std::string* out) const;
  static StatusOr<Reduction> Parse(std::string_view bytes, size_t* offset);

 private:
  cv::Size crop_;
  int input_dims_ = 0, dims_ = 0;
  cv::Mat1f mean_;   // 1 x input_dims
  cv::Mat1f basis_;  // dims x input_dims
};

}  // namespace gazebank::tracker
