// SPDX-License-Identifier: MIT
// Between the library's values and Python's: JSON as dicts and lists, images as NumPy arrays,
// failed Status results as Python exceptions.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>

#include <string>

#include "core/status.h"

namespace gazebank::python {
namespace py = pybind11;

// JSON as Python builds it from json.loads of its dump: dicts, lists, str, int, float, bool and
// None (also for a NaN or infinite number, which the dump writes as null).
py::object ToPython(const nlohmann::json& json);

// A uint8 array of shape (H, W, 3), BGR, as a cv::Mat that shares its memory (rows may be padded;
// pixels and channels must be packed). Raises ValueError for any other dtype, shape or stride.
cv::Mat BgrView(const py::array& frame);

// A copy of an 8-bit image as a NumPy array: (H, W, 3) BGR or (H, W) grey.
py::array ToArray(const cv::Mat& image);

// Which Python exception a failed Status becomes.
enum class ErrorKind { kValue, kFile, kRuntime };  // ValueError, OSError, RuntimeError

// Raises `status` (not OK) as a Python exception of `kind`.
[[noreturn]] void Raise(const Status& status, ErrorKind kind);

// The value of `result`, or raises its error as `kind`.
template <typename T>
T ValueOrRaise(StatusOr<T> result, ErrorKind kind) {
  if (!result.ok()) Raise(result.status(), kind);
  return std::move(result).value();
}

inline void OkOrRaise(const Status& status, ErrorKind kind) {
  if (!status.ok()) Raise(status, kind);
}

}  // namespace gazebank::python
