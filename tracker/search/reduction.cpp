// SPDX-License-Identifier: MIT
#include "tracker/search/reduction.h"

#include <algorithm>
#include <cstring>

#include <fmt/format.h>

#include "core/bytes.h"

namespace gazebank::tracker {

namespace {

int BlockMeanCount(cv::Size s) { return (s.width / 2) * (s.height / 2); }

// A descriptor's 2x2 block means, as float in u8 units.
void BlockMeans(const uint8_t* src, cv::Size s, float* dst) {
  const cv::Size h(s.width / 2, s.height / 2);
  for (int y = 0; y < h.height; ++y) {
    const uint8_t* r0 = src + 2 * y * s.width;
    const uint8_t* r1 = r0 + s.width;
    for (int x = 0; x < h.width; ++x)
      dst[y * h.width + x] = 0.25f * (r0[2 * x] + r0[2 * x + 1] + r1[2 * x] + r1[2 * x + 1]);
  }
}

}  // namespace

Reduction Reduction::Fit(const Bank& bank, int dims, int sample_rows) {
  Reduction r;
  r.crop_ = bank.crop().size;
  r.input_dims_ = BlockMeanCount(r.crop_);
  const uint64_t n = bank.size();
  const uint64_t sample = std::min<uint64_t>(n, static_cast<uint64_t>(std::max(sample_rows, 1)));
  r.dims_ = std::min<int>({dims, r.input_dims_, static_cast<int>(sample)});
  cv::Mat1f fit(static_cast<int>(sample), r.input_dims_);
  for (uint64_t j = 0; j < sample; ++j)
    BlockMeans(bank.descriptor(j * n / sample), r.crop_, fit.ptr<float>(static_cast<int>(j)));
  const cv::PCA pca(fit, cv::noArray(), cv::PCA::DATA_AS_ROW, r.dims_);
  pca.mean.convertTo(r.mean_, CV_32F);
  pca.eigenvectors.convertTo(r.basis_, CV_32F);
  r.dims_ = r.basis_.rows;
  return r;
}

void Reduction::ProjectRows(const Bank& bank, uint64_t begin, uint64_t end, float* out) const {
  cv::Mat1f blocks(static_cast<int>(end - begin), input_dims_);
  for (uint64_t i = begin; i < end; ++i)
    BlockMeans(bank.descriptor(i), crop_, blocks.ptr<float>(static_cast<int>(i - begin)));
  blocks -= cv::repeat(mean_, blocks.rows, 1);
  cv::Mat1f proj(blocks.rows, dims_, out);
  cv::gemm(blocks, basis_, 1.0, cv::noArray(), 0.0, proj, cv::GEMM_2_T);
}

cv::Mat1f Reduction::ProjectQueries(const uint8_t* const* queries, size_t n) const {
  cv::Mat1f blocks(static_cast<int>(n), input_dims_);
  for (size_t i = 0; i < n; ++i) {
    BlockMeans(queries[i], crop_, blocks.ptr<float>(static_cast<int>(i)));
    blocks.row(static_cast<int>(i)) -= mean_;  // per row: no repeated mean on the frame path
  }
  cv::Mat1f proj;
  cv::gemm(blocks, basis_, 1.0, cv::noArray(), 0.0, proj, cv::GEMM_2_T);
  return proj;
}

void Reduction::AppendTo(std::string* out) const {
  AppendBytes(out, static_cast<int32_t>(crop_.width));
  AppendBytes(out, static_cast<int32_t>(crop_.height));
  AppendBytes(out, static_cast<int32_t>(dims_));
  out->append(reinterpret_cast<const char*>(mean_.ptr<float>()), input_dims_ * sizeof(float));
  for (int r = 0; r < dims_; ++r)
    out->append(reinterpret_cast<const char*>(basis_.ptr<float>(r)), input_dims_ * sizeof(float));
}

StatusOr<Reduction> Reduction::Parse(std::string_view in, size_t* offset) {
  int32_t w = 0, h = 0, dims = 0;
  if (!TakeBytes(in, offset, &w) || !TakeBytes(in, offset, &h) || !TakeBytes(in, offset, &dims))
    return Status::Error("the PCA basis is truncated");
  if (w < 2 || h < 2 || w > 4096 || h > 4096 || dims < 1 || dims > BlockMeanCount({w, h}))
    return Status::Error(fmt::format("the PCA basis has bad sizes ({}x{}, {} dims)", w, h, dims));
  Reduction r;
  r.crop_ = {w, h};
  r.input_dims_ = BlockMeanCount(r.crop_);
  r.dims_ = dims;
  const size_t bytes = static_cast<size_t>(dims + 1) * r.input_dims_ * sizeof(float);
  if (*offset + bytes > in.size()) return Status::Error("the PCA basis is truncated");
  r.mean_.create(1, r.input_dims_);
  std::memcpy(r.mean_.ptr<float>(), in.data() + *offset, r.input_dims_ * sizeof(float));
  *offset += r.input_dims_ * sizeof(float);
  r.basis_.create(dims, r.input_dims_);
  std::memcpy(r.basis_.ptr<float>(), in.data() + *offset, dims * r.input_dims_ * sizeof(float));
  *offset += dims * r.input_dims_ * sizeof(float);
  for (int i = 0; i < r.basis_.rows; ++i)
    if (!cv::checkRange(r.basis_.row(i)) || !cv::checkRange(r.mean_))
      return Status::Error("the PCA basis holds non-finite values");
  return r;
}

}  // namespace gazebank::tracker
