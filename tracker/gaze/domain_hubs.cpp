// SPDX-License-Identifier: MIT
#include "tracker/gaze/domain_hubs.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <thread>

#include <fmt/format.h>

#include "core/image_io.h"
#include "tracker/search/knn.h"
#include "tracker/sources/dataset.h"

namespace gazebank::tracker {

namespace fs = std::filesystem;

StatusOr<std::vector<PreparedEye>> LoadDomainEyes(const fs::path& dir, const Bank& bank,
                                                  const CropGeometry& crop_geometry,
                                                  size_t* skipped) {
  size_t bad = 0;
  std::vector<PreparedEye> eyes;
  GB_ASSIGN_OR_RETURN(auto samples, ListSamples(dir));
  if (!samples.empty()) {
    GB_ASSIGN_OR_RETURN(const CornerConvention corners, bank.corner_convention());
    for (const SampleFiles& f : samples) {
      auto eye = LoadLabelledEye(f.json, f.image, bank.crop(), std::nullopt, corners);
      if (!eye.ok()) {
        ++bad;
        continue;
      }
      SetMatchDescriptor(bank.descriptor_spec(), &eye->prepared);
      eyes.push_back(std::move(eye->prepared));
    }
  } else {
    GB_ASSIGN_OR_RETURN(auto images, ListImages(dir));
    for (const fs::path& path : images) {
      auto img = ReadImageFile(path, cv::IMREAD_GRAYSCALE);
      if (!img.ok() || img->size() != crop_geometry.size) {
        ++bad;
        continue;
      }
      // Cut as the tracker cuts a frame, with the crop's corners where its geometry puts them.
      auto eye =
          PrepareEye(*img, crop_geometry.medial, crop_geometry.lateral, Eye::kLeft, bank.crop());
      if (!eye.ok()) {
        ++bad;
        continue;
      }
      SetMatchDescriptor(bank.descriptor_spec(), &*eye);
      eyes.push_back(MirrorPrepared(*eye, bank.crop()));
      eyes.push_back(std::move(eye).value());
    }
  }
  if (skipped) *skipped = bad;
  if (eyes.empty())
    return Status::Error(fmt::format(
        "{}: no usable eye in it (expected rendered samples with JSON, or {}x{} eye crops)",
        dir.string(), crop_geometry.size.width, crop_geometry.size.height));
  return eyes;
}

StatusOr<LocalScales> ComputeDomainScales(const Bank& bank, const std::vector<PreparedEye>& domain,
                                          int k, int threads) {
  if (k < 1 || static_cast<size_t>(k) > domain.size())
    return Status::Error(fmt::format(
        "domain scales over {} eyes need k between 1 and the number of eyes", domain.size()));
  for (const PreparedEye& e : domain)
    if (e.spec != bank.descriptor_spec())
      return Status::Error("a domain eye was prepared for another descriptor than the bank's");
  const size_t bytes = bank.stride();
  const int pixels = bank.crop().size.area();
  LocalScales out;
  out.k = k;
  out.reference_rows = domain.size();
  out.domain = true;
  out.scale.resize(bank.size());
  const int n_threads = std::max(1, ResolveThreadCount(threads));
  std::vector<std::thread> pool;
  for (int t = 0; t < n_threads; ++t)
    pool.emplace_back([&, t] {
      std::vector<uint32_t> sad(domain.size());
      for (uint64_t r = t; r < bank.size(); r += n_threads) {
        const uint8_t* row = bank.descriptor(r);
        for (size_t d = 0; d < domain.size(); ++d)
          sad[d] = DescriptorSad(row, domain[d].match_data(), bytes);
        std::nth_element(sad.begin(), sad.begin() + (k - 1), sad.end());
        double sum = 0;
        for (int i = 0; i < k; ++i) sum += SadToDistance(sad[i], pixels);
        out.scale[r] = std::max(kMinLocalScale, static_cast<float>(sum / k));
      }
    });
  for (std::thread& th : pool) th.join();
  return out;
}

}  // namespace gazebank::tracker
