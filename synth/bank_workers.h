// SPDX-License-Identifier: MIT
// Where `gazebank-synth bank` gets its samples: rendered on this thread, or by render processes,
// one GL context each. Either way a chunk's samples come back in index order and are the same
// bytes (each sample is a pure function of the seed and its index).
//
// Why processes: Mesa's llvmpipe rasterises every context of a process under one lock, so
// threads with a context each run no faster than one context; and one context with llvmpipe's
// own raster threads leaves the cores idle while it builds each sample's geometry. Processes,
// each rasterising on its own thread (LP_NUM_THREADS=0), keep every core busy
// (docs/results/render-speed.md). They are forked before this process touches EGL or OpenCV's
// thread pool, talk over a socket pair each, and end when their socket closes (or when this
// process dies: PR_SET_PDEATHSIG).
#pragma once

#include <opencv2/core/mat.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/bank.h"
#include "core/index_set.h"
#include "core/status.h"

namespace gazebank::synth {

struct BankJobOptions;

// What the renderer that makes the samples is (for the log and the bank's metadata).
struct SampleSourceInfo {
  std::string pack_name, pack_dir, pack_why;
  std::vector<std::string> environment_names;
  std::string gl_description;
  int processes = 1;  // 1: rendered on the calling thread
};

// One sample as the bank stores it: its labels and the normalised crop (core/eye_crop.h).
struct SourceSample {
  BankRecord record{};
  cv::Mat1f normalised;
};

class SampleSource {
 public:
  using Sink = std::function<Status(uint64_t index, SourceSample& sample)>;
  virtual ~SampleSource() = default;
  virtual const SampleSourceInfo& info() const = 0;
  // Renders the indices `set` contains, handing each to `sink` in increasing order; the first
  // error (a sample's, a render process's, or the sink's) ends it.
  virtual Status Render(const IndexSet& set, const Sink& sink) = 0;
};

// `processes` > 1 forks that many render processes. A process that has already created an EGL
// context cannot fork working ones (the children would inherit a driver without its threads):
// it renders on its own thread instead, and says so in the log.
StatusOr<std::unique_ptr<SampleSource>> OpenSampleSource(const BankJobOptions& options,
                                                         int processes);

}  // namespace gazebank::synth
