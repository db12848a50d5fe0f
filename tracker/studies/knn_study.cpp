// SPDX-License-Identifier: MIT
#include "tracker/studies/knn_study.h"

#include <malloc.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>

#include <fmt/format.h>

#include "core/angles.h"
#include "core/check.h"
#include "core/log.h"
#include "core/progress.h"
#include "core/random.h"
#include "tracker/gaze/gaze.h"
#include "tracker/search/reduction.h"

namespace gazebank::tracker {

namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// Median wall time of searching `batch` queries at once, over `rounds` different batches, after
// an untimed pass over the same batches (the first setting timed after a 1M-row hnsw build
// measured 1.8-2.5x the same search timed next; a pass over 100 queries was not enough).
double TimeSearch(const KnnIndex& index, const GazeQueries& q, int batch, int rounds) {
  std::vector<double> ms;
  const size_t n = q.eyes.size();
  for (int r = 0; r < rounds; ++r) {
    std::vector<const uint8_t*> ptrs;
    for (int b = 0; b < batch; ++b) ptrs.push_back(q.eyes[(r * batch + b) % n].match_data());
    std::vector<std::vector<Neighbor>> out;
    index.Search(ptrs, 1, &out);
  }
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

// The frame and curves both study plots draw: a 900x560 canvas, grid lines with labels at the
// given ticks (pixel positions), a box, an axis label, a heading and a title; curves as dots
// joined by lines, each with an optional label per dot and a legend entry.
struct StudyPlot {
  static constexpr int W = 900, H = 560, L = 70, R = 230, T = 40, B = 60;
  cv::Mat img = cv::Mat(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  int curves = 0;

  void Frame(const std::vector<std::pair<int, std::string>>& xticks,
             const std::vector<std::pair<int, std::string>>& yticks, const std::string& xlabel,
             const std::string& heading, const std::string& title, int title_x) {
    const cv::Scalar black(0, 0, 0), grey(210, 210, 210);
    for (const auto& [x, label] : xticks) {
      cv::line(img, {x, T}, {x, H - B}, grey);
      cv::putText(img, label, {x - 12, H - B + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1,
                  cv::LINE_AA);
    }
    for (const auto& [y, label] : yticks) {
      cv::line(img, {L, y}, {W - R, y}, grey);
      cv::putText(img, label, {L - 40, y + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1,
                  cv::LINE_AA);
    }
    cv::rectangle(img, {L, T}, {W - R, H - B}, black);
    const int label_w = cv::getTextSize(xlabel, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, nullptr).width;
    cv::putText(img, xlabel, {L + (W - L - R - label_w) / 2, H - 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                black, 1, cv::LINE_AA);
    cv::putText(img, heading, {8, T - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1, cv::LINE_AA);
    cv::putText(img, title, {title_x, T - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1,
                cv::LINE_AA);
  }

  void Curve(const std::string& name, const std::vector<cv::Point>& points,
             const std::vector<std::string>& labels) {
    static const cv::Scalar palette[] = {{0, 0, 0},     {200, 60, 20},  {20, 140, 20},
                                         {20, 20, 200}, {160, 20, 160}, {20, 150, 180},
                                         {120, 120, 0}, {80, 80, 80}};
    const cv::Scalar c = palette[curves % 8];
    for (size_t i = 0; i < points.size(); ++i) {
      cv::circle(img, points[i], 4, c, cv::FILLED, cv::LINE_AA);
      if (i > 0) cv::line(img, points[i - 1], points[i], c, 2, cv::LINE_AA);
      if (i < labels.size() && !labels[i].empty())
        cv::putText(img, labels[i], points[i] + cv::Point(5, -6), cv::FONT_HERSHEY_SIMPLEX, 0.35, c,
                    1, cv::LINE_AA);
    }
    const int ly = T + 18 + 20 * curves;
    cv::line(img, {W - R + 12, ly - 4}, {W - R + 32, ly - 4}, c, 2, cv::LINE_AA);
    cv::putText(img, name, {W - R + 38, ly}, cv::FONT_HERSHEY_SIMPLEX, 0.45, c, 1, cv::LINE_AA);
    ++curves;
  }
};

}  // namespace

std::vector<RerankBoundRow> RerankBounds(const Bank& bank, const GazeQueries& q,
                                         const std::vector<uint64_t>& nearest, int pca_dims,
                                         int pca_sample, const std::vector<int>& reranks) {
  GB_CHECK(nearest.size() == q.eyes.size());
  const Reduction red = Reduction::Fit(bank, pca_dims, pca_sample);
  const int d = red.dims();
  const uint64_t n_rows = bank.size();
  // Every row reduced once, in chunks (the same projection for a query's nearest row as for the
  // rows it is compared with).
  std::vector<float> rows(n_rows * d);
  constexpr uint64_t kChunk = 1 << 14;
  cv::parallel_for_(cv::Range(0, static_cast<int>((n_rows + kChunk - 1) / kChunk)),
                    [&](const cv::Range& r) {
                      for (int c = r.start; c < r.end; ++c) {
                        const uint64_t a = c * kChunk, b = std::min(n_rows, a + kChunk);
                        red.ProjectRows(bank, a, b, rows.data() + a * d);
                      }
                    });
  std::vector<const uint8_t*> ptrs;
  for (const PreparedEye& e : q.eyes) ptrs.push_back(e.match_data());
  const cv::Mat1f queries = red.ProjectQueries(ptrs.data(), ptrs.size());
  auto dist = [&](int qi, uint64_t row) {
    const float* a = queries.ptr<float>(qi);
    const float* b = rows.data() + row * d;
    float s = 0;
    for (int j = 0; j < d; ++j) s += (a[j] - b[j]) * (a[j] - b[j]);
    return s;
  };
  // For each query, how many rows are nearer than its exact nearest row in the reduced space.
  std::vector<uint64_t> nearer(q.eyes.size(), 0);
  cv::parallel_for_(cv::Range(0, static_cast<int>(q.eyes.size())), [&](const cv::Range& r) {
    for (int qi = r.start; qi < r.end; ++qi) {
      const float target = dist(qi, nearest[qi]);
      uint64_t count = 0;
      for (uint64_t row = 0; row < n_rows; ++row) count += dist(qi, row) < target;
      nearer[qi] = count;
    }
  });
  std::vector<RerankBoundRow> out;
  for (int rerank : reranks) {
    size_t hits = 0;
    for (uint64_t c : nearer) hits += c < static_cast<uint64_t>(rerank);
    out.push_back(
        {n_rows, d, rerank, nearer.empty() ? 0.0 : static_cast<double>(hits) / nearer.size()});
  }
  return out;
}

std::string RerankBoundCsv(const std::vector<RerankBoundRow>& rows) {
  std::string out = "bank_size,pca_dims,rerank,recall_at_1_bound\n";
  for (const auto& r : rows)
    out += fmt::format("{},{},{},{:.4f}\n", r.bank_size, r.pca_dims, r.rerank, r.recall_bound);
  return out;
}

cv::Mat RerankBoundPlot(const std::vector<RerankBoundRow>& rows, const std::string& title) {
  std::map<std::string, std::vector<const RerankBoundRow*>> curves;
  double xmax = 1, ymin = 1;
  for (const auto& r : rows) {
    curves[fmt::format("{}k rows, pca{}", r.bank_size / 1000, r.pca_dims)].push_back(&r);
    xmax = std::max(xmax, std::log2(std::max(1, r.rerank)));
    ymin = std::min(ymin, r.recall_bound);
  }
  StudyPlot plot;
  using P = StudyPlot;
  if (curves.empty()) return plot.img;
  xmax = std::ceil(xmax);
  ymin = std::min(0.9, std::floor(ymin * 10) / 10);
  auto px = [&](int rerank, double y) {
    const double fx = std::log2(std::max(1, rerank)) / xmax;
    const double fy = (y - ymin) / (1.0 - ymin);
    return cv::Point(P::L + static_cast<int>(fx * (P::W - P::L - P::R)),
                     P::H - P::B - static_cast<int>(fy * (P::H - P::T - P::B)));
  };
  std::vector<std::pair<int, std::string>> xticks, yticks;
  for (int e = 0; e <= static_cast<int>(xmax); ++e)
    xticks.push_back({px(1 << e, ymin).x, std::to_string(1 << e)});
  for (double y = ymin; y <= 1.0 + 1e-9; y += 0.1)
    yticks.push_back({px(1, y).y, fmt::format("{:.1f}", y)});
  plot.Frame(xticks, yticks, "candidates re-ranked exactly (log)",
             "recall@1 bound of the reduced space", title, P::L + 360);
  for (const auto& [name, pts] : curves) {
    std::vector<cv::Point> points;
    for (const RerankBoundRow* r : pts) points.push_back(px(r->rerank, r->recall_bound));
    plot.Curve(name, points, {});
  }
  return plot.img;
}

std::vector<KnnStudyRow> RunKnnStudy(const Bank& full, const GazeQueries& q,
                                     const KnnStudyOptions& o, bool timing_only,
                                     std::vector<RerankBoundRow>* bounds) {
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
      if (bounds) {
        std::vector<uint64_t> nearest;
        for (const auto& f : exact_found) nearest.push_back(f.empty() ? 0 : f[0].row);
        for (int dims : o.pca_dims) {
          auto b = RerankBounds(*bank, q, nearest, dims, o.build.pca_sample, o.bound_reranks);
          GB_LOG_INFO("bank {}: recall bound of pca{} computed", size, dims);
          bounds->insert(bounds->end(), b.begin(), b.end());
        }
      }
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
  StudyPlot plot;
  using P = StudyPlot;
  if (curves.empty()) return plot.img;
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
    return cv::Point(P::L + static_cast<int>(fx * (P::W - P::L - P::R)),
                     P::H - P::B - static_cast<int>(fy * (P::H - P::T - P::B)));
  };
  std::vector<std::pair<int, std::string>> xticks, yticks;
  for (double e = xmin; e <= xmax + 1e-9; e += 1)
    xticks.push_back({px(std::pow(10, e), ymin).x, fmt::format("{:g}", std::pow(10, e))});
  for (double y = ymin; y <= ymax + 1e-9; y += ystep)
    yticks.push_back({px(std::pow(10, xmin), y).y, fmt::format("{:g}", y)});
  plot.Frame(xticks, yticks, "ms per query (log)",
             fmt::format("{}, {}k rows", recall ? "recall@1" : "median gaze error (deg), k=1",
                         bank_size / 1000),
             title, P::L + 300);
  for (const auto& [name, pts] : curves) {
    std::vector<const KnnStudyRow*> sorted = pts;
    std::sort(sorted.begin(), sorted.end(), [](auto* a, auto* b) { return a->effort < b->effort; });
    std::vector<cv::Point> points;
    std::vector<std::string> labels;
    for (const KnnStudyRow* r : sorted) {
      points.push_back(px(r->ms_per_query, value(*r)));
      labels.push_back(r->knob.empty() ? "" : std::to_string(r->effort));
    }
    plot.Curve(name, points, labels);
  }
  return plot.img;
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
