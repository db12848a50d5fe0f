// SPDX-License-Identifier: MIT
#include "core/bank.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <xxhash.h>

#include <opencv2/core/utility.hpp>

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <new>
#include <queue>

#include <fmt/format.h>

#include "core/angles.h"
#include "core/file_io.h"
#include "core/json_limits.h"
#include "core/log.h"

namespace gazebank {
namespace fs = std::filesystem;
using nlohmann::json;

static_assert(std::endian::native == std::endian::little, "the bank format is little-endian");

namespace {

constexpr char kMagic[8] = {'G', 'A', 'Z', 'E', 'B', 'A', 'N', 'K'};

struct HeaderV1 {
  char magic[8];
  uint32_t version;
  uint32_t header_bytes;
  uint64_t count;
  uint32_t crop_width, crop_height;
  uint32_t stride, record_bytes;
  float quant_scale, quant_offset;
  double medial_x, medial_y, lateral_x, lateral_y;
  uint64_t descriptors_offset, records_offset, metadata_offset, metadata_bytes, file_bytes;
  uint64_t payload_hash;
  uint8_t reserved[kBankHeaderBytes - 136];
  uint64_t header_hash;  // XXH3-64 of every byte before it
};
static_assert(sizeof(HeaderV1) == kBankHeaderBytes);
static_assert(offsetof(HeaderV1, header_hash) == kBankHeaderBytes - 8);

uint64_t HeaderHash(const HeaderV1& h) { return XXH3_64bits(&h, offsetof(HeaderV1, header_hash)); }

Status IoError(const fs::path& path, const char* what) {
  return Status::Error(fmt::format("{} {}: {}", what, path.string(), std::strerror(errno)));
}

bool WriteAll(FILE* f, const void* data, size_t n) { return std::fwrite(data, 1, n, f) == n; }

}  // namespace

Status CheckBankRecord(const BankRecord& r) {
  const float* floats[] = {&r.gaze_in_crop[0],   &r.gaze_in_crop[1],   &r.gaze_in_crop[2],
                           &r.gaze_in_camera[0], &r.gaze_in_camera[1], &r.gaze_in_camera[2],
                           &r.gaze_pitch_rad,    &r.gaze_yaw_rad,      &r.head_pitch_rad,
                           &r.head_yaw_rad,      &r.roll_rad};
  for (const float* f : floats)
    if (!std::isfinite(*f)) return Status::Error("a value is not finite (NaN or infinite)");
  for (const float* g : {r.gaze_in_crop, r.gaze_in_camera}) {
    const double n2 = double{g[0]} * g[0] + double{g[1]} * g[1] + double{g[2]} * g[2];
    if (n2 > kMaxRecordGazeNorm * kMaxRecordGazeNorm)
      return Status::Error(
          fmt::format("a gaze vector of length {:.4g} (at most 1)", std::sqrt(n2)));
  }
  for (const float a :
       {r.gaze_pitch_rad, r.gaze_yaw_rad, r.head_pitch_rad, r.head_yaw_rad, r.roll_rad})
    if (std::abs(a) > kMaxRecordAngleRad)
      return Status::Error(fmt::format("an angle of {:.4g} rad (at most 2 pi)", a));
  if (r.eye > 1) return Status::Error(fmt::format("eye {} (0 left or 1 right)", int{r.eye}));
  return Status::Ok();
}

BankRecord MakeBankRecord(const EyeSample& sample, const CropTransform& transform, uint64_t seed,
                          uint64_t index) {
  BankRecord r{};
  const glm::dvec3 g = sample.gaze_in_camera, gc = transform.GazeToCrop(g);
  for (int k = 0; k < 3; ++k) {
    r.gaze_in_camera[k] = static_cast<float>(g[k]);
    r.gaze_in_crop[k] = static_cast<float>(gc[k]);
  }
  const PitchYaw py = PitchYawFromVector(g);
  r.gaze_pitch_rad = static_cast<float>(py.pitch_rad);
  r.gaze_yaw_rad = static_cast<float>(py.yaw_rad);
  r.head_pitch_rad = static_cast<float>(sample.camera_pitch_rad);
  r.head_yaw_rad = static_cast<float>(sample.camera_yaw_rad);
  r.roll_rad = static_cast<float>(transform.roll_rad());
  r.eye = static_cast<uint8_t>(transform.eye());
  r.seed = seed;
  r.index = index;
  return r;
}

// ---------------------------------------------------------------------------------------------
// Writer

struct BankWriter::Impl {
  fs::path path, tmp, records_tmp;
  CropGeometry crop;
  int stride = 0;
  FILE* main = nullptr;
  FILE* records = nullptr;
  XXH3_state_t* desc_hash = nullptr;
  std::vector<uint8_t> scratch;
  bool finished = false;
  ~Impl() {
    if (main) std::fclose(main);
    if (records) std::fclose(records);
    if (desc_hash) XXH3_freeState(desc_hash);
    std::error_code ec;
    fs::remove(records_tmp, ec);
    if (!finished) fs::remove(tmp, ec);
  }
};

BankWriter::BankWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
BankWriter::~BankWriter() = default;

StatusOr<std::unique_ptr<BankWriter>> BankWriter::Create(const fs::path& path,
                                                         const CropGeometry& crop) {
  GB_RETURN_IF_ERROR(crop.Check().WithContext("crop geometry"));
  std::error_code ec;
  if (fs::is_directory(path, ec))
    return Status::Error(fmt::format("{} is a directory; give a bank file name", path.string()));
  const fs::path parent = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  if (!fs::is_directory(parent, ec))
    return Status::Error(fmt::format("the folder of {} does not exist", path.string()));
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->tmp = TempPathFor(path);
  impl->records_tmp = TempPathFor(path.string() + ".records");
  impl->crop = crop;
  impl->stride = DescriptorStride(crop);
  impl->scratch.resize(impl->stride);
  impl->main = std::fopen(impl->tmp.c_str(), "wb+");
  if (!impl->main) return IoError(impl->tmp, "cannot create");
  impl->records = std::fopen(impl->records_tmp.c_str(), "wb+");
  if (!impl->records) return IoError(impl->records_tmp, "cannot create");
  static char zeros[kBankHeaderBytes] = {};
  if (!WriteAll(impl->main, zeros, sizeof zeros)) return IoError(impl->tmp, "cannot write");
  impl->desc_hash = XXH3_createState();
  XXH3_64bits_reset(impl->desc_hash);
  return std::unique_ptr<BankWriter>(new BankWriter(std::move(impl)));
}

Status BankWriter::Add(std::span<const uint8_t> descriptor, const BankRecord& record) {
  Impl& m = *impl_;
  GB_CHECK_MSG(!m.finished, "BankWriter::Add after Finish");
  GB_CHECK_EQ(static_cast<int>(descriptor.size()), m.stride);
  if (Status ok = CheckBankRecord(record); !ok.ok())
    return ok.WithContext(fmt::format("record of sample {}", record.index));
  if (!WriteAll(m.main, descriptor.data(), descriptor.size()))
    return IoError(m.tmp, "cannot write");
  if (!WriteAll(m.records, &record, sizeof record)) return IoError(m.records_tmp, "cannot write");
  XXH3_64bits_update(m.desc_hash, descriptor.data(), descriptor.size());
  ++count_;
  return Status::Ok();
}

Status BankWriter::Add(const cv::Mat1f& normalised_crop, const BankRecord& record) {
  GB_CHECK(normalised_crop.size() == impl_->crop.size);
  QuantiseDescriptor(normalised_crop, impl_->scratch.data(), impl_->stride);
  return Add(impl_->scratch, record);
}

Status BankWriter::Finish(const json& metadata) {
  Impl& m = *impl_;
  GB_CHECK_MSG(!m.finished, "BankWriter::Finish twice");
  HeaderV1 h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.version = kBankVersion;
  h.header_bytes = kBankHeaderBytes;
  h.count = count_;
  h.crop_width = m.crop.size.width;
  h.crop_height = m.crop.size.height;
  h.stride = m.stride;
  h.record_bytes = sizeof(BankRecord);
  h.quant_scale = kDescriptorQuantScale;
  h.quant_offset = kDescriptorQuantOffset;
  h.medial_x = m.crop.medial.x, h.medial_y = m.crop.medial.y;
  h.lateral_x = m.crop.lateral.x, h.lateral_y = m.crop.lateral.y;
  h.descriptors_offset = kBankHeaderBytes;
  h.records_offset = h.descriptors_offset + count_ * m.stride;

  // Records after the descriptors, hashed in the same stream.
  if (std::fflush(m.records) != 0 || std::fseek(m.records, 0, SEEK_SET) != 0)
    return IoError(m.records_tmp, "cannot read back");
  std::vector<char> buf(1 << 20);
  uint64_t copied = 0;
  while (size_t n = std::fread(buf.data(), 1, buf.size(), m.records)) {
    if (!WriteAll(m.main, buf.data(), n)) return IoError(m.tmp, "cannot write");
    XXH3_64bits_update(m.desc_hash, buf.data(), n);
    copied += n;
  }
  if (copied != count_ * sizeof(BankRecord)) return IoError(m.records_tmp, "short read from");
  // Metadata is always an object (Bank::Open refuses others); none is the empty object.
  if (!metadata.is_null() && !metadata.is_object())
    return Status::Error("bank metadata must be a JSON object");
  const std::string meta = metadata.is_null() ? std::string("{}") : metadata.dump();
  h.metadata_offset = h.records_offset + copied;
  h.metadata_bytes = meta.size();
  if (!WriteAll(m.main, meta.data(), meta.size())) return IoError(m.tmp, "cannot write");
  XXH3_64bits_update(m.desc_hash, meta.data(), meta.size());
  h.file_bytes = h.metadata_offset + h.metadata_bytes;
  h.payload_hash = XXH3_64bits_digest(m.desc_hash);
  h.header_hash = HeaderHash(h);
  if (std::fseek(m.main, 0, SEEK_SET) != 0 || !WriteAll(m.main, &h, sizeof h) ||
      std::fflush(m.main) != 0 || ::fsync(fileno(m.main)) != 0)
    return IoError(m.tmp, "cannot write");
  std::fclose(m.main);
  m.main = nullptr;
  if (std::rename(m.tmp.c_str(), m.path.c_str()) != 0)
    return IoError(m.path, "cannot rename the finished bank into");
  m.finished = true;
  return Status::Ok();
}

// ---------------------------------------------------------------------------------------------
// Reader

std::unique_ptr<Bank> Bank::Prefix(uint64_t count) const {
  std::unique_ptr<Bank> b(new Bank());
  b->path_ = path_;
  b->info_ = info_;
  b->info_.count = std::min(count, info_.count);
  b->mapping_ = mapping_;
  b->derived_ = derived_;
  b->file_bytes_ = kBankHeaderBytes + b->info_.count * (info_.stride + sizeof(BankRecord));
  b->descriptor_spec_ = descriptor_spec_;
  b->descriptors_ = descriptors_;
  b->crops_ = crops_;
  b->records_ = records_;
  return b;
}

StatusOr<std::unique_ptr<Bank>> Bank::WithOwnDescriptor() const {
  GB_ASSIGN_OR_RETURN(const DescriptorSpec spec,
                      DescriptorSpec::FromMetadata(info_.metadata)
                          .WithContext(fmt::format("bank {}", path_.string())));
  return WithDescriptor(spec);
}

uint64_t AvailableMemoryBytes() {
  if (const char* cap = std::getenv("GAZEBANK_AVAILABLE_MEMORY_MB"); cap && *cap) {
    char* end = nullptr;
    const double mb = std::strtod(cap, &end);
    if (end != cap && *end == 0 && std::isfinite(mb) && mb >= 0) return uint64_t(mb * 1048576);
    GB_LOG_WARN("GAZEBANK_AVAILABLE_MEMORY_MB={} is not a size in MB; using MemAvailable", cap);
  }
  // A line at a time: some of meminfo's lines (HugePages_*) carry no unit.
  std::ifstream meminfo("/proc/meminfo");
  for (std::string line; std::getline(meminfo, line);)
    if (line.rfind("MemAvailable:", 0) == 0)
      return std::strtoull(line.c_str() + 13, nullptr, 10) * 1024;
  return std::numeric_limits<uint64_t>::max();  // unknown: no limit
}

StatusOr<std::unique_ptr<Bank>> Bank::WithDescriptor(const DescriptorSpec& spec) const {
  GB_RETURN_IF_ERROR(spec.Check());
  std::unique_ptr<Bank> b = Prefix(info_.count);
  b->descriptor_spec_ = spec;
  if (spec.is_raw()) {
    b->descriptors_ = crops_;
    b->derived_.reset();
    return b;
  }
  const size_t stride = info_.stride, count = info_.count;
  if (count > static_cast<size_t>(std::numeric_limits<int>::max()))
    return Status::Error(fmt::format("{} samples are too many to derive descriptors for", count));
  // The derived rows live in memory, as many bytes as the bank's rows, and an approximate index
  // over them takes up to a quarter as much again (the reduced rows): a bank whose copy does not
  // fit in the memory left (10M rows are 23 GB) is refused here, at once, rather than killed by
  // the kernel once the copy is made (a 10M bank on 23 GB was, after 8 minutes of deriving).
  const uint64_t need = count * stride + count * stride / 4;
  if (const uint64_t free = AvailableMemoryBytes(); need > free)
    return Status::Error(fmt::format(
        "matching {} ({} rows) with the {} descriptor holds {:.0f} MB of derived rows in memory "
        "({:.0f} MB with an index over them), more than the {:.0f} MB available; match its stored "
        "rows with --descriptor raw (no copy), or use a smaller bank",
        path_.string(), count, spec.ToString(), count * stride / 1e6, need / 1e6, free / 1e6));
  constexpr std::align_val_t kAlign{64};
  auto* rows = static_cast<uint8_t*>(::operator new[](std::max<size_t>(1, count * stride), kAlign));
  b->derived_ = std::shared_ptr<const void>(
      rows, [kAlign](const void* p) { ::operator delete[](const_cast<void*>(p), kAlign); });
  const cv::Size size = info_.crop.size;
  const uint8_t* crops = crops_;
  // Rows are independent, so any split over threads gives the same bytes.
  cv::parallel_for_(cv::Range(0, static_cast<int>(count)), [&](const cv::Range& r) {
    for (int i = r.start; i < r.end; ++i) {
      const cv::Mat1f v = DequantiseDescriptor(crops + size_t(i) * stride, size);
      QuantiseDescriptor(ApplyDescriptor(v, spec), rows + size_t(i) * stride,
                         static_cast<int>(stride));
    }
  });
  b->descriptors_ = rows;
  return b;
}

namespace {

// A version-1 header read from a file of `bytes` bytes: its identity, sizes, crop geometry,
// quantisation and section offsets, each bounded by the file's size. Sets `*crop`.
Status CheckHeader(const HeaderV1& h, size_t bytes, CropGeometry* crop_out) {
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0)
    return Status::Error("not a gazebank bank file (wrong magic bytes)");
  if (h.version != kBankVersion)
    return Status::Error(
        fmt::format("format version {} is not supported (this build reads version {})", h.version,
                    kBankVersion));
  if (h.header_hash != HeaderHash(h)) return Status::Error("the header is corrupt (hash mismatch)");
  if (h.header_bytes != kBankHeaderBytes || h.record_bytes != sizeof(BankRecord))
    return Status::Error("header sizes do not match version 1");
  CropGeometry& crop = *crop_out;
  crop.size = {static_cast<int>(h.crop_width), static_cast<int>(h.crop_height)};
  crop.medial = {h.medial_x, h.medial_y};
  crop.lateral = {h.lateral_x, h.lateral_y};
  if (Status crop_ok = crop.Check(); !crop_ok.ok())
    return Status::Error("crop geometry: " + crop_ok.message());
  // The descriptors' bytes mean v = (q - offset) / scale: a bank quantised otherwise would be
  // compared with queries in another unit, so it is refused, not reinterpreted.
  if (h.quant_scale != kDescriptorQuantScale || h.quant_offset != kDescriptorQuantOffset)
    return Status::Error(fmt::format(
        "descriptors quantised with scale {} and offset {}; this build reads only scale {} and "
        "offset {}",
        h.quant_scale, h.quant_offset, kDescriptorQuantScale, kDescriptorQuantOffset));
  if (h.stride != static_cast<uint32_t>(DescriptorStride(crop)))
    return Status::Error("descriptor stride does not match the crop size");
  // Every size from the header is bounded by the file's own size before it is multiplied or
  // added, so no product can wrap (a count of 2^58 once made the offsets agree at 0).
  const uint64_t row_bytes = uint64_t{h.stride} + sizeof(BankRecord);
  if (h.count > (bytes - kBankHeaderBytes) / row_bytes)
    return Status::Error(
        fmt::format("the header's count {} does not fit in a file of {} bytes", h.count, bytes));
  if (h.metadata_bytes > bytes) return Status::Error("the header's metadata size exceeds the file");
  const uint64_t desc_bytes = h.count * h.stride;
  if (h.descriptors_offset != kBankHeaderBytes ||
      h.records_offset != h.descriptors_offset + desc_bytes ||
      h.metadata_offset != h.records_offset + h.count * sizeof(BankRecord) ||
      h.file_bytes != h.metadata_offset + h.metadata_bytes)
    return Status::Error("section offsets are inconsistent");
  if (bytes != h.file_bytes)
    return Status::Error(fmt::format("the file is {} bytes but its header says {}: {}", bytes,
                                     h.file_bytes,
                                     bytes < h.file_bytes ? "truncated" : "trailing data"));
  return Status::Ok();
}

}  // namespace

