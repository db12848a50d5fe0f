// SPDX-License-Identifier: MIT
// The gaze stream for Python (docs/streaming.md): a subscriber to `gazebank track --publish` or
// `live --publish`, receiving each frame's JSON body as a dict.
#include <pybind11/stl.h>

#include <cmath>
#include <optional>

#include "python/bindings.h"
#include "python/convert.h"
#include "tracker/outputs/publisher.h"

namespace gazebank::python {
namespace {

class Subscriber {
 public:
  Subscriber(const std::string& endpoint, bool newest_only)
      : sub_(ValueOrRaise(tracker::GazeSubscriber::Connect(endpoint, newest_only),
                          ErrorKind::kValue)) {}

  // The next frame's body, or None when `timeout_s` passes first (waits without the GIL).
  py::object Receive(double timeout_s) {
    if (!(timeout_s >= 0) || !std::isfinite(timeout_s))
      throw py::value_error("timeout_s: expected a finite number of seconds >= 0");
    StatusOr<std::optional<nlohmann::json>> got = Status::Error("not received");
    {
      py::gil_scoped_release release;
      got = sub_->Receive(static_cast<int>(std::lround(timeout_s * 1000)));
    }
    std::optional<nlohmann::json> body = ValueOrRaise(std::move(got), ErrorKind::kRuntime);
    return body ? ToPython(*body) : py::none();
  }

 private:
  std::unique_ptr<tracker::GazeSubscriber> sub_;
};

}  // namespace

void AddSubscriber(py::module_& m) {
  py::class_<Subscriber>(m, "Subscriber")
      .def(py::init<const std::string&, bool>(), py::arg("endpoint"),
           py::arg("newest_only") = false)
      .def("receive", &Subscriber::Receive, py::arg("timeout_s"));
}

}  // namespace gazebank::python
