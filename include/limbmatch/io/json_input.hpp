// Checked reading of JSON input. Every problem is reported with the JSON path
// of the offending field (e.g. `thigh.masses[1].position`) and a reason, and
// reading goes on after a problem so that one run reports all of them.
// This is the only place where user input is validated; the numerical core
// trusts its (plain struct) arguments. The problem type is the core layer's
// (core/input_error.hpp), so that every layer can report problems.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "limbmatch/core/format.hpp"
#include "limbmatch/core/input_error.hpp"

namespace limbmatch {

using Json = nlohmann::json;

// Collects problems while a document is read.
class Diagnostics {
 public:
  void add(std::string path, std::string reason);
  bool empty() const { return problems_.empty(); }
  const std::vector<InputProblem>& problems() const { return problems_; }
  // Throws InputError(source, problems) if anything was reported.
  void throw_if_any(const std::string& source) const;

 private:
  std::vector<InputProblem> problems_;
};

// A JSON value's type as a user would name it ("number", "string", ...).
std::string type_name(const Json& j);

// Reads the fields of one JSON object. Each accessor marks its key as known;
// finish() reports the keys nobody asked for. A missing required field or a
// value of the wrong type is reported and a neutral value returned, so the
// caller can go on.
class ObjectReader {
 public:
  ObjectReader(const Json& j, std::string path, Diagnostics& diag);
  ObjectReader(const ObjectReader&) = delete;
  ObjectReader& operator=(const ObjectReader&) = delete;

  bool is_object() const { return object_ != nullptr; }
  const std::string& path() const { return path_; }
  std::string path(std::string_view key) const { return join_path(path_, key); }
  Diagnostics& diagnostics() { return diag_; }
  bool has(std::string_view key) const;

  // The raw member, marked known; nullptr if absent (reported if required).
  const Json* member(std::string_view key, bool required);

  double number(std::string_view key);                   // required
  double number(std::string_view key, double fallback);  // optional
  std::optional<double> optional_number(std::string_view key);
  long long integer(std::string_view key, long long fallback);
  bool boolean(std::string_view key, bool fallback);
  std::string string(std::string_view key, std::string fallback);
  // A string that must be one of `choices`.
  std::string choice(std::string_view key, const std::vector<std::string>& choices,
                     std::string fallback);
  // Required array (an empty array if absent and not required).
  const Json* array(std::string_view key, bool required);

  // Adds a problem at `key` unless `ok`.
  void require(std::string_view key, bool ok, const std::string& reason);
  // Reports every key that no accessor asked for.
  void finish();

 private:
  const Json* object_ = nullptr;
  std::string path_;
  Diagnostics& diag_;
  std::vector<std::string> known_;
};

// Parses a file as JSON; throws InputError (naming the file) when it cannot be
// read or is not valid JSON.
Json load_json_file(const std::string& filename);

}  // namespace limbmatch
