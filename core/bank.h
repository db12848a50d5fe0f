// SPDX-License-Identifier: MIT
// The bank file: rendered eye crops as quantised descriptors plus each sample's labels, the
// contract between synth (which writes banks) and the tracker (which searches them).
//
// Layout (little-endian, version 1):
//   [0, 512)            header (BankHeaderV1 below), with an XXH3-64 hash of its own bytes
//   descriptors_offset  count x stride bytes, row i = sample i's u8 descriptor (see eye_crop.h),
//                       64-byte aligned, so the block can be memory-mapped and scanned with SIMD
//   records_offset      count x 64-byte BankRecord
//   metadata_offset     UTF-8 JSON: how the bank was made (pack, preset, distributions, seed, the
//                       index set it covers), free-form beyond the keys bank-merge checks
// The payload hash (XXH3-64 over descriptors, records and metadata, in that order) detects
// corruption; the file size in the header detects truncation.
//
// BankWriter streams: descriptors go straight to a temporary file, records to a second one, so
// memory stays bounded whatever the count; Finish() joins them, writes the header and renames
// the result into place. Nothing is visible at the target path until it is complete.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/descriptor.h"
#include "core/eye_crop.h"
#include "core/eye_sample.h"
#include "core/index_set.h"
#include "core/status.h"

namespace gazebank {

// Per-sample labels. Angles in radians; gaze vectors are unit, OpenCV camera frame.
struct BankRecord {
  float gaze_in_crop[3];    // the gaze carried into the crop frame (what matching returns)
  float gaze_in_camera[3];  // the sample's gaze in its camera frame
  float gaze_pitch_rad, gaze_yaw_rad;  // of gaze_in_camera, MPIIGaze convention
  float head_pitch_rad, head_yaw_rad;  // camera position on its sphere (synth's head pose)
  float roll_rad;                      // the crop transform's roll
  uint8_t eye;                         // Eye: 0 left, 1 right (stored mirrored, as a left eye)
  // The eye's width between the corners at the sensor, whole pixels (the capture model's eye
  // size, synth/capture.h); 0 = not resampled (sharp at the render's resolution) or a bank made
  // before rows recorded it (which read 0 here: the bytes were reserved and zero).
  uint8_t sensor_eye_px;
  uint8_t reserved[2];
  uint64_t seed;
  uint64_t index;
};
static_assert(sizeof(BankRecord) == 64);

// What a record may hold (Bank::Open and BankWriter::Add refuse others): finite values, gaze
// vectors no longer than 1 (unit, or zero where a test leaves one unset), angles within +-2 pi,
// eye 0 or 1.
inline constexpr double kMaxRecordGazeNorm = 1.001;
inline constexpr double kMaxRecordAngleRad = 6.2832;
Status CheckBankRecord(const BankRecord& record);

// The record of a sample aligned by `transform` (labels from its metadata).
BankRecord MakeBankRecord(const EyeSample& sample, const CropTransform& transform, uint64_t seed,
                          uint64_t index);

inline constexpr uint32_t kBankVersion = 1;
inline constexpr size_t kBankHeaderBytes = 512;

struct BankInfo {
  CropGeometry crop;
  uint64_t count = 0;
  uint32_t stride = 0;  // bytes per descriptor row
  float quant_scale = kDescriptorQuantScale, quant_offset = kDescriptorQuantOffset;
  uint64_t payload_hash = 0;  // of the whole file's payload (a prefix keeps its file's)
  nlohmann::json metadata;
};

class BankWriter {
 public:
  ~BankWriter();  // removes the temporary files when Finish() was not reached
  BankWriter(const BankWriter&) = delete;
  BankWriter& operator=(const BankWriter&) = delete;

  static StatusOr<std::unique_ptr<BankWriter>> Create(const std::filesystem::path& path,
                                                      const CropGeometry& crop);
  // `descriptor` holds DescriptorStride(crop) bytes.
  Status Add(std::span<const uint8_t> descriptor, const BankRecord& record);
  // Adds a normalised crop (quantising it).
  Status Add(const cv::Mat1f& normalised_crop, const BankRecord& record);
  // Writes the metadata and header, and renames the file into place.
  Status Finish(const nlohmann::json& metadata);
  uint64_t count() const { return count_; }

