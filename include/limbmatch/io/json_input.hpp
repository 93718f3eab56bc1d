// Checked reading of JSON input. Every problem is reported with the JSON path
// of the offending field (e.g. `thigh.masses[1].position`) and a reason, and
// reading goes on after a problem so that one run reports all of them.
// The readers check the JSON's shape (types, required and unknown keys, the
// JSON-only forms); the rules on the values are the library's validate()
// functions, whose problems Diagnostics::add_all puts at their JSON paths.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "limbmatch/core/format.hpp"
#include "limbmatch/core/input_error.hpp"

namespace limbmatch {

using Json = nlohmann::json;

// Collects problems while a document is read: the readers' own, then the
// library's checks of what they built.
class Diagnostics {
 public:
  // A problem with the JSON itself (missing, of the wrong type or shape, an
  // unknown key): the reader put a neutral value in its place.
  void add(std::string path, std::string reason);
  // A problem with how the JSON states a value that was still read (two
  // alternatives given at once): the fields inside it are still checked.
  void add_form(std::string path, std::string reason);
  // The library's problems with the object read at `prefix` (validate()),
  // at their JSON paths (see alias). Left out are problems the readers have
  // already reported in the JSON's own terms (one at the same path), and
  // those that would judge a neutral value: at, inside or around a field
  // whose JSON could not be read.
  void add_all(std::string_view prefix, const std::vector<InputProblem>& problems);
  // Where the JSON wrote a field in another form than the struct holds it:
  // problems at `field` (a full path) or inside it are reported at `json`.
  // `whole`: the struct element was derived from the JSON element `json` as a
  // whole (a cone's segment), so a problem inside it is reported at `json`
  // and names the derived field in its reason; otherwise `field` is a renamed
  // field (`inertia_com` given as `inertia_proximal`). Either is left out when
  // the readers reported anything at or inside `json`.
  void alias(std::string field, std::string json, bool whole);
  // Leaves out the library's problems at, inside or around `path`: they would
  // judge it together with a neutral value the reader put in place of another
  // field whose JSON was wrong (a half-plane's point, judged with its normal).
  void leave_unchecked(std::string path);
  // Notes that the readers reached the field at `path` (ObjectReader does):
  // the report lists the library's problems among the readers' in the
  // order the fields were read, as the document has them.
  void visit(std::string path);

  bool empty() const { return problems_.empty(); }
  const std::vector<InputProblem>& problems() const { return problems_; }
  // Throws InputError(source, problems) if anything was reported.
  void throw_if_any(const std::string& source) const;

 private:
  struct Alias {
    std::string field, json;
    bool whole = false;
  };
  std::size_t order_of(const std::string& path) const;

  std::vector<InputProblem> problems_;
  std::vector<bool> unread_;         // per problem: the JSON there could not be read
  std::vector<std::size_t> order_;   // per problem: where it comes in the document
  std::vector<Alias> aliases_;
  std::vector<std::string> unchecked_;
  std::vector<std::string> visited_;  // fields in the order they were read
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
  // A whole number that fits an int, for the library's int fields.
  int int_number(std::string_view key, int fallback);
  // A whole number >= 0, for the library's counts.
  std::size_t count(std::string_view key, std::size_t fallback);
  bool boolean(std::string_view key, bool fallback);
  std::string string(std::string_view key, std::string fallback);
  // A string that must be one of `choices`.
  std::string choice(std::string_view key, const std::vector<std::string>& choices,
                     std::string fallback);
  // Required array (an empty array if absent and not required).
  const Json* array(std::string_view key, bool required);

  // Adds a problem at `key` unless `ok` (a rule on a JSON-only form).
  void require(std::string_view key, bool ok, const std::string& reason);
  // Reports every key that no accessor asked for.
  void finish();

 private:
  const Json* object_ = nullptr;
  std::string path_;
  Diagnostics& diag_;
  std::vector<std::string> known_;
};

// What a JSON document may be (README "Input limits"): a file larger than
// kMaxJsonBytes, or not a regular file (a device, a pipe that never ends),
// is refused before it is read; objects and arrays nested deeper than
// kMaxJsonDepth, a key given twice in one object, and a number beyond a
// double's range are refused while it is parsed, each at its JSON path.
inline constexpr std::size_t kMaxJsonBytes = std::size_t{64} << 20;  // 64 MiB
inline constexpr std::size_t kMaxJsonDepth = 64;

// Parses JSON text under those limits; throws InputError naming `source`.
Json parse_json_text(std::string_view text, const std::string& source);

// Parses a file as JSON; throws InputError (naming the file) when it cannot be
// read, breaks the limits above or is not valid JSON. `max_bytes` replaces
// kMaxJsonBytes for documents limbmatch wrote itself (a results.json of a
// large sample is larger).
Json load_json_file(const std::string& filename, std::size_t max_bytes = kMaxJsonBytes);

// The size limit for a results.json read back (limbmatch report): 4 GiB.
inline constexpr std::size_t kMaxResultsBytes = std::size_t{4} << 30;

}  // namespace limbmatch