StatusOr<CornerConvention> Bank::corner_convention() const {
  const json& m = info_.metadata;
  const auto it = m.find("corners");
  if (it == m.end()) return CornerConvention::kLidMargin;
  if (!it->is_string()) return Status::Error("bank " + path_.string() + ": corners is not a name");
  return BankCornerConvention(it->get<std::string>()).WithContext("bank " + path_.string());
}

StatusOr<std::unique_ptr<Bank>> Bank::Open(const fs::path& path, bool verify_payload) {
  auto fail = [&](const std::string& what) {
    return Status::Error(fmt::format("bank {}: {}", path.string(), what));
  };
  // O_NONBLOCK: a FIFO (or a device) named like a bank must not block the open; it is refused
  // below as not a regular file. Regular files ignore the flag.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return fail(std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return fail("not a regular file");
  }
  const size_t bytes = static_cast<size_t>(st.st_size);
  if (bytes < kBankHeaderBytes) {
    ::close(fd);
    return fail(
        fmt::format("{} bytes is too short for a bank header: not a bank, or truncated", bytes));
  }
  void* map = ::mmap(nullptr, bytes, PROT_READ, MAP_SHARED, fd, 0);
  ::close(fd);
  if (map == MAP_FAILED) return fail(fmt::format("cannot map: {}", std::strerror(errno)));
  std::unique_ptr<Bank> bank(new Bank());
  bank->path_ = path;
  bank->mapping_ = std::shared_ptr<const void>(
      map, [bytes](const void* p) { ::munmap(const_cast<void*>(p), bytes); });
  bank->file_bytes_ = bytes;
  const auto* base = static_cast<const uint8_t*>(map);
  HeaderV1 h;
  std::memcpy(&h, base, sizeof h);
  CropGeometry crop;
  if (Status header_ok = CheckHeader(h, bytes, &crop); !header_ok.ok())
    return fail(header_ok.message());
  if (verify_payload) {
    const uint64_t got = XXH3_64bits(base + kBankHeaderBytes, h.file_bytes - kBankHeaderBytes);
    if (got != h.payload_hash) return fail("the contents are corrupt (payload hash mismatch)");
  }
  const std::string_view meta(reinterpret_cast<const char*>(base + h.metadata_offset),
                              h.metadata_bytes);
  auto parsed = ParseJsonLimited(meta, "metadata");
  if (!parsed.ok()) return fail(parsed.message());
  json metadata = std::move(parsed).value();
  if (!metadata.is_object()) return fail("the metadata is not a JSON object");
  if (auto c = metadata.find("crop");
      c != metadata.end() && (!c->is_string() || c->get<std::string>() != crop.ToString()))
    return fail(fmt::format("the metadata's crop {} contradicts the header's {}", c->dump(),
                            crop.ToString()));
  // Records hold the answers the tracker returns: a non-finite or non-unit gaze is refused here,
  // not carried into results.
  const auto* records = reinterpret_cast<const BankRecord*>(base + h.records_offset);
  for (uint64_t i = 0; i < h.count; ++i)
    if (Status r = CheckBankRecord(records[i]); !r.ok())
      return fail(fmt::format("record {}: {}", i, r.message()));
  bank->info_.crop = crop;
  bank->info_.count = h.count;
  bank->info_.stride = h.stride;
  bank->info_.quant_scale = h.quant_scale;
  bank->info_.quant_offset = h.quant_offset;
  bank->info_.payload_hash = h.payload_hash;
  bank->info_.metadata = std::move(metadata);
  bank->descriptors_ = base + h.descriptors_offset;
  bank->crops_ = bank->descriptors_;
  bank->records_ = reinterpret_cast<const BankRecord*>(base + h.records_offset);
  return bank;
}

