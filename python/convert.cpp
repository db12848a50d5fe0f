// SPDX-License-Identifier: MIT
#include "python/convert.h"

#include <cmath>
#include <cstring>

namespace gazebank::python {

py::object ToPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
    case nlohmann::json::value_t::discarded:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<uint64_t>());
    case nlohmann::json::value_t::number_float: {
      // As the JSONL has it: nlohmann writes a NaN or infinity as null.
      const double v = j.get<double>();
      return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
    }
    case nlohmann::json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::binary:
      return py::bytes(reinterpret_cast<const char*>(j.get_binary().data()), j.get_binary().size());
    case nlohmann::json::value_t::array: {
      py::list list;
      for (const auto& item : j) list.append(ToPython(item));
      return list;
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (const auto& [key, value] : j.items()) dict[py::str(key)] = ToPython(value);
      return dict;
    }
  }
  return py::none();
}

cv::Mat BgrView(const py::array& frame) {
  if (!frame.dtype().is(py::dtype::of<uint8_t>()))
    throw py::value_error("frame: expected a uint8 array, got dtype " +
                          std::string(py::str(frame.dtype())));
  if (frame.ndim() != 3 || frame.shape(2) != 3)
    throw py::value_error("frame: expected shape (height, width, 3) (BGR), got " +
                          std::string(py::str(frame.attr("shape"))));
  if (frame.shape(0) < 1 || frame.shape(1) < 1) throw py::value_error("frame: the image is empty");
  if (frame.strides(2) != 1 || frame.strides(1) != 3 || frame.strides(0) < 3 * frame.shape(1))
    throw py::value_error(
        "frame: pixels must be packed BGR triples in rows (strides (row, 3, 1)); pass "
        "numpy.ascontiguousarray(frame)");
  return cv::Mat(static_cast<int>(frame.shape(0)), static_cast<int>(frame.shape(1)), CV_8UC3,
                 const_cast<void*>(frame.data()), static_cast<size_t>(frame.strides(0)));
}

py::array ToArray(const cv::Mat& image) {
  const cv::Mat m = image.isContinuous() ? image : image.clone();
  std::vector<py::ssize_t> shape = {m.rows, m.cols};
  if (m.channels() > 1) shape.push_back(m.channels());
  py::array_t<uint8_t> out(shape);
  std::memcpy(out.mutable_data(), m.data, m.total() * m.elemSize());
  return out;
}

void Raise(const Status& status, ErrorKind kind) {
  PyObject* type = kind == ErrorKind::kValue  ? PyExc_ValueError
                   : kind == ErrorKind::kFile ? PyExc_OSError
                                              : PyExc_RuntimeError;
  PyErr_SetString(type, status.message().c_str());
  throw py::error_already_set();
}

}  // namespace gazebank::python
