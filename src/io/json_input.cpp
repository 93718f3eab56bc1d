#include "limbmatch/io/json_input.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <limits>
#include <sstream>
#include <unordered_set>

namespace limbmatch {

namespace {

// Whether `path` is `outer` or lies inside it (`outer.key...`, `outer[i]...`).
bool within(std::string_view path, std::string_view outer) {
  if (outer.empty()) return true;
  if (path.size() < outer.size() || path.compare(0, outer.size(), outer) != 0) return false;
  return path.size() == outer.size() || path[outer.size()] == '.' || path[outer.size()] == '[';
}

}  // namespace

void Diagnostics::add(std::string path, std::string reason) {
  problems_.push_back({std::move(path), std::move(reason)});
  unread_.push_back(true);
  order_.push_back(visited_.size());
}

void Diagnostics::add_form(std::string path, std::string reason) {
  problems_.push_back({std::move(path), std::move(reason)});
  unread_.push_back(false);
  order_.push_back(visited_.size());
}

void Diagnostics::visit(std::string path) { visited_.push_back(std::move(path)); }

// Just after the field at `path` was read, or the nearest field holding it.
std::size_t Diagnostics::order_of(const std::string& path) const {
  std::string p = path;
  while (!p.empty()) {
    for (std::size_t k = 0; k < visited_.size(); ++k)
      if (visited_[k] == p) return k + 1;
    const std::size_t cut = p.find_last_of(".[");
    p.erase(cut == std::string::npos ? 0 : cut);
  }
  return 0;
}

void Diagnostics::alias(std::string field, std::string json, bool whole) {
  aliases_.push_back({std::move(field), std::move(json), whole});
}

void Diagnostics::leave_unchecked(std::string path) { unchecked_.push_back(std::move(path)); }

void Diagnostics::add_all(std::string_view prefix, const std::vector<InputProblem>& problems) {
  std::vector<InputProblem> fresh;
  for (const InputProblem& p : problems) {
    std::string path = join_path(prefix, p.path);
    std::string reason = p.reason;
    // The longest alias that holds the path.
    const Alias* a = nullptr;
    for (const Alias& x : aliases_)
      if (within(path, x.field) && (!a || x.field.size() > a->field.size())) a = &x;
    if (a) {
      std::string rest = path.substr(a->field.size());
      if (a->whole) {
        if (!rest.empty() && rest.front() == '.') rest.erase(0, 1);
        if (!rest.empty()) reason = "its " + rest + " " + reason;
        path = a->json;
      } else {
        path = a->json + rest;
      }
    }
    bool said = false;
    for (std::size_t i = 0; i < problems_.size() && !said; ++i) {
      const std::string& q = problems_[i].path;
      said = q == path || (a && within(q, path)) ||
             (unread_[i] && (within(path, q) || within(q, path)));
    }
    for (std::size_t i = 0; i < unchecked_.size() && !said; ++i)
      said = within(path, unchecked_[i]) || within(unchecked_[i], path);
    if (!said) fresh.push_back({std::move(path), std::move(reason)});
  }
  // Among the readers' problems, where each field comes in the document.
  for (InputProblem& p : fresh) {
    const std::size_t order = order_of(p.path);
    const auto at = std::upper_bound(order_.begin(), order_.end(), order) - order_.begin();
    problems_.insert(problems_.begin() + at, std::move(p));
    unread_.insert(unread_.begin() + at, false);
    order_.insert(order_.begin() + at, order);
  }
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
  diag_.visit(path(key));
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
  // A whole number past 2^63 - 1 is held unsigned: read as long long it
  // would turn negative (18446744073709551615 reported as "got -1").
  if (j->is_number_unsigned() &&
      j->get<unsigned long long>() > static_cast<unsigned long long>(std::numeric_limits<long long>::max())) {
    diag_.add(path(key), "must be a whole number in [" +
                             std::to_string(std::numeric_limits<long long>::min()) + ", " +
                             std::to_string(std::numeric_limits<long long>::max()) + "]; got " +
                             std::to_string(j->get<unsigned long long>()));
    return fallback;
  }
  return j->get<long long>();
}

int ObjectReader::int_number(std::string_view key, int fallback) {
  const bool present = has(key);
  const long long n = integer(key, fallback);
  if (present && (n < std::numeric_limits<int>::min() || n > std::numeric_limits<int>::max())) {
    diag_.add(path(key), "must be a whole number in [" +
                             std::to_string(std::numeric_limits<int>::min()) + ", " +
                             std::to_string(std::numeric_limits<int>::max()) + "]; got " +
                             std::to_string(n));
    return fallback;
  }
  return static_cast<int>(n);
}

std::size_t ObjectReader::count(std::string_view key, std::size_t fallback) {
  const bool present = has(key);
  const long long n = integer(key, static_cast<long long>(fallback));
  if (present && n < 0) {
    diag_.add(path(key), "must be >= 0; got " + std::to_string(n));
    return fallback;
  }
  return static_cast<std::size_t>(n);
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

namespace {

// Where the parser is in the document, for the problems it finds: one frame
// per open object (its current key) or array (its current index).
class PathTracker {
 public:
  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) p = f.object ? join_path(p, f.key) : index_path(p, f.index);
    return p;
  }
  std::size_t depth() const { return frames_.size(); }

  // The parser's callback: keeps the path, refuses duplicate keys and deep
  // nesting by throwing the problem (the parse stops there).
  bool operator()(int, Json::parse_event_t event, const Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
      case Json::parse_event_t::array_start:
        if (frames_.size() >= kMaxJsonDepth)
          throw InputProblem{path(), "nested deeper than " + std::to_string(kMaxJsonDepth) +
                                         " levels of objects and arrays"};
        frames_.push_back({event == Json::parse_event_t::object_start, {}, 0, {}});
        break;
      case Json::parse_event_t::key: {
        Frame& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second)
          throw InputProblem{path(), "is given twice in one object"};
        break;
      }
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        frames_.pop_back();
        next();
        break;
      case Json::parse_event_t::value:
        next();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object = false;
    std::string key;
    std::size_t index = 0;
    std::unordered_set<std::string> keys;  // seen so far (hashed: a hostile document may
                                           // hold an object of a million keys)
  };
  void next() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
  }
  std::vector<Frame> frames_;
};

}  // namespace