// ---------------------------------------------------------------------------------------------
// Merging

StatusOr<MergeResult> MergeBanks(const std::vector<fs::path>& inputs, const fs::path& output,
                                 const IndexSet& expected) {
  if (inputs.empty()) return Status::Error("no banks to merge");
  std::vector<std::unique_ptr<Bank>> banks;
  json distribution;
  for (const fs::path& p : inputs) {
    std::error_code ec;
    if (fs::equivalent(p, output, ec))
      return Status::Error(fmt::format("{} is both an input and the output", p.string()));
    GB_ASSIGN_OR_RETURN(auto bank, Bank::Open(p));
    json d = bank->info().metadata;
    d.erase("indices");
    d.erase("provenance");
    if (banks.empty()) {
      distribution = d;
    } else {
      if (!(bank->crop() == banks[0]->crop()))
        return Status::Error(fmt::format("{} has crop geometry {}, {} has {}", p.string(),
                                         bank->crop().ToString(), inputs[0].string(),
                                         banks[0]->crop().ToString()));
      if (d != distribution)
        return Status::Error(fmt::format(
            "{} was made with other settings than {} (metadata differs beyond 'indices')",
            p.string(), inputs[0].string()));
    }
    banks.push_back(std::move(bank));
  }
  GB_ASSIGN_OR_RETURN(auto writer, BankWriter::Create(output, banks[0]->crop()));

  // k-way merge by sample index; every input is sorted by index (writers add in index order).
  using Head = std::pair<uint64_t, size_t>;  // (index, bank)
  std::priority_queue<Head, std::vector<Head>, std::greater<>> heads;
  std::vector<uint64_t> pos(banks.size(), 0);
  for (size_t b = 0; b < banks.size(); ++b)
    if (banks[b]->size() > 0) heads.push({banks[b]->record(0).index, b});
  const uint64_t stride = banks[0]->stride();
  const auto mod = static_cast<uint64_t>(expected.shard_count);
  uint64_t next = expected.start;
  auto advance_expected = [&](uint64_t i) {
    while (i < expected.start + expected.count &&
           i % mod != static_cast<uint64_t>(expected.shard_index))
      ++i;
    return i;
  };
  next = advance_expected(next);
  while (!heads.empty()) {
    const auto [index, b] = heads.top();
    heads.pop();
    if (index != next) {
      if (index < next)
        return Status::Error(fmt::format("sample index {} appears twice ({}) or out of order",
                                         index, inputs[b].string()));
      return Status::Error(fmt::format("sample index {} is missing from every input", next));
    }
    const uint64_t i = pos[b]++;
    GB_RETURN_IF_ERROR(writer->Add({banks[b]->crop_row(i), stride}, banks[b]->record(i)));
    next = advance_expected(next + 1);
    if (pos[b] < banks[b]->size()) heads.push({banks[b]->record(pos[b]).index, b});
  }
  if (next < expected.start + expected.count)
    return Status::Error(fmt::format("sample index {} is missing from every input", next));
  json meta = banks[0]->info().metadata;
  meta["indices"] = expected.ToJson();
  GB_RETURN_IF_ERROR(writer->Finish(meta));
  return MergeResult{writer->count()};
}

}  // namespace gazebank
