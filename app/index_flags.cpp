// SPDX-License-Identifier: MIT
#include "app/index_flags.h"

#include <chrono>
#include <filesystem>

#include <fmt/format.h>

#include "core/geometry.h"
#include "core/log.h"

namespace gazebank::app {

void IndexFlags::Add(CLI::App* cmd) {
  cmd->add_option("--index", kind, "nearest-neighbour search: exact or flann")
      ->check(CLI::IsMember({"exact", "flann"}))
      ->capture_default_str();
  cmd->add_option("--descriptor", descriptor,
                  "what is matched: raw, bandpass:H or bandpass:L,H (sigmas in crop pixels); "
                  "default: the bank's own")
      ->check(CLI::Validator(
          [](std::string& text) {
            auto parsed = DescriptorSpec::Parse(text);
            return parsed.ok() ? std::string() : parsed.message();
          },
          "DESCRIPTOR"));
  cmd->add_option("--threads", threads, "search threads (0 = all cores)")->capture_default_str();
  cmd->add_option("--pca-dims", flann.pca_dims, "flann: PCA dimensions")->capture_default_str();
  cmd->add_option("--trees", flann.trees, "flann: kd-trees")->capture_default_str();
  cmd->add_option("--checks", flann.checks, "flann: leaves checked per query (-1 = unlimited)")
      ->capture_default_str();
  cmd->add_option("--rerank", flann.rerank, "flann: candidates re-ranked exactly")
      ->capture_default_str();
}

StatusOr<std::unique_ptr<tracker::KnnIndex>> IndexFlags::Build(const Bank& bank) const {
  if (kind == "exact")
    return std::unique_ptr<tracker::KnnIndex>(new tracker::ExactIndex(bank, threads));
  tracker::FlannOptions o = flann;
  o.threads = threads;
  GB_ASSIGN_OR_RETURN(auto index, tracker::FlannIndex::Build(bank, o));
  GB_LOG_INFO("built {} over {} samples in {:.1f} s", index->Describe(), bank.size(),
              index->build_seconds());
  return std::unique_ptr<tracker::KnnIndex>(std::move(index));
}

StatusOr<std::unique_ptr<Bank>> IndexFlags::ForMatching(const Bank& bank) const {
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<Bank> matched;
  if (descriptor.empty()) {
    GB_ASSIGN_OR_RETURN(matched, bank.WithOwnDescriptor());
  } else {
    GB_ASSIGN_OR_RETURN(const DescriptorSpec spec,
                        DescriptorSpec::Parse(descriptor).WithContext("--descriptor"));
    GB_ASSIGN_OR_RETURN(matched, bank.WithDescriptor(spec));
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const DescriptorSpec& spec = matched->descriptor_spec();
  const char* whose = descriptor.empty() ? " (the bank's)" : "";
  if (spec.is_raw())
    GB_LOG_INFO("matching raw normalised pixels{}", whose);
  else
    GB_LOG_INFO("matching descriptor {}{}, derived for {} samples in {:.1f} s", spec.ToString(),
                whose, matched->size(), secs);
  return matched;
}

StatusOr<std::unique_ptr<Bank>> IndexFlags::OpenForMatching(const std::string& path) const {
  GB_ASSIGN_OR_RETURN(auto bank, OpenBank(path));
  return ForMatching(*bank);
}

StatusOr<std::optional<cv::Size>> ParseSizeFlag(const std::string& text, const char* flag) {
  if (text.empty()) return std::optional<cv::Size>();
  GB_ASSIGN_OR_RETURN(auto size, ParseImageSize(text).WithContext(flag));
  return std::optional<cv::Size>(size);
}

StatusOr<std::unique_ptr<Bank>> OpenBank(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    return Status::Error(fmt::format(
        "bank {}: no such file. Render one with `gazebank-synth bank --out {} --count N` or build "
        "one from images with `gazebank bank-build --images DIR --out {}`",
        path, path, path));
  return Bank::Open(path);
}

}  // namespace gazebank::app
