// SPDX-License-Identifier: MIT
// `gazebank bench knn --bank FILE --dataset DIR`: the matcher's speed/accuracy study
// (tracker/studies/knn_study.h), written as CSV, a PNG plot and a Markdown table.
#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>

#include <opencv2/imgproc.hpp>
#include "app/camera_flags.h"
#include "app/commands.h"
#include "app/index_flags.h"
#include "core/exit_code.h"
#include "core/file_io.h"
#include "core/log.h"
#include "tracker/gaze/pipeline.h"
#include "tracker/search/knn.h"
#include "tracker/sources/frame_source.h"
#include "tracker/studies/knn_study.h"

namespace gazebank::app {
namespace {

struct KnnBenchFlags {
  std::string bank, dataset;
  std::vector<uint64_t> sizes;  // empty: the sizes in the study's default list up to the bank's
  std::vector<int> ks = {1, 2, 3, 5, 10}, pca_dims = {64};
  std::vector<std::string> methods = tracker::AnnKinds();
  std::vector<int> checks, nprobe, ef_search;  // empty: the study's defaults
  std::string csv = "out/bench/knn.csv", plot = "out/bench/knn.png", size;
  tracker::AnnOptions build;
  int rerank = 32, threads = 0, timed = 60, exact_timed = 0;
  uint64_t tile_to = 0;
  IndexFlags matching;  // only its --descriptor
};

std::string Table(const std::vector<tracker::KnnStudyRow>& rows) {
  std::string t =
      "| bank | index | ms/query | ms/2 eyes | recall@1 | median err k=1 | best k | median err "
      "best k | memory MB | resident MB | build s |\n| --- | --- | --- | --- | --- | --- | --- | "
      "--- | --- | --- | --- |\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    if (r.k != 1 && r.accuracy_measured) continue;
    // The best k among this setting's rows.
    const tracker::KnnStudyRow* best = &r;
    for (size_t j = i; j < rows.size(); ++j) {
      const auto& o = rows[j];
      if (o.bank_size != r.bank_size || o.Name() != r.Name()) break;
      if (o.median_error_deg < best->median_error_deg) best = &o;
    }
    if (!r.accuracy_measured)
      t += fmt::format(
          "| {} (tiled) | {} | {:.3f} | {:.3f} | - | - | - | - | {:.0f} | {:.0f} | {:.1f} |\n",
          r.bank_size, r.Name(), r.ms_per_query, r.ms_per_pair, r.memory_mb, r.resident_mb,
          r.build_s);
    else
      t += fmt::format(
          "| {} | {} | {:.3f} | {:.3f} | {:.3f} | {:.2f} | {} | {:.2f} | {:.0f} | {:.0f} | {:.1f} "
          "|\n",
          r.bank_size, r.Name(), r.ms_per_query, r.ms_per_pair, r.recall_at_1, r.median_error_deg,
          best->k, best->median_error_deg, r.memory_mb, r.resident_mb, r.build_s);
  }
  return t;
}

// What PCA and the re-rank depth allow, whatever finds the candidates (RerankBounds): a table
// with a column per re-rank depth and a row per bank size and PCA size.
void PrintRerankBounds(const std::vector<tracker::RerankBoundRow>& bounds) {
  fmt::print(
      "\nrecall@1 bound of the reduced space (exact nearest row among the R nearest in "
      "PCA space):\n\n| bank | pca |");
  std::vector<int> reranks;
  for (const auto& b : bounds)
    if (std::find(reranks.begin(), reranks.end(), b.rerank) == reranks.end())
      reranks.push_back(b.rerank);
  for (int r : reranks) fmt::print(" R={} |", r);
  fmt::print("\n| --- | --- |");
  for (size_t i = 0; i < reranks.size(); ++i) fmt::print(" --- |");
  for (size_t i = 0; i < bounds.size(); ++i) {
    if (i == 0 || bounds[i].bank_size != bounds[i - 1].bank_size ||
        bounds[i].pca_dims != bounds[i - 1].pca_dims)
      fmt::print("\n| {} | {} |", bounds[i].bank_size, bounds[i].pca_dims);
    fmt::print(" {:.3f} |", bounds[i].recall_bound);
  }
  fmt::print("\n");
}

StatusOr<ExitCode> RunKnnBench(const KnnBenchFlags& f) {
  tracker::KnnStudyOptions o;
  o.build = f.build;
  o.rerank = f.rerank;
  o.threads = f.threads;
  o.timed_queries = f.timed;
  o.exact_timed_queries = f.exact_timed;
  if (!f.sizes.empty()) o.sizes = f.sizes;
  o.ks = f.ks;
  o.pca_dims = f.pca_dims;
  o.methods = f.methods;
  if (!f.checks.empty()) o.efforts["flann"] = f.checks;
  if (!f.nprobe.empty()) o.efforts["faiss-ivf"] = o.efforts["faiss-ivfpq"] = f.nprobe;
  if (!f.ef_search.empty()) o.efforts["faiss-hnsw"] = o.efforts["hnsw"] = f.ef_search;
  for (const std::string& kind : o.methods) {
    tracker::AnnOptions check = o.build;
    check.kind = kind;
    for (int dims : o.pca_dims) {
      check.pca_dims = dims;
      if (Status s = check.Check(); !s.ok()) return UsageError(s.WithContext("--methods " + kind));
    }
  }
  tracker::GazeEvalOptions go;
  auto size = ParseSizeFlag(f.size, "--size");
  if (!size.ok()) return UsageError(size.status());
  go.image_size = *size;
  GB_ASSIGN_OR_RETURN(auto bank, f.matching.OpenForMatching(f.bank));
  GB_ASSIGN_OR_RETURN(const CornerConvention corners, bank->corner_convention());
  GB_ASSIGN_OR_RETURN(auto queries, tracker::LoadGazeQueries(f.dataset, bank->crop(),
                                                             bank->descriptor_spec(), corners, go));
  if (queries.eyes.empty())
    return Status::Error(fmt::format("{}: no usable held-out sample", f.dataset));
  const std::string machine = fmt::format("{} threads, {} SAD", std::thread::hardware_concurrency(),
                                          tracker::SadKernelName());
  GB_LOG_INFO("{} held-out queries; {}", queries.eyes.size(), machine);
  std::vector<tracker::RerankBoundRow> bounds;
  auto rows = tracker::RunKnnStudy(*bank, queries, o, /*timing_only=*/false, &bounds);
  if (f.tile_to > bank->size()) {
    // Past the rendered bank: timing only, on repeated rows.
    const std::filesystem::path tiled =
        std::filesystem::temp_directory_path() / fmt::format("gazebank-tiled-{}.bank", ::getpid());
    GB_LOG_INFO("writing a {}-row tiled bank for timing at {}", f.tile_to, tiled.string());
    GB_RETURN_IF_ERROR(tracker::WriteTiledBank(*bank, f.tile_to, tiled));
    GB_ASSIGN_OR_RETURN(auto big, Bank::Open(tiled, false));
    tracker::KnnStudyOptions to = o;
    to.sizes = {f.tile_to};
    auto more = tracker::RunKnnStudy(*big, queries, to, /*timing_only=*/true);
    rows.insert(rows.end(), more.begin(), more.end());
    big.reset();
    std::filesystem::remove(tiled);
  }
  for (const std::string& path : {f.csv, f.plot}) {
    const auto parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) GB_RETURN_IF_ERROR(EnsureDirectory(parent));
  }
  GB_RETURN_IF_ERROR(WriteFileAtomic(f.csv, tracker::KnnStudyCsv(rows)));
  const std::filesystem::path csv(f.csv);
  const std::string bound_csv =
      (csv.parent_path() / (csv.stem().string() + "-bound" + csv.extension().string())).string();
  GB_RETURN_IF_ERROR(WriteFileAtomic(bound_csv, tracker::RerankBoundCsv(bounds)));
  // The plots are for the largest bank whose accuracy was measured.
  uint64_t largest = 0;
  for (const auto& r : rows)
    if (r.accuracy_measured) largest = std::max(largest, r.bank_size);
  const std::string title = fmt::format("{} held-out eyes; {}", queries.eyes.size(), machine);
  const std::filesystem::path plot(f.plot);
  const std::string recall_plot =
      (plot.parent_path() / (plot.stem().string() + "-recall" + plot.extension().string()))
          .string();
  if (!cv::imwrite(f.plot, tracker::KnnStudyPlot(rows, largest, "error", title)))
    return Status::Error(fmt::format("cannot write {}", f.plot));
  if (!cv::imwrite(recall_plot, tracker::KnnStudyPlot(rows, largest, "recall", title)))
    return Status::Error(fmt::format("cannot write {}", recall_plot));
  const std::string bound_plot =
      (plot.parent_path() / (plot.stem().string() + "-bound" + plot.extension().string())).string();
  if (!cv::imwrite(bound_plot, tracker::RerankBoundPlot(bounds, title)))
    return Status::Error(fmt::format("cannot write {}", bound_plot));
  // How close exact search is to reading the bank once (its floor: the scan is memory-bound).
  {
    const std::unique_ptr<Bank> big = bank->Prefix(largest ? largest : bank->size());
    const double gbps = tracker::ReadBandwidthGBps(*big, f.threads);
    const double floor_ms = big->size() * big->stride() / (gbps * 1e6);
    for (const auto& r : rows)
      if (r.index == "exact" && r.bank_size == big->size() && r.k == 1)
        fmt::print(
            "streaming read of the {} rows: {:.1f} GB/s, {:.2f} ms; exact search of 2 eyes "
            "{:.2f} ms = {:.0f}% of that floor's speed\n",
            big->size(), gbps, floor_ms, r.ms_per_pair, 100 * floor_ms / r.ms_per_pair);
  }
  fmt::print("{}", Table(rows));
  PrintRerankBounds(bounds);
  GB_LOG_INFO("wrote {}, {}, {}, {} and {}", f.csv, bound_csv, f.plot, recall_plot, bound_plot);
  return kExitOk;
}