 private:
  struct Impl;
  explicit BankWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  uint64_t count_ = 0;
};

// The memory a process may still take, in bytes: GAZEBANK_AVAILABLE_MEMORY_MB where set, else
// /proc/meminfo's MemAvailable (the maximum when neither is known).
uint64_t AvailableMemoryBytes();

// A bank opened read-only and memory-mapped.
class Bank {
 public:
  ~Bank() = default;
  Bank(const Bank&) = delete;
  Bank& operator=(const Bank&) = delete;

  // Validates the header (magic, version, sizes, its hash) and the file size; with
  // `verify_payload` also the payload hash (reads the whole file once).
  static StatusOr<std::unique_ptr<Bank>> Open(const std::filesystem::path& path,
                                              bool verify_payload = true);

  // The first `count` samples as a bank of their own, sharing this one's mapping (which lives
  // until the last bank using it goes): bank-size studies and limits without copying.
  std::unique_ptr<Bank> Prefix(uint64_t count) const;

  // The bank as it is matched with `spec` (core/descriptor.h): the same records, metadata and
  // stored crops, with descriptor() rows derived from the stored crops and held in memory (one
  // stride per sample). For raw it shares this bank's rows. Deterministic whatever the threads.
  // Refused when the derived rows would not fit in the memory available (MemAvailable, or
  // GAZEBANK_AVAILABLE_MEMORY_MB where set: a budget, and the tests' way to reach this).
  StatusOr<std::unique_ptr<Bank>> WithDescriptor(const DescriptorSpec& spec) const;
  // The same with the descriptor the bank's metadata names (raw when it names none).
  StatusOr<std::unique_ptr<Bank>> WithOwnDescriptor() const;

  const BankInfo& info() const { return info_; }
  // Which points of the eye its crops' corners are (core/eye_crop.h), from the metadata's
  // "corners"; queries must be aligned by the same. An unknown name is an error.
  StatusOr<CornerConvention> corner_convention() const;
  uint64_t size() const { return info_.count; }
  uint32_t stride() const { return info_.stride; }
  const CropGeometry& crop() const { return info_.crop; }
  // The rows matching compares (the stored crops unless made by WithDescriptor).
  const uint8_t* descriptors() const { return descriptors_; }
  const uint8_t* descriptor(uint64_t i) const { return descriptors_ + i * info_.stride; }
  const DescriptorSpec& descriptor_spec() const { return descriptor_spec_; }
  // The stored quantised normalised crop of sample i (the paper's pixels: realism is on these).
  const uint8_t* crop_row(uint64_t i) const { return crops_ + i * info_.stride; }
  const BankRecord& record(uint64_t i) const { return records_[i]; }
  const std::filesystem::path& path() const { return path_; }
  size_t file_bytes() const { return file_bytes_; }  // of the part this bank covers

 private:
  Bank() = default;
  std::filesystem::path path_;
  BankInfo info_;
  std::shared_ptr<const void> mapping_;  // unmapped with the last bank sharing it
  std::shared_ptr<const void> derived_;  // WithDescriptor's rows, freed with the last user
  size_t file_bytes_ = 0;
  DescriptorSpec descriptor_spec_;
  const uint8_t* descriptors_ = nullptr;
  const uint8_t* crops_ = nullptr;
  const BankRecord* records_ = nullptr;
};

// Joins banks into one sorted by sample index, checking that they share crop geometry and the
// metadata that defines the distribution (every key except "indices" and "provenance", which
// says where and with what renderer it was made), that no index appears
// twice, and that together they cover every index of `expected` (the merged bank's "indices").
// Streams (bounded memory); the output is written atomically.
struct MergeResult {
  uint64_t count = 0;
};
StatusOr<MergeResult> MergeBanks(const std::vector<std::filesystem::path>& inputs,
                                 const std::filesystem::path& output, const IndexSet& expected);

}  // namespace gazebank
