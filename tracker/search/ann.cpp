// SPDX-License-Identifier: MIT
#include "tracker/search/ann.h"

#include <omp.h>
#include <openssl/crypto.h>
#include <xxhash.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <nlohmann/json.hpp>
#include "core/bytes.h"
#include "core/json_limits.h"

#include "core/file_io.h"
#include "core/log.h"
#include "core/version.h"
#include "tracker/search/ann_backend.h"
#include "tracker/search/index_key.h"

namespace gazebank::tracker {

OmpThreads::OmpThreads(int threads) : saved_(omp_get_max_threads()) {
  omp_set_num_threads(ResolveThreadCount(threads));
}
OmpThreads::~OmpThreads() { omp_set_num_threads(saved_); }

namespace {

bool IsFaiss(const std::string& kind) { return kind.rfind("faiss-", 0) == 0; }

constexpr char kIndexMagic[8] = {'G', 'Z', 'B', 'A', 'N', 'N', '1', '\n'};
constexpr int kIndexFormat = 2;  // 2: signed (tracker/search/index_key.h)

}  // namespace

nlohmann::json BankIdentity(const Bank& bank) {
  return {{"payload_hash", fmt::format("{:016x}", bank.info().payload_hash)},
          {"rows", bank.size()},
          {"descriptor", bank.descriptor_spec().ToString()},
          {"crop", fmt::format("{}x{}", bank.crop().size.width, bank.crop().size.height)}};
}

Status AnnOptions::Check() const {
  if (std::find(AnnKinds().begin(), AnnKinds().end(), kind) == AnnKinds().end())
    return Status::Error(
        fmt::format("unknown index '{}' (one of {})", kind, fmt::join(AnnKinds(), ", ")));
  if (pca_dims < 1 || pca_dims > 4096) return Status::Error("pca_dims must be in 1..4096");
  if (pca_sample < 2) return Status::Error("pca_sample must be >= 2");
  if (branching < 2 || branching > 1024) return Status::Error("branching must be in 2..1024");
  if (iterations < 1 && iterations != -1)
    return Status::Error("iterations must be >= 1, or -1 to run k-means to convergence");
  if (nlist < 0) return Status::Error("nlist must be >= 0 (0: about 4 sqrt(rows))");
  if (hnsw_m < 2 || hnsw_m > 256) return Status::Error("hnsw_m must be in 2..256");
  if (ef_construction < 1) return Status::Error("ef_construction must be >= 1");
  if (pq_m < 1 || pq_m > 256) return Status::Error("pq_m must be in 1..256");
  if (kind == "faiss-ivfpq" && pca_dims % pq_m != 0)
    return Status::Error(
        fmt::format("pq_m {} must divide the reduced dimensions (pca_dims {})", pq_m, pca_dims));
  if (checks != -1 && checks < 1) return Status::Error("checks must be >= 1, or -1 for every leaf");
  if (nprobe < 1) return Status::Error("nprobe must be >= 1");
  if (ef_search < 1) return Status::Error("ef_search must be >= 1");
  if (rerank < 1) return Status::Error("rerank must be >= 1");
  return Status::Ok();
}

std::string AnnOptions::BuildKey() const {
  nlohmann::json j = {
      {"kind", kind}, {"pca_dims", pca_dims}, {"pca_sample", pca_sample}, {"seed", seed}};
  if (kind == "flann") {
    j["branching"] = branching;
    j["iterations"] = iterations;
  } else if (kind == "faiss-hnsw" || kind == "hnsw") {
    j["hnsw_m"] = hnsw_m;
    j["ef_construction"] = ef_construction;
  } else {
    j["nlist"] = nlist;
    j["cell_kmeans"] = "10 iterations, 64 rows per cell";  // fixed in tracker/search/ann_faiss.cpp
    if (kind == "faiss-ivfpq") j["pq_m"] = pq_m;
  }
  return j.dump();
}

AnnIndex::AnnIndex(const Bank& bank, const AnnOptions& options) : bank_(bank), options_(options) {}
AnnIndex::~AnnIndex() = default;

StatusOr<std::unique_ptr<AnnIndex>> AnnIndex::Build(const Bank& bank, const AnnOptions& options,
                                                    const Progress& progress) {
  GB_RETURN_IF_ERROR(options.Check().WithContext(options.kind));
  PinBlasToOneThread();  // the PCA (OpenCV's, on the system BLAS) and FAISS's k-means
  if (bank.size() < 2)
    return Status::Error(fmt::format("{}: the bank needs at least 2 samples", options.kind));
  if (bank.size() > static_cast<uint64_t>(std::numeric_limits<int32_t>::max()))
    return Status::Error(
        fmt::format("{}: {} rows are more than an index holds", options.kind, bank.size()));
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<AnnIndex> self(new AnnIndex(bank, options));
  if (progress) progress("reducing", 0);
  self->reduction_ = Reduction::Fit(bank, options.pca_dims, options.pca_sample);
  const int dims = self->reduction_.dims();
  if (options.kind == "faiss-ivfpq" && dims % options.pq_m != 0)
    return Status::Error(
        fmt::format("faiss-ivfpq: pq_m {} must divide the reduced dimensions ({} for this bank)",
                    options.pq_m, dims));
  const uint64_t n = bank.size();
  std::vector<float> reduced(n * dims);
  constexpr uint64_t kBlock = 4096;
  for (uint64_t b = 0; b < n; b += kBlock) {
    const uint64_t e = std::min(n, b + kBlock);
    self->reduction_.ProjectRows(bank, b, e, reduced.data() + b * dims);
    if (progress) progress("reducing", 0.5 * double(e) / double(n));
  }
  if (IsFaiss(options.kind)) {
    GB_ASSIGN_OR_RETURN(self->backend_,
                        BuildFaissBackend(options, std::move(reduced), n, dims, progress));
  } else if (options.kind == "hnsw") {
    GB_ASSIGN_OR_RETURN(self->backend_,
                        BuildHnswBackend(options, std::move(reduced), n, dims, progress));
  } else {
    GB_ASSIGN_OR_RETURN(self->backend_,
                        BuildFlannBackend(options, std::move(reduced), n, dims, progress));
  }
  self->build_seconds_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (progress) progress("built", 1);
  return self;
}

std::string AnnIndex::DescribeWith(const AnnOptions& search) const {
  return fmt::format("{} over pca {}, re-rank {}", backend_->Describe(search), reduction_.dims(),
                     search.rerank);
}

size_t AnnIndex::memory_bytes() const {
  return backend_->memory_bytes() +
         static_cast<size_t>(reduction_.dims() + 1) * reduction_.input_dims() * sizeof(float);
}

void AnnIndex::Search(QueryBatch queries, int k, std::vector<std::vector<Neighbor>>* out) const {
  SearchWith(options_, queries, k, out);
}

void AnnIndex::SearchWith(const AnnOptions& search, QueryBatch queries, int k,
                          std::vector<std::vector<Neighbor>>* out) const {
  GB_CHECK(k >= 1);
  const size_t nq = queries.size();
  out->assign(nq, {});
  if (nq == 0) return;
  const int count = static_cast<int>(std::min<uint64_t>(bank_.size(), std::max(search.rerank, k)));
  const cv::Mat1f reduced = reduction_.ProjectQueries(queries.data(), nq);
  std::vector<std::vector<uint64_t>> rows;
  backend_->Candidates(search, reduced.ptr<float>(), static_cast<int>(nq), count, &rows);
  const int pixels = bank_.crop().descriptor_length();
  for (size_t i = 0; i < nq; ++i) {
    std::vector<Neighbor>& v = (*out)[i];
    for (uint64_t row : rows[i])
      v.push_back({row, DescriptorSad(queries[i], bank_.descriptor(row), bank_.stride()), 0.0f});
    FinaliseNeighbors(&v, k, pixels);
  }
}

namespace {
class AnnView final : public KnnIndex {
 public:
  AnnView(const AnnIndex& index, const AnnOptions& o) : index_(index), options_(o) {}
  void Search(QueryBatch q, int k, std::vector<std::vector<Neighbor>>* out) const override {
    index_.SearchWith(options_, q, k, out);
  }
  std::string Describe() const override { return index_.DescribeWith(options_); }
  size_t memory_bytes() const override { return index_.memory_bytes(); }

