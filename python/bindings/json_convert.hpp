// Python objects <-> JSON documents for the module's inputs and outputs.
// Inputs arrive as the dicts a user would write to a file; they become the
// nlohmann::json the io layer's readers check, so a dict is judged exactly
// as the same JSON in a file would be. A value JSON cannot hold (a set, a
// NaN, a key that is not a string) is a problem at its JSON path.
#pragma once

#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "limbmatch/io/json_input.hpp"

namespace limbmatch::python {

// Converts `object` to JSON, appending a problem at its path (under
// `path`) for every value that JSON cannot hold. Accepts dict (str keys),
// list, tuple, str, int, float, bool, None, and anything with tolist()
// (numpy arrays and scalars). Needs the GIL.
Json to_json(pybind11::handle object, const std::string& path,
             std::vector<InputProblem>& problems);

// The same, throwing InputError(source, problems) when there are any.
Json to_json(pybind11::handle object, const std::string& source, const std::string& path);

// A JSON document as Python values (dict, list, str, int, float, bool, None).
pybind11::object to_python(const Json& json);

}  // namespace limbmatch::python
