// SPDX-License-Identifier: MIT
// gazebank.Renderer for Python: samples rendered as `gazebank-synth render` renders them (the same
// image and metadata for the same pack, preset, scene, size, seed and index), returned as arrays
// and dicts instead of files.
#include <pybind11/stl.h>

#include <optional>

#include <fmt/format.h>

#include "core/eye_sample.h"
#include "python/bindings.h"
#include "python/convert.h"
#include "synth/render_job.h"

namespace gazebank::python {
namespace {

// One pack, HDR set and GL context, kept open for many renders. Rendering holds the GIL: the GL
// context is made current on the calling thread for each render.
class Renderer {
 public:
  Renderer(const std::string& assets, const std::string& preset, const std::string& scene,
           std::pair<int, int> size, uint64_t seed)
      : size_(size.first, size.second), seed_(seed) {
    if (size.first < 16 || size.second < 16 || size.first > 8192 || size.second > 8192)
      throw py::value_error(
          fmt::format("size: expected (width, height) of 16..8192 pixels, got "
                      "({}, {})",
                      size.first, size.second));
    if (scene == "webcam")
      scene_ = synth::SceneOptions::Webcam();
    else if (scene != "unityeyes")
      throw py::value_error("scene: expected 'unityeyes' or 'webcam', got '" + scene + "'");
    preset_ = ValueOrRaise(synth::ParsePreset(preset), ErrorKind::kValue);
    setup_ = ValueOrRaise(synth::OpenRenderSetup(assets, {}, preset_), ErrorKind::kRuntime);
    environments_ = setup_.renderer->environment_names();
  }

  py::tuple Render(uint64_t index) {
    if (index < 1) throw py::value_error("index: samples are numbered from 1");
    const synth::RenderedSample r =
        ValueOrRaise(synth::RenderSample(scene_, seed_, index, size_, preset_, *setup_.pack,
                                         *setup_.renderer, environments_),
                     ErrorKind::kRuntime);
    return py::make_tuple(ToArray(r.image),
                          ToPython(nlohmann::json::parse(EyeSampleToJson(r.sample))));
  }

  py::dict Info() const {
    py::dict d;
    d["pack"] = setup_.pack->name;
    d["pack_dir"] = setup_.pack_dir.string();
    d["preset"] = synth::PresetName(preset_);
    d["gl"] = setup_.renderer->gl_description();
    d["size"] = py::make_tuple(size_.width, size_.height);
    d["seed"] = seed_;
    return d;
  }

 private:
  cv::Size size_;
  uint64_t seed_;
  synth::SceneOptions scene_;
  synth::Preset preset_ = synth::Preset::kBalanced;
  synth::RenderSetup setup_;
  std::vector<std::string> environments_;
};

}  // namespace

void AddRenderer(py::module_& m) {
  py::class_<Renderer>(m, "Renderer")
      .def(py::init<const std::string&, const std::string&, const std::string&, std::pair<int, int>,
                    uint64_t>(),
           py::arg("assets") = "", py::arg("preset") = "balanced", py::arg("scene") = "unityeyes",
           py::arg("size") = std::pair<int, int>(400, 300), py::arg("seed") = 1)
      .def("render", &Renderer::Render, py::arg("index"))
      .def("info", &Renderer::Info);
}

}  // namespace gazebank::python