 private:
  const AnnIndex& index_;
  AnnOptions options_;
};
}  // namespace

std::unique_ptr<KnnIndex> AnnIndex::WithSearchOptions(const AnnOptions& search) const {
  return std::make_unique<AnnView>(*this, search);
}

// ---------------------------------------------------------------------------------------------
// Saved indexes: magic, u64 header length, header JSON (format, build options, the bank it was
// built for), u64 payload length, u64 XXH3-64 of the payload, the HMAC-SHA256 of header and
// payload under this user's key (tracker/search/index_key.h), payload (the PCA basis, then the
// backend's bytes). The hash names corruption; the signature keeps files this user did not write
// away from the FAISS and FLANN deserialisers, which are not safe on crafted input.

StatusOr<std::string> AnnIndex::BackendBytes() const { return backend_->Serialize(); }

std::filesystem::path DefaultIndexPath(const std::filesystem::path& bank_path,
                                       const std::string& kind) {
  return bank_path.string() + "." + kind;
}

Status AnnIndex::Save(const std::filesystem::path& path) const {
  GB_ASSIGN_OR_RETURN(const std::string backend, backend_->Serialize());
  std::string payload;
  reduction_.AppendTo(&payload);
  payload += backend;
  const nlohmann::json header = {
      {"format", kIndexFormat},      {"build", nlohmann::json::parse(options_.BuildKey())},
      {"bank", BankIdentity(bank_)}, {"build_seconds", build_seconds_},
      {"blas", BlasName()},          {"gazebank", GazebankVersion()}};
  const std::string h = header.dump();
  GB_ASSIGN_OR_RETURN(const std::string key, IndexSigningKey());
  const std::string mac = IndexMac(key, h, payload);
  if (mac.size() != kIndexMacBytes) return Status::Error("cannot sign the index (OpenSSL HMAC)");
  std::string file(kIndexMagic, sizeof kIndexMagic);
  AppendBytes(&file, static_cast<uint64_t>(h.size()));
  file += h;
  AppendBytes(&file, static_cast<uint64_t>(payload.size()));
  AppendBytes(&file, static_cast<uint64_t>(XXH3_64bits(payload.data(), payload.size())));
  file += mac;
  file += payload;
  return WriteFileAtomic(path, std::string_view(file));
}

StatusOr<std::unique_ptr<AnnIndex>> AnnIndex::Load(const Bank& bank,
                                                   const std::filesystem::path& path,
                                                   const AnnOptions& search) {
  auto fail = [&](const std::string& why) {
    return Status::Error(fmt::format("index {}: {}", path.string(), why));
  };
  PinBlasToOneThread();  // queries are projected with the system BLAS
  GB_ASSIGN_OR_RETURN(const std::string file, ReadFile(path));
  if (file.size() < sizeof kIndexMagic ||
      std::memcmp(file.data(), kIndexMagic, sizeof kIndexMagic) != 0)
    return fail("not a gazebank index file (wrong magic bytes)");
  size_t off = sizeof kIndexMagic;
  uint64_t hlen = 0;
  if (!TakeBytes(file, &off, &hlen) || hlen > file.size() - off) return fail("truncated header");
  const std::string_view header_text = std::string_view(file).substr(off, hlen);
  auto parsed = ParseJsonLimited(header_text, "the header");
  off += hlen;
  if (!parsed.ok()) return fail(parsed.message());
  const nlohmann::json header = std::move(parsed).value();
  if (!header.is_object()) return fail("the header is not a JSON object");
  const nlohmann::json format = header.value("format", nlohmann::json(0));
  if (format != kIndexFormat)
    return fail(fmt::format("format {} is not supported (this build reads {}{})", format.dump(),
                            kIndexFormat, format == 1 ? ", signed; format 1 was unsigned" : ""));
  uint64_t plen = 0, phash = 0;
  if (!TakeBytes(file, &off, &plen) || !TakeBytes(file, &off, &phash) ||
      file.size() - off < kIndexMacBytes || plen != file.size() - off - kIndexMacBytes)
    return fail("truncated or trailing data");
  const std::string_view stored_mac = std::string_view(file).substr(off, kIndexMacBytes);
  off += kIndexMacBytes;
  if (XXH3_64bits(file.data() + off, plen) != phash)
    return fail("the contents are corrupt (payload hash mismatch)");
  {
    auto key = IndexSigningKey();
    if (!key.ok()) return fail(key.message());
    const std::string mac = IndexMac(*key, header_text, std::string_view(file).substr(off));
    if (mac.size() != kIndexMacBytes ||
        CRYPTO_memcmp(mac.data(), stored_mac.data(), mac.size()) != 0) {
      auto where = IndexKeyPath();
      return fail(fmt::format(
          "it was not written with this user's index signing key ({}), so it is not read: "
          "indexes are only loaded from files this user's gazebank wrote; rebuild it with "
          "`gazebank index-build --bank {} --index ...`",
          where.ok() ? where->string() : "none", bank.path().string()));
    }
  }
  const nlohmann::json want = BankIdentity(bank);
  if (!header.contains("bank") || header["bank"] != want)
    return fail(fmt::format(
        "it was built for another bank ({}), not this one ({}); rebuild it with `gazebank "
        "index-build --bank {} --index ...`",
        header.contains("bank") ? header["bank"].dump() : "unknown", want.dump(),
        bank.path().string()));
  AnnOptions o = search;
  if (!header.contains("build") || !JsonNumbersAreIntegers(header["build"]))
    return fail("the build options are missing or not integers");
  try {
    const nlohmann::json& b = header.at("build");
    o.kind = b.at("kind").get<std::string>();
    o.pca_dims = b.at("pca_dims").get<int>();
    o.pca_sample = b.at("pca_sample").get<int>();
    o.seed = b.at("seed").get<uint64_t>();
    o.branching = b.value("branching", o.branching);
    o.iterations = b.value("iterations", o.iterations);
    o.hnsw_m = b.value("hnsw_m", o.hnsw_m);
    o.ef_construction = b.value("ef_construction", o.ef_construction);
    o.nlist = b.value("nlist", o.nlist);
    o.pq_m = b.value("pq_m", o.pq_m);
  } catch (const std::exception& e) {
    return fail(fmt::format("the build options are unreadable: {}", e.what()));
  }
  if (o.kind != search.kind)
    return fail(fmt::format("it holds a {} index, not {}", o.kind, search.kind));
  GB_RETURN_IF_ERROR(o.Check().WithContext(fmt::format("index {}", path.string())));
  const std::string_view payload = std::string_view(file).substr(off);
  size_t poff = 0;
  std::unique_ptr<AnnIndex> self(new AnnIndex(bank, o));
  GB_ASSIGN_OR_RETURN(self->reduction_,
                      Reduction::Parse(payload, &poff).WithContext(path.string()));
  if (self->reduction_.crop_size() != bank.crop().size) return fail("PCA basis of another crop");
  const std::string_view rest = payload.substr(poff);
  const int dims = self->reduction_.dims();
  auto backend = IsFaiss(o.kind)    ? LoadFaissBackend(o, rest, bank.size(), dims)
                 : o.kind == "hnsw" ? LoadHnswBackend(o, rest, bank.size(), dims)
                                    : LoadFlannBackend(o, rest, bank.size(), dims);
  if (!backend.ok()) return fail(backend.message());
  self->backend_ = std::move(backend).value();
  self->build_seconds_ = header.value("build_seconds", 0.0);
  return self;
}

}  // namespace gazebank::tracker
