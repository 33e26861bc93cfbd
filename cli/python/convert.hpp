// SPDX-License-Identifier: MIT
#pragma once
/// Keyword arguments to CLI flags, and JSON / captured arrays to Python objects.
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "output.hpp"

namespace demcal::python {

namespace py = pybind11;

/// `pb_strength_mpa=24.5` -> {"--pb-strength-mpa", "24.5"} (floats in shortest round-trip form, so
/// the CLI parses the same double); True -> the bare flag; False and None -> nothing; a list or
/// tuple -> the flag once per item. TypeError for a value of another type.
[[nodiscard]] std::vector<std::string> flags_from_kwargs(const py::kwargs& kwargs);

/// JSON -> dict / list / float / int / str / bool / None.
[[nodiscard]] py::object to_python(const nlohmann::json& j);

/// A captured array as a numpy float64 array of its shape.
[[nodiscard]] py::object to_numpy(const cli::CapturedArray& a);

}  // namespace demcal::python