// `bench track` stamps frames as a 30 FPS camera would (the One Euro filter sees real rates) and
// leaves the first frames untimed (first-use costs: caches, allocations).
constexpr double kBenchFps = 30.0;
constexpr int kBenchWarmupFrames = 10;

struct TrackBenchFlags {
  std::string input, bank, size = "640x480";
  int frames = 300, k = tracker::kDefaultNeighbours;
  uint64_t tile_to = 0;
  IndexFlags index;
  CameraFlags camera;
};

StatusOr<ExitCode> RunTrackBench(const TrackBenchFlags& f) {
  auto size = ParseSizeFlag(f.size, "--size");
  if (!size.ok() || !*size) return UsageError(Status::Error("--size: expected WIDTHxHEIGHT"));
  GB_ASSIGN_OR_RETURN(auto opened, OpenBank(f.bank));
  std::unique_ptr<Bank> bank = std::move(opened);
  std::filesystem::path tiled;
  if (f.tile_to > bank->size()) {
    tiled = std::filesystem::temp_directory_path() /
            fmt::format("gazebank-tiled-track-{}.bank", ::getpid());
    GB_LOG_INFO("timing with a {}-row bank made by repeating {} rows (timing only)", f.tile_to,
                bank->size());
    GB_RETURN_IF_ERROR(tracker::WriteTiledBank(*bank, f.tile_to, tiled));
    GB_ASSIGN_OR_RETURN(auto big, Bank::Open(tiled, false));
    bank = std::move(big);
  }
  GB_ASSIGN_OR_RETURN(bank, f.index.ForMatching(*bank));
  GB_ASSIGN_OR_RETURN(auto index, f.index.Build(*bank));
  tracker::PipelineOptions po;
  auto camera = f.camera.Options();
  if (!camera.ok()) return UsageError(camera.status());
  po.camera = *camera;
  po.k = f.k;
  GB_ASSIGN_OR_RETURN(auto pipeline, tracker::Pipeline::Create(*bank, std::move(index), po));
  GB_ASSIGN_OR_RETURN(auto source, tracker::OpenSource(f.input));
  std::vector<double> decode, detect, shape, align, knn, total, wall;
  tracker::Frame frame;
  int n = 0, detections = 0;
  const auto t_start = std::chrono::steady_clock::now();
  while (n < f.frames) {
    const auto t0 = std::chrono::steady_clock::now();
    GB_ASSIGN_OR_RETURN(auto more, source->Next(&frame));
    if (!more) {  // loop the clip
      auto reopened = tracker::OpenSource(f.input);
      if (!reopened.ok()) break;
      source = std::move(reopened).value();
      auto again = source->Next(&frame);
      if (!again.ok() || !*again) break;
    }
    cv::resize(frame.bgr, frame.bgr, **size, 0, 0, cv::INTER_LINEAR);
    frame.index = n;
    frame.timestamp_s = n / kBenchFps;
    const auto t1 = std::chrono::steady_clock::now();
    const tracker::GazeResult r = pipeline->Process(frame);
    const auto t2 = std::chrono::steady_clock::now();
    if (n >= kBenchWarmupFrames) {
      decode.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      detect.push_back(r.timings.landmarks_detect_ms);
      shape.push_back(r.timings.landmarks_shape_ms);
      align.push_back(r.timings.align_ms);
      knn.push_back(r.timings.knn_ms);
      total.push_back(r.timings.total_ms);
      wall.push_back(std::chrono::duration<double, std::milli>(t2 - t0).count());
      detections += r.timings.landmarks_detect_ms > 0;
    }
    ++n;
  }
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  auto med = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  auto p95 = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, v.size() * 95 / 100)];
  };
  std::vector<double> detect_frames;
  for (double d : detect)
    if (d > 0) detect_frames.push_back(d);
  fmt::print("input {} resized to {}x{}, {} frames timed, bank {} crops, {}, {} threads\n", f.input,
             size->value().width, size->value().height, wall.size(), bank->size(),
             pipeline->index().Describe(), std::thread::hardware_concurrency());
  fmt::print("| stage | median ms | p95 ms |\n| --- | --- | --- |\n");
  fmt::print("| decode + resize | {:.2f} | {:.2f} |\n", med(decode), p95(decode));
  fmt::print("| face detection (on {} of {} frames) | {:.2f} | {:.2f} |\n", detect_frames.size(),
             detect.size(), med(detect_frames), p95(detect_frames));
  fmt::print("| landmarks | {:.2f} | {:.2f} |\n", med(shape), p95(shape));
  fmt::print("| align + normalise | {:.2f} | {:.2f} |\n", med(align), p95(align));
  fmt::print("| kNN (both eyes) | {:.2f} | {:.2f} |\n", med(knn), p95(knn));
  fmt::print("| pipeline | {:.2f} | {:.2f} |\n", med(total), p95(total));
  fmt::print("| end to end | {:.2f} | {:.2f} |\n", med(wall), p95(wall));
  double sum = 0;
  for (double w : wall) sum += w;
  fmt::print("end_to_end_fps={:.1f} median_frame_ms={:.2f} frames={} seconds={:.1f}\n",
             wall.empty() ? 0 : 1000.0 * wall.size() / sum, med(wall), n, secs);
  if (!tiled.empty()) {
    pipeline.reset();
    bank.reset();
    std::filesystem::remove(tiled);
  }
  return kExitOk;
}

