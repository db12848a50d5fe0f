// SPDX-License-Identifier: MIT
// The parts of the native module gazebank._gazebank (python/module.cpp assembles them). The
// Python package python/gazebank/ wraps them in the documented API.
#pragma once

#include <pybind11/pybind11.h>

namespace gazebank::python {

void AddTracker(
    pybind11::module_& m);  // Tracker, bank_info, default_bank_path (tracker_binding.cpp)
void AddRenderer(pybind11::module_& m);    // Renderer (render_binding.cpp)
void AddSubscriber(pybind11::module_& m);  // Subscriber (stream_binding.cpp)

}  // namespace gazebank::python
