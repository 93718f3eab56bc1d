#include "limbmatch/io/json_input.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace limbmatch {

void Diagnostics::add(std::string path, std::string reason) {
  problems_.push_back({std::move(path), std::move(reason)});
}

void Diagnostics::throw_if_any(const std::string& source) const {
  if (!problems_.empty()) throw InputError(source, problems_);
}

std::string type_name(const Json& j) {
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_boolean()) return "a boolean";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "null";
}

ObjectReader::ObjectReader(const Json& j, std::string path, Diagnostics& diag)
    : path_(std::move(path)), diag_(diag) {
  if (j.is_object())
    object_ = &j;
  else
    diag_.add(path_, "must be an object, got " + type_name(j));
}

bool ObjectReader::has(std::string_view key) const {
  return object_ && object_->contains(key);
}

const Json* ObjectReader::member(std::string_view key, bool required) {
  known_.emplace_back(key);
  if (!object_) return nullptr;
  const auto it = object_->find(key);
  if (it == object_->end()) {
    if (required) diag_.add(path(key), "missing required field");
    return nullptr;
  }
  return &*it;
}

namespace {

// A finite JSON number, or a reported problem.
std::optional<double> as_number(const Json& j, const std::string& path, Diagnostics& diag) {
  if (!j.is_number()) {
    diag.add(path, "must be a number, got " + type_name(j));
    return std::nullopt;
  }
  const double x = j.get<double>();
  if (!std::isfinite(x)) {
    diag.add(path, "must be finite");
    return std::nullopt;
  }
  return x;
}

}  // namespace

double ObjectReader::number(std::string_view key) {
  const Json* j = member(key, true);
  if (!j) return 0.0;
  return as_number(*j, path(key), diag_).value_or(0.0);
}

double ObjectReader::number(std::string_view key, double fallback) {
  const Json* j = member(key, false);
  if (!j) return fallback;
  return as_number(*j, path(key), diag_).value_or(fallback);
}

std::optional<double> ObjectReader::optional_number(std::string_view key) {
  const Json* j = member(key, false);
  if (!j) return std::nullopt;
  return as_number(*j, path(key), diag_);
}

long long ObjectReader::integer(std::string_view key, long long fallback) {
  const Json* j = member(key, false);
  if (!j) return fallback;
  if (!j->is_number_integer()) {
    diag_.add(path(key), "must be a whole number, got " +
                             (j->is_number() ? format_number(j->get<double>()) : type_name(*j)));
    return fallback;
  }
  return j->get<long long>();
}

bool ObjectReader::boolean(std::string_view key, bool fallback) {
  const Json* j = member(key, false);
  if (!j) return fallback;
  if (!j->is_boolean()) {
    diag_.add(path(key), "must be true or false, got " + type_name(*j));
    return fallback;
  }
  return j->get<bool>();
}

std::string ObjectReader::string(std::string_view key, std::string fallback) {
  const Json* j = member(key, false);
  if (!j) return fallback;
  if (!j->is_string()) {
    diag_.add(path(key), "must be a string, got " + type_name(*j));
    return fallback;
  }
  return j->get<std::string>();
}

std::string ObjectReader::choice(std::string_view key, const std::vector<std::string>& choices,
                                 std::string fallback) {
  const bool present = has(key);
  std::string value = string(key, fallback);
  if (present && std::find(choices.begin(), choices.end(), value) == choices.end()) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
    diag_.add(path(key), "must be one of " + list + ", got \"" + value + "\"");
    return fallback;
  }
  return value;
}

const Json* ObjectReader::array(std::string_view key, bool required) {
  const Json* j = member(key, required);
  if (j && !j->is_array()) {
    diag_.add(path(key), "must be an array, got " + type_name(*j));
    return nullptr;
  }
  return j;
}

void ObjectReader::require(std::string_view key, bool ok, const std::string& reason) {
  if (!ok) diag_.add(path(key), reason);
}

void ObjectReader::finish() {
  if (!object_) return;
  for (const auto& [key, value] : object_->items()) {
    if (std::find(known_.begin(), known_.end(), key) == known_.end()) {
      std::string list;
      for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
      diag_.add(path(key), "unknown field (expected one of: " + list + ")");
    }
  }
}

Json load_json_file(const std::string& filename) {
  std::ifstream in(filename, std::ios::binary);
  if (!in) throw InputError(filename, {{"", "cannot open the file"}});
  std::stringstream buffer;
  buffer << in.rdbuf();
  try {
    return Json::parse(buffer.str());
  } catch (const Json::parse_error& e) {
    throw InputError(filename, {{"", std::string("not valid JSON: ") + e.what()}});
  }
}

}  // namespace limbmatch
