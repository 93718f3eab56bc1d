#include "json_convert.hpp"

#include <cmath>
#include <string_view>

namespace py = pybind11;

namespace limbmatch::python {

namespace {

// Where a value sits, built into a path string only when it has a problem.
struct Place {
  const Place* parent = nullptr;
  std::string_view key;     // a member's key, or
  std::size_t index = 0;    // an element's index
  bool is_index = false;
};

std::string render(const Place* place) {
  if (place == nullptr) return "";
  const std::string up = render(place->parent);
  return place->is_index ? index_path(up, place->index) : join_path(up, place->key);
}

struct Converter {
  std::vector<InputProblem>& problems;

  void problem(const Place* place, std::string reason) {
    problems.push_back({render(place), std::move(reason)});
  }

  Json convert(py::handle h, const Place* place, std::size_t depth) {
    if (depth > kMaxJsonDepth) {
      problem(place, "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
      return nullptr;
    }
    PyObject* o = h.ptr();
    if (o == Py_None) return nullptr;
    if (PyBool_Check(o)) return o == Py_True;
    if (PyLong_Check(o)) return integer(o, place);
    if (PyFloat_Check(o)) return number(PyFloat_AS_DOUBLE(o), place);
    if (PyUnicode_Check(o)) {
      Py_ssize_t size = 0;
      const char* text = PyUnicode_AsUTF8AndSize(o, &size);
      if (text == nullptr) {
        PyErr_Clear();
        problem(place, "must be a string encodable as UTF-8");
        return "";
      }
      return std::string(text, static_cast<std::size_t>(size));
    }
    if (PyDict_Check(o)) {
      Json out = Json::object();
      PyObject *key = nullptr, *value = nullptr;
      Py_ssize_t pos = 0;
      while (PyDict_Next(o, &pos, &key, &value)) {
        if (!PyUnicode_Check(key)) {
          problem(place, "keys must be strings; got the " +
                             std::string(Py_TYPE(key)->tp_name) + " key " +
                             py::repr(key).cast<std::string>());
          continue;
        }
        Py_ssize_t size = 0;
        const char* text = PyUnicode_AsUTF8AndSize(key, &size);
        if (text == nullptr) {
          PyErr_Clear();
          problem(place, "keys must be strings encodable as UTF-8");
          continue;
        }
        const std::string_view name(text, static_cast<std::size_t>(size));
        const Place member{place, name};
        out[std::string(name)] = convert(value, &member, depth + 1);
      }
      return out;
    }
    if (PyList_Check(o) || PyTuple_Check(o)) {
      const py::sequence seq = py::reinterpret_borrow<py::sequence>(h);
      Json out = Json::array();
      const std::size_t n = seq.size();
      for (std::size_t i = 0; i < n; ++i) {
        const Place element{place, {}, i, true};
        out.push_back(convert(seq[i], &element, depth + 1));
      }
      return out;
    }
    // numpy arrays and scalars become Python values first.
    if (py::hasattr(h, "tolist")) {
      const py::object plain = h.attr("tolist")();
      if (!plain.is(h) && !py::hasattr(plain, "tolist")) return convert(plain, place, depth);
    }
    problem(place, "must be a JSON value (dict, list, str, int, float, bool or None); got " +
                       std::string(Py_TYPE(o)->tp_name));
    return nullptr;
  }

  // As the JSON parser reads them: whole numbers that fit 64 bits stay
  // whole (unsigned when >= 0), larger ones become doubles.
  Json integer(PyObject* o, const Place* place) {
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(o, &overflow);
    if (overflow == 0) {
      if (v >= 0) return static_cast<std::uint64_t>(v);
      return static_cast<std::int64_t>(v);
    }
    if (overflow > 0) {
      const unsigned long long u = PyLong_AsUnsignedLongLong(o);
      if (!PyErr_Occurred()) return static_cast<std::uint64_t>(u);
      PyErr_Clear();
    }
    const double d = PyLong_AsDouble(o);
    if (PyErr_Occurred()) {
      PyErr_Clear();
      problem(place, "a number beyond a double's range");
      return 0.0;
    }
    return d;
  }

  Json number(double x, const Place* place) {
    if (!std::isfinite(x)) {
      problem(place, "must be a finite number (JSON has no nan or inf); got " +
                         std::string(std::isnan(x) ? "nan" : x > 0 ? "inf" : "-inf"));
      return 0.0;
    }
    return x;
  }
};

}  // namespace

Json to_json(py::handle object, const std::string& path, std::vector<InputProblem>& problems) {
  const Place root{nullptr, path};
  return Converter{problems}.convert(object, path.empty() ? nullptr : &root, 0);
}

Json to_json(py::handle object, const std::string& source, const std::string& path) {
  std::vector<InputProblem> problems;
  Json out = to_json(object, path, problems);
  throw_if_any(source, problems);
  return out;
}

py::object to_python(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null:
      return py::none();
    case Json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case Json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case Json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case Json::value_t::number_float:
      return py::float_(j.get<double>());
    case Json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case Json::value_t::array: {
      py::list out(j.size());
      std::size_t i = 0;
      for (const Json& e : j) out[i++] = to_python(e);
      return out;
    }
    case Json::value_t::object: {
      py::dict out;
      for (const auto& [k, v] : j.items()) out[py::str(k)] = to_python(v);
      return out;
    }
    default:
      return py::none();
  }
}

}  // namespace limbmatch::python