Json parse_json_text(std::string_view text, const std::string& source) {
  PathTracker tracker;
  try {
    return Json::parse(text.begin(), text.end(), std::ref(tracker));
  } catch (const InputProblem& p) {
    throw InputError(source, {p});
  } catch (const Json::out_of_range&) {
    // The one range error of parsing: a number that overflows a double.
    throw InputError(source, {{tracker.path(), "is a number beyond a double's range (about "
                                               "1.8e308); got a larger one"}});
  } catch (const Json::parse_error& e) {
    throw InputError(source, {{"", std::string("not valid JSON: ") + e.what()}});
  }
}

Json load_json_file(const std::string& filename, std::size_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(filename, ec);
  if (ec || !std::filesystem::exists(status))
    throw InputError(filename, {{"", "cannot open the file"}});
  if (!std::filesystem::is_regular_file(status))
    throw InputError(filename, {{"", "is not a regular file (a device or a pipe is not read)"}});
  const auto size = std::filesystem::file_size(filename, ec);
  if (!ec && size > max_bytes)
    throw InputError(filename, {{"", "is " + std::to_string(size) + " bytes, more than the " +
                                         std::to_string(max_bytes) +
                                         " a limbmatch document may be"}});
  std::ifstream in(filename, std::ios::binary);
  if (!in) throw InputError(filename, {{"", "cannot open the file"}});
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_json_text(buffer.str(), filename);
}

}  // namespace limbmatch
