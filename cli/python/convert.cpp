// SPDX-License-Identifier: MIT
#include "convert.hpp"

#include <pybind11/numpy.h>

#include <charconv>

namespace demcal::python {

namespace {

std::string flag_value(const py::handle& v, const std::string& flag) {
  if (py::isinstance<py::bool_>(v)) throw py::type_error(flag + ": a list of booleans is not a flag value");
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::isinstance<py::float_>(v)) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof(buf), v.cast<double>());
    return std::string(buf, r.ptr);
  }
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  const auto obj = py::reinterpret_borrow<py::object>(v);
  if (py::hasattr(v, "__index__")) return py::str(py::int_(obj)).cast<std::string>();  // numpy integers
  if (py::hasattr(v, "__float__") && !py::hasattr(v, "__fspath__")) return flag_value(py::float_(obj), flag);
  // os.PathLike (pathlib.Path)
  if (py::hasattr(v, "__fspath__")) return v.attr("__fspath__")().cast<std::string>();
  throw py::type_error(flag + ": expected a number, a string or a path, got " +
                       py::str(py::type::of(v).attr("__name__")).cast<std::string>());
}

}  // namespace

std::vector<std::string> flags_from_kwargs(const py::kwargs& kwargs) {
  std::vector<std::string> args;
  for (const auto& [key, value] : kwargs) {
    std::string name = key.cast<std::string>();
    for (char& c : name)
      if (c == '_') c = '-';
    const std::string flag = "--" + name;
    if (value.is_none()) continue;
    if (py::isinstance<py::bool_>(value)) {
      if (value.cast<bool>()) args.push_back(flag);
      continue;
    }
    if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value) || py::hasattr(value, "tolist")) {
      const py::object items = py::hasattr(value, "tolist") ? value.attr("tolist")() : py::reinterpret_borrow<py::object>(value);
      if (!py::isinstance<py::list>(items) && !py::isinstance<py::tuple>(items)) {  // a numpy scalar
        args.push_back(flag);
        args.push_back(flag_value(items, flag));
        continue;
      }
      for (const auto& item : items) {
        args.push_back(flag);
        args.push_back(flag_value(item, flag));
      }
      continue;
    }
    args.push_back(flag);
    args.push_back(flag_value(value, flag));
  }
  return args;
}

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& x : j) l.append(to_python(x));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = to_python(v);
      return d;
    }
    default: return py::none();
  }
}

py::object to_numpy(const cli::CapturedArray& a) {
  std::vector<py::ssize_t> shape(a.shape.begin(), a.shape.end());
  py::array_t<double> out(shape);
  std::copy(a.data.begin(), a.data.end(), out.mutable_data());
  return out;
}

}  // namespace demcal::python
