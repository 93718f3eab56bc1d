#include "limbmatch/io/json_writer.hpp"

#include <array>
#include <cassert>
#include <cmath>
#include <string>

#include <nlohmann/detail/conversions/to_chars.hpp>

namespace limbmatch {

JsonWriter::JsonWriter(std::ostream& os, int indent) : os_(os), out_(os.rdbuf()), indent_(indent) {
  buffer_.reserve(kFlushBytes + 4096);
}

// A destructor must not throw. The text still buffered here is a document
// left unfinished by an exception (a finished one was handed over when it
// completed), and the stream may throw while the stack unwinds (an output
// file's cancelled or failed write): then the text is not wanted.
JsonWriter::~JsonWriter() {
  try {
    flush();
  } catch (...) {
  }
}

void JsonWriter::flush() {
  if (buffer_.empty()) return;
  const auto n = static_cast<std::streamsize>(buffer_.size());
  if (out_ == nullptr || out_->sputn(buffer_.data(), n) != n) os_.setstate(std::ios::badbit);
  buffer_.clear();
}


void JsonWriter::newline(std::size_t depth) {
  if (indent_ < 0) return;
  put('\n');
  spaces(depth * static_cast<std::size_t>(indent_));
}

void JsonWriter::spaces(std::size_t n) {
  if (spaces_.size() < n) spaces_.resize(n, ' ');
  write(std::string_view(spaces_).substr(0, n));
}

namespace {

// A key dump() writes as it is: printable ASCII without quote or backslash.
bool plain(std::string_view name) {
  for (const char c : name)
    if (c < 0x20 || c > 0x7e || c == '"' || c == '\\') return false;
  return true;
}

}  // namespace

void JsonWriter::before_value() {
  started_ = true;
  if (after_key_) {  // the key wrote its own separator
    after_key_ = false;
    return;
  }
  if (stack_.empty()) return;
  Level& level = stack_.back();
  assert(!level.object && "an object member needs key() first");
  if (!level.empty) put(',');
  level.empty = false;
  newline(stack_.size());
}

void JsonWriter::key(std::string_view name) {
  assert(!stack_.empty() && stack_.back().object && !after_key_);
  Level& level = stack_.back();
  if (!level.empty) put(',');
  level.empty = false;
  newline(stack_.size());
  if (plain(name)) {
    put('"');
    write(name);
    put('"');
  } else {
    write(Json(std::string(name)).dump());
  }
  write(indent_ < 0 ? ":" : ": ");
  after_key_ = true;
}

void JsonWriter::begin_object() {
  before_value();
  put('{');
  stack_.push_back({true, true});
}

void JsonWriter::begin_array() {
  before_value();
  put('[');
  stack_.push_back({false, true});
}

void JsonWriter::end_object() {
  assert(!stack_.empty() && stack_.back().object && !after_key_);
  const bool empty = stack_.back().empty;
  stack_.pop_back();
  if (!empty) newline(stack_.size());
  put('}');
  top_level_done();
}

void JsonWriter::end_array() {
  assert(!stack_.empty() && !stack_.back().object);
  const bool empty = stack_.back().empty;
  stack_.pop_back();
  if (!empty) newline(stack_.size());
  put(']');
  top_level_done();
}

void JsonWriter::value(const Json& v) {
  before_value();
  const std::string text = v.dump(indent_);
  if (indent_ <= 0 || stack_.empty()) {
    write(text);
    top_level_done();
    return;
  }
  // dump() lays the value out from column 0; every newline in it is layout
  // (strings escape theirs), so shifting each line by the depth places it.
  const std::size_t shift = stack_.size() * static_cast<std::size_t>(indent_);
  std::size_t from = 0;
  for (std::size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', from)) {
    write(std::string_view(text).substr(from, at + 1 - from));
    spaces(shift);
    from = at + 1;
  }
  write(std::string_view(text).substr(from));
}

void JsonWriter::number(double x) {
  before_value();
  if (!std::isfinite(x)) {
    write("null");
    top_level_done();
    return;
  }
  // nlohmann's own formatting (Grisu2 and its layout), so that the text is
  // dump()'s to the byte.
  std::array<char, 64> buf;
  const char* end = nlohmann::detail::to_chars(buf.data(), buf.data() + buf.size(), x);
  write({buf.data(), static_cast<std::size_t>(end - buf.data())});
  top_level_done();
}

void JsonWriter::boolean(bool b) {
  before_value();
  write(b ? "true" : "false");
  top_level_done();
}

void JsonWriter::members(const Json& object) {
  for (const auto& [k, v] : object.items()) {
    key(k);
    value(v);
  }
}

}  // namespace limbmatch