struct JitterBankFlags {
  std::string bank, out;
  uint64_t rows = 0;
  tracker::JitterOptions jitter;
  bool quiet = false;
};

StatusOr<ExitCode> RunJitterBank(const JitterBankFlags& f) {
  if (Status s = f.jitter.Check(); !s.ok()) return UsageError(s);
  GB_ASSIGN_OR_RETURN(auto bank, Bank::Open(f.bank));
  if (f.rows < bank->size())
    return UsageError(Status::Error(
        fmt::format("--rows {} is fewer than the bank's {} rows", f.rows, bank->size())));
  GB_LOG_INFO("writing {} rows varied from the {} of {} to {} (seed {})", f.rows, bank->size(),
              f.bank, f.out, f.jitter.seed);
  GB_RETURN_IF_ERROR(tracker::WriteJitteredBank(*bank, f.rows, f.jitter, f.out, !f.quiet));
  GB_ASSIGN_OR_RETURN(auto made, Bank::Open(f.out, false));
  fmt::print("{}: {} rows ({:.1f} GB), the first {} those of {}\n", f.out, made->size(),
             made->file_bytes() / 1e9, bank->size(), f.bank);
  return kExitOk;
}

}  // namespace

Runner RegisterBench(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "benchmarks (not tests): speed and accuracy");
  bench->require_subcommand(1);
  auto f = std::make_shared<KnnBenchFlags>();
  auto* knn = bench->add_subcommand(
      "knn", "kNN speed/accuracy: bank sizes x exact/FLANN/FAISS settings x k on a held-out set");
  knn->add_option("--bank", f->bank, "bank file (prefixes give the smaller sizes)")->required();
  knn->add_option("--dataset", f->dataset, "held-out labelled folder (UnityEyes layout)")
      ->required();
  knn->add_option("--sizes", f->sizes,
                  "bank sizes, e.g. 10000,30000,100000 (default: those <= bank)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  knn->add_option("--k", f->ks, "neighbour counts")
      ->delimiter(',')
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  knn->add_option("--methods", f->methods, "approximate indexes to study (exact always runs)")
      ->delimiter(',')
      ->check(CLI::IsMember(tracker::AnnKinds()))
      ->capture_default_str();
  knn->add_option("--pca-dims", f->pca_dims, "reduced dimensions of the approximate indexes")
      ->delimiter(',')
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  knn->add_option("--checks", f->checks, "flann checks swept (-1 = every leaf)")
      ->delimiter(',')
      ->check(CLI::Range(-1, std::numeric_limits<int>::max()));
  knn->add_option("--nprobe", f->nprobe, "faiss-ivf/ivfpq nprobe swept")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  knn->add_option("--ef-search", f->ef_search, "hnsw and faiss-hnsw efSearch swept")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  knn->add_option("--branching", f->build.branching, "flann k-means branching")
      ->capture_default_str();
  knn->add_option("--nlist", f->build.nlist, "faiss IVF cells (0 = about 4 sqrt(rows))")
      ->capture_default_str();
  knn->add_option("--hnsw-m", f->build.hnsw_m, "faiss HNSW links per node")->capture_default_str();
  knn->add_option("--pq-m", f->build.pq_m, "faiss IVF-PQ bytes per row")->capture_default_str();
  knn->add_option("--index-seed", f->build.seed, "seed of every index build")
      ->capture_default_str();
  knn->add_option("--rerank", f->rerank, "candidates re-ranked exactly")->capture_default_str();
  knn->add_option("--threads", f->threads, "search threads (0 = all)")->capture_default_str();
  knn->add_option("--timed", f->timed, "queries timed per setting")->capture_default_str();
  knn->add_option("--exact-timed", f->exact_timed,
                  "queries timed for exact search (0 = --timed; a bank larger than RAM reads the "
                  "disk for each)")
      ->capture_default_str();
  knn->add_option("--descriptor", f->matching.descriptor,
                  "what is matched: raw, bandpass:H or bandpass:L,H; default: the bank's own");
  knn->add_option("--tile-to", f->tile_to,
                  "also time a bank of this many rows made by repeating the bank (timing only)");
  knn->add_option("--size", f->size, "image size WxH of original UnityEyes files");
  knn->add_option("--csv", f->csv, "CSV output")->capture_default_str();
  knn->add_option("--plot", f->plot, "PNG plot (error; recall beside it as NAME-recall.png)")
      ->capture_default_str();
  auto t = std::make_shared<TrackBenchFlags>();
  auto* track = bench->add_subcommand(
      "track", "end-to-end FPS and per-stage latency of the pipeline on a video");
  track->add_option("--input", t->input, "video file (looped as needed)")->required();
  track->add_option("--bank", t->bank, "bank file")->required();
  track->add_option("--size", t->size, "frames are resized to this")->capture_default_str();
  track
      ->add_option("--frames", t->frames,
                   fmt::format("frames to run ({} warm-up frames not timed)", kBenchWarmupFrames))
      ->capture_default_str();
  track->add_option("--k", t->k, "neighbours blended per eye")->capture_default_str();
  track->add_option("--tile-to", t->tile_to,
                    "time with a bank of this many rows made by repeating the bank");
  t->index = IndexFlags::ForTracking();
  t->index.Add(track);
  t->camera.Add(track, /*study=*/true);
  auto j = std::make_shared<JitterBankFlags>();
  auto* jitter = bench->add_subcommand(
      "jitter-bank",
      "a bank of --rows rows for search at scale: the bank's rows, then copies of them each "
      "shifted, rescaled and noised from its own seed (not a render: for bench knn)");
  jitter->add_option("--bank", j->bank, "source bank")->required();
  jitter->add_option("--rows", j->rows, "rows of the new bank (at least the source's)")
      ->required()
      ->check(CLI::PositiveNumber);
  jitter->add_option("--out", j->out, "the new bank file")->required();
  jitter->add_option("--seed", j->jitter.seed, "seed of the variations")->capture_default_str();
  jitter->add_option("--shift", j->jitter.shift_px, "largest shift, crop pixels")
      ->capture_default_str();
  jitter->add_option("--gain", j->jitter.gain, "contrast varies by 1 +- this")
      ->capture_default_str();
  jitter->add_option("--bias", j->jitter.bias, "brightness varies by +- this (grey levels)")
      ->capture_default_str();
  jitter->add_option("--noise", j->jitter.noise, "Gaussian noise sigma (grey levels)")
      ->capture_default_str();
  jitter->add_flag("--quiet", j->quiet, "no progress bar");
  return [f, t, j, knn, track] {
    if (knn->parsed()) return ExitCodeOf(RunKnnBench(*f));
    if (track->parsed()) return ExitCodeOf(RunTrackBench(*t));
    return ExitCodeOf(RunJitterBank(*j));
  };
}

}  // namespace gazebank::app
