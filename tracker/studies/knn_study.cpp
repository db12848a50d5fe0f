// SPDX-License-Identifier: MIT
#include "tracker/studies/knn_study.h"

#include <malloc.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>

#include <fmt/format.h>

#include "core/angles.h"
#include "core/log.h"
#include "core/progress.h"
#include "core/random.h"
#include "tracker/gaze/gaze.h"

namespace gazebank::tracker {

namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// Median wall time of searching `batch` queries at once, over `rounds` different batches.
double TimeSearch(const KnnIndex& index, const GazeQueries& q, int batch, int rounds) {
  std::vector<double> ms;
  const size_t n = q.eyes.size();
  for (int r = 0; r < rounds; ++r) {
    std::vector<const uint8_t*> ptrs;
    for (int b = 0; b < batch; ++b) ptrs.push_back(q.eyes[(r * batch + b) % n].match_data());
    std::vector<std::vector<Neighbor>> out;
    const auto t0 = std::chrono::steady_clock::now();
    index.Search(ptrs, 1, &out);
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return Median(ms);
}

// Every query's k nearest, `batch` queries per search (exact search reads the bank once a batch).
std::vector<std::vector<Neighbor>> SearchAll(const KnnIndex& index, const GazeQueries& q, int k,
                                             size_t batch = 32) {
  std::vector<std::vector<Neighbor>> all;
  for (size_t b = 0; b < q.eyes.size(); b += batch) {
    std::vector<const uint8_t*> ptrs;
    for (size_t j = b; j < std::min(q.eyes.size(), b + batch); ++j)
      ptrs.push_back(q.eyes[j].match_data());
    std::vector<std::vector<Neighbor>> out;
    index.Search(ptrs, k, &out);
    for (auto& o : out) all.push_back(std::move(o));
  }
  return all;
}

void AddAccuracyRows(const Bank& bank, const GazeQueries& q,
                     const std::vector<std::vector<Neighbor>>& found,
                     const std::vector<std::vector<Neighbor>>* exact, const KnnStudyRow& base,
                     const std::vector<int>& ks, std::vector<KnnStudyRow>* rows) {
  double recall = 1;
  if (exact) {
    int hits = 0;
    for (size_t i = 0; i < found.size(); ++i)
      hits += !found[i].empty() && !(*exact)[i].empty() && found[i][0].sad == (*exact)[i][0].sad;
    recall = found.empty() ? 0 : static_cast<double>(hits) / found.size();
  }
  for (int k : ks) {
    std::vector<double> err;
    for (size_t i = 0; i < found.size(); ++i) {
      std::vector<Neighbor> nb(found[i].begin(),
                               found[i].begin() + std::min<size_t>(k, found[i].size()));
      const GazeEstimate e = EstimateGaze(bank, q.eyes[i].transform, nb);
      err.push_back(RadToDeg(AngularDistanceRad(e.gaze_in_camera, q.truth[i])));
    }
    KnnStudyRow row = base;
    row.k = k;
    row.recall_at_1 = recall;
    const ErrorSummary s = Summarise(err);
    row.median_error_deg = s.median;
    row.mean_error_deg = s.mean;
    rows->push_back(row);
  }
}

}  // namespace

std::vector<KnnStudyRow> RunKnnStudy(const Bank& full, const GazeQueries& q,
                                     const KnnStudyOptions& o, bool timing_only) {
  std::vector<uint64_t> sizes = o.sizes;
  if (sizes.empty()) {
    for (uint64_t s : {10000ull, 30000ull, 100000ull, 300000ull, 1000000ull})
      if (s <= full.size()) sizes.push_back(s);
    if (sizes.empty() || sizes.back() != full.size()) sizes.push_back(full.size());
  }
  const int kmax = *std::max_element(o.ks.begin(), o.ks.end());
  std::vector<KnnStudyRow> rows;
  for (uint64_t size : sizes) {
    const std::unique_ptr<Bank> bank = full.Prefix(size);
    const double bank_mb = bank->size() * (bank->stride() + sizeof(BankRecord)) / 1e6;
    ExactIndex exact(*bank, o.threads);
    KnnStudyRow base;
    base.bank_size = bank->size();
    base.index = "exact";
    const int exact_timed = o.exact_timed_queries > 0 ? o.exact_timed_queries : o.timed_queries;
    base.ms_per_query = TimeSearch(exact, q, 1, exact_timed);
    base.ms_per_pair = TimeSearch(exact, q, 2, exact_timed);
    base.resident_mb = ResidentAnonMb();
    base.memory_mb = bank_mb;
    base.accuracy_measured = !timing_only;
    GB_LOG_INFO("bank {}: exact {:.2f} ms/query, {:.2f} ms/pair", size, base.ms_per_query,
                base.ms_per_pair);
    std::vector<std::vector<Neighbor>> exact_found;
    if (!timing_only) {
      exact_found = SearchAll(exact, q, kmax, 128);
      AddAccuracyRows(*bank, q, exact_found, nullptr, base, o.ks, &rows);
    } else {
      rows.push_back(base);
    }
    for (const std::string& kind : o.methods) {
      for (int dims : o.pca_dims) {
        AnnOptions ao = o.build;
        ao.kind = kind;
        ao.pca_dims = dims;
        ao.rerank = std::max(o.rerank, kmax);
        ao.threads = o.threads;
        auto built = AnnIndex::Build(*bank, ao);
        if (!built.ok()) {
          GB_LOG_WARN("bank {}: {}", size, built.message());
          continue;
        }
        const AnnIndex& index = **built;
        GB_LOG_INFO("bank {}: built {} in {:.1f} s", size, kind, index.build_seconds());
        const auto it = o.efforts.find(kind);
        for (int effort : it != o.efforts.end() ? it->second : DefaultEfforts(kind)) {
          AnnOptions run = ao;
          run.checks = run.nprobe = run.ef_search = effort;
          auto searcher = index.WithSearchOptions(run);
          KnnStudyRow r = base;
          r.index = kind;
          r.pca_dims = dims;
          r.knob = kind == "flann"                          ? "checks"
                   : kind == "faiss-hnsw" || kind == "hnsw" ? "efSearch"
                                                            : "nprobe";
          r.effort = effort;
          r.rerank = run.rerank;
          r.build_s = index.build_seconds();
          r.memory_mb = bank_mb + index.memory_bytes() / 1e6;
          r.ms_per_query = TimeSearch(*searcher, q, 1, o.timed_queries);
          r.ms_per_pair = TimeSearch(*searcher, q, 2, o.timed_queries);
          r.resident_mb = ResidentAnonMb();
          GB_LOG_INFO("bank {}: {} {:.3f} ms/query", size, searcher->Describe(), r.ms_per_query);
          if (!timing_only) {
            AddAccuracyRows(*bank, q, SearchAll(*searcher, q, kmax), &exact_found, r, o.ks, &rows);
          } else {
            rows.push_back(r);
          }
        }
      }
    }
  }
  return rows;
}

std::vector<int> DefaultEfforts(const std::string& kind) {
  if (kind == "flann") return {32, 64, 128, 256, 512, 1024};
  if (kind == "faiss-hnsw" || kind == "hnsw") return {16, 32, 64, 128, 256};
  return {1, 2, 4, 8, 16, 32, 64};
}

std::string KnnStudyRow::Name() const {
  if (index == "exact") return "exact";
  return fmt::format("{} pca{} {}{}", index, pca_dims, knob, effort);
}

std::string KnnStudyCsv(const std::vector<KnnStudyRow>& rows) {
  std::string out =
      "bank_size,index,pca_dims,knob,effort,rerank,k,ms_per_query,ms_per_pair,recall_at_1,"
      "median_gaze_error_deg,mean_gaze_error_deg,memory_mb,build_s,accuracy_measured,"
      "resident_mb\n";
  for (const auto& r : rows)
    out += fmt::format(
        "{},{},{},{},{},{},{},{:.4f},{:.4f},{:.4f},{:.3f},{:.3f},{:.1f},{:.2f},{},{:.0f}\n",
        r.bank_size, r.index, r.pca_dims, r.knob, r.effort, r.rerank, r.k, r.ms_per_query,
        r.ms_per_pair, r.recall_at_1, r.median_error_deg, r.mean_error_deg, r.memory_mb, r.build_s,
        r.accuracy_measured ? 1 : 0, r.resident_mb);
  return out;
}

cv::Mat KnnStudyPlot(const std::vector<KnnStudyRow>& rows, uint64_t bank_size,
                     const std::string& metric, const std::string& title) {
  const bool recall = metric == "recall";
  auto value = [&](const KnnStudyRow& r) { return recall ? r.recall_at_1 : r.median_error_deg; };
  std::map<std::string, std::vector<const KnnStudyRow*>> curves;
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (const auto& r : rows) {
    if (r.k != 1 || !r.accuracy_measured || r.bank_size != bank_size) continue;
    curves[r.index == "exact" ? "exact" : fmt::format("{} pca{}", r.index, r.pca_dims)].push_back(
        &r);
    xmin = std::min(xmin, std::log10(std::max(1e-3, r.ms_per_query)));
    xmax = std::max(xmax, std::log10(std::max(1e-3, r.ms_per_query)));
    ymin = std::min(ymin, value(r));
    ymax = std::max(ymax, value(r));
  }
  const int W = 900, H = 560, L = 70, R = 230, T = 40, B = 60;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  if (curves.empty()) return img;
  xmin = std::floor(xmin), xmax = std::max(xmin + 1, std::ceil(xmax));
  double ystep = 1;
  if (recall) {
    ymin = std::max(0.0, std::floor(ymin * 10) / 10), ymax = 1.0, ystep = 0.1;
    if (ymax - ymin < 0.1) ymin = ymax - 0.1;
  } else {
    ymin = std::floor(ymin - 0.5), ymax = std::ceil(ymax + 0.5);
  }
  auto px = [&](double ms, double y) {
    const double fx = (std::log10(std::max(1e-3, ms)) - xmin) / (xmax - xmin);
    const double fy = (y - ymin) / (ymax - ymin);
    return cv::Point(L + static_cast<int>(fx * (W - L - R)),
                     H - B - static_cast<int>(fy * (H - T - B)));
  };
  const cv::Scalar black(0, 0, 0), grey(210, 210, 210);
  for (double e = xmin; e <= xmax + 1e-9; e += 1) {
    const cv::Point p = px(std::pow(10, e), ymin);
    cv::line(img, {p.x, T}, {p.x, H - B}, grey);
    cv::putText(img, fmt::format("{:g}", std::pow(10, e)), {p.x - 12, H - B + 18},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  }
  for (double y = ymin; y <= ymax + 1e-9; y += ystep) {
    const cv::Point p = px(std::pow(10, xmin), y);
    cv::line(img, {L, p.y}, {W - R, p.y}, grey);
    cv::putText(img, fmt::format("{:g}", y), {L - 40, p.y + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                black, 1, cv::LINE_AA);
  }
  cv::rectangle(img, {L, T}, {W - R, H - B}, black);
  cv::putText(img, "ms per query (log)", {L + (W - L - R) / 2 - 70, H - 20},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1, cv::LINE_AA);
  cv::putText(img,
              fmt::format("{}, {}k rows", recall ? "recall@1" : "median gaze error (deg), k=1",
                          bank_size / 1000),
              {8, T - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1, cv::LINE_AA);
  cv::putText(img, title, {L + 300, T - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  const cv::Scalar palette[] = {{0, 0, 0},      {200, 60, 20},  {20, 140, 20}, {20, 20, 200},
                                {160, 20, 160}, {20, 150, 180}, {120, 120, 0}, {80, 80, 80}};
  int ci = 0;
  for (const auto& [name, pts] : curves) {
    const cv::Scalar c = palette[ci % 8];
    std::vector<const KnnStudyRow*> sorted = pts;
    std::sort(sorted.begin(), sorted.end(), [](auto* a, auto* b) { return a->effort < b->effort; });
    for (size_t i = 0; i < sorted.size(); ++i) {
      const cv::Point p = px(sorted[i]->ms_per_query, value(*sorted[i]));
      cv::circle(img, p, 4, c, cv::FILLED, cv::LINE_AA);
      if (i > 0)
        cv::line(img, px(sorted[i - 1]->ms_per_query, value(*sorted[i - 1])), p, c, 2, cv::LINE_AA);
      if (!sorted[i]->knob.empty())
        cv::putText(img, std::to_string(sorted[i]->effort), p + cv::Point(5, -6),
                    cv::FONT_HERSHEY_SIMPLEX, 0.35, c, 1, cv::LINE_AA);
    }
    const int ly = T + 18 + 20 * ci;
    cv::line(img, {W - R + 12, ly - 4}, {W - R + 32, ly - 4}, c, 2, cv::LINE_AA);
    cv::putText(img, name, {W - R + 38, ly}, cv::FONT_HERSHEY_SIMPLEX, 0.45, c, 1, cv::LINE_AA);
    ++ci;
  }
  return img;
}

double ReadBandwidthGBps(const Bank& bank, int threads) {
  const int nt = ResolveThreadCount(threads);
  const size_t bytes = bank.size() * bank.stride();
  // 64-byte generic vectors: the compiler uses the widest loads the build targets.
  using Block = uint64_t __attribute__((vector_size(64)));
  const auto* base = reinterpret_cast<const Block*>(bank.descriptors());
  const int64_t blocks = static_cast<int64_t>(bytes / sizeof(Block));
  std::vector<double> gbps;
  uint64_t sink = 0;
  for (int pass = 0; pass < 5; ++pass) {
    const auto t0 = std::chrono::steady_clock::now();
    uint64_t acc = 0;
#pragma omp parallel num_threads(nt) reduction(^ : acc)
    {
      // Four independent chains, in the same chunks of rows the exact scan's threads take.
      Block m0 = {}, m1 = {}, m2 = {}, m3 = {};
      const int64_t quads = blocks / 4;
#pragma omp for schedule(static, 4096) nowait
      for (int64_t i = 0; i < quads; ++i) {
        m0 ^= base[4 * i], m1 ^= base[4 * i + 1], m2 ^= base[4 * i + 2], m3 ^= base[4 * i + 3];
      }
      const Block mine = m0 ^ m1 ^ m2 ^ m3;
      for (int j = 0; j < 8; ++j) acc ^= mine[j];
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sink += acc;
    gbps.push_back(bytes / s / 1e9);
  }
  if (sink == 42) GB_LOG_DEBUG("read bandwidth checksum {}", sink);  // keeps the reads
  return Median(gbps);
}

Status WriteTiledBank(const Bank& bank, uint64_t rows, const std::filesystem::path& path) {
  if (bank.size() == 0) return Status::Error("cannot tile an empty bank");
  GB_ASSIGN_OR_RETURN(auto w, BankWriter::Create(path, bank.crop()));
  for (uint64_t i = 0; i < rows; ++i) {
    const uint64_t src = i % bank.size();
    BankRecord r = bank.record(src);
    r.index = i;
    GB_RETURN_IF_ERROR(w->Add({bank.crop_row(src), bank.stride()}, r));
  }
  return w->Finish({{"generator", "gazebank bench knn (tiled, timing only)"},
                    {"tiled_from", bank.path().string()}});
}

Status JitterOptions::Check() const {
  auto bad = [](double v, double most) { return !std::isfinite(v) || v < 0 || v > most; };
  if (bad(shift_px, 4)) return Status::Error(fmt::format("shift {} px: 0 to 4", shift_px));
  if (bad(gain, 0.5)) return Status::Error(fmt::format("gain {}: 0 to 0.5", gain));
  if (bad(bias, 64)) return Status::Error(fmt::format("bias {}: 0 to 64 grey levels", bias));
  if (bad(noise, 32)) return Status::Error(fmt::format("noise {}: 0 to 32 grey levels", noise));
  return Status::Ok();
}

Status WriteJitteredBank(const Bank& bank, uint64_t rows, const JitterOptions& o,
                         const std::filesystem::path& path, bool progress) {
  if (bank.size() == 0) return Status::Error("cannot grow an empty bank");
  GB_RETURN_IF_ERROR(o.Check());
  const CropGeometry& crop = bank.crop();
  const int w = crop.size.width, h = crop.size.height;
  const size_t stride = bank.stride();
  GB_ASSIGN_OR_RETURN(auto writer, BankWriter::Create(path, crop));
  ProgressOptions po;
  po.label = "jitter";
  po.enabled = progress;
  ProgressReporter bar(rows, po);
  // Noise comes from one table of normal draws (from the seed), read from a random place per row:
  // a draw per pixel would make writing 10M rows take far longer than searching them.
  constexpr uint32_t kNoiseTable = 1 << 16;
  std::vector<float> noise(kNoiseTable);
  {
    RandomStream rng(o.seed, 0, "bank-jitter-noise");
    for (float& v : noise) v = static_cast<float>(o.noise * rng.Normal());
  }
  // Blocks of rows made in parallel, each row from its own random stream, then written in order.
  constexpr uint64_t kBlock = 8192;
  std::vector<uint8_t> block(kBlock * stride);
  for (uint64_t b = 0; b < rows; b += kBlock) {
    const uint64_t e = std::min(rows, b + kBlock);
    std::fill(block.begin(), block.end(), 0);
#pragma omp parallel for schedule(static)
    for (int64_t i = static_cast<int64_t>(b); i < static_cast<int64_t>(e); ++i) {
      const uint64_t src = static_cast<uint64_t>(i) % bank.size();
      uint8_t* dst = block.data() + (i - b) * stride;
      const cv::Mat in(h, w, CV_8U, const_cast<uint8_t*>(bank.crop_row(src)));
      cv::Mat out(h, w, CV_8U, dst);
      if (static_cast<uint64_t>(i) < bank.size()) {
        in.copyTo(out);
        continue;
      }
      RandomStream rng(o.seed, static_cast<uint64_t>(i), "bank-jitter");
      const double dx = rng.Uniform(-o.shift_px, o.shift_px);
      const double dy = rng.Uniform(-o.shift_px, o.shift_px);
      const double gain = 1 + rng.Uniform(-o.gain, o.gain), bias = rng.Uniform(-o.bias, o.bias);
      const cv::Matx23d shift(1, 0, dx, 0, 1, dy);
      cv::Mat moved;
      cv::warpAffine(in, moved, shift, in.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
      uint32_t at = rng.UniformInt(kNoiseTable);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x, at = (at + 1) % kNoiseTable) {
          const double v = gain * moved.at<uint8_t>(y, x) + bias + noise[at];
          out.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(v);
        }
    }
    for (uint64_t i = b; i < e; ++i) {
      BankRecord r = bank.record(i % bank.size());
      r.index = i;
      GB_RETURN_IF_ERROR(writer->Add({block.data() + (i - b) * stride, stride}, r));
    }
    bar.Add(e - b);
  }
  bar.Done();
  nlohmann::json meta = bank.info().metadata;
  meta.erase("indices");  // its rows are not rendered sample indices
  meta["generator"] = "gazebank bench jitter-bank (rows varied from another bank; not a render)";
  meta["jittered_from"] = {{"path", bank.path().string()},
                           {"rows", bank.size()},
                           {"payload_hash", fmt::format("{:016x}", bank.info().payload_hash)}};
  meta["jitter"] = {{"seed", o.seed},
                    {"shift_px", o.shift_px},
                    {"gain", o.gain},
                    {"bias", o.bias},
                    {"noise", o.noise}};
  return writer->Finish(meta);
}

double ResidentAnonMb() {
  malloc_trim(0);  // freed build buffers go back to the system before counting
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("RssAnon:", 0) == 0) return std::atof(line.c_str() + 8) / 1024.0;
  return 0;
}

}  // namespace gazebank::tracker
