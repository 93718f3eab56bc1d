#include "limbmatch/io/json_writer.hpp"

#include <cassert>
#include <string>

namespace limbmatch {

JsonWriter::JsonWriter(std::ostream& os, int indent) : os_(os), indent_(indent) {}

void JsonWriter::newline(std::size_t depth) {
  if (indent_ < 0) return;
  os_.put('\n');
  for (std::size_t i = 0; i < depth * static_cast<std::size_t>(indent_); ++i) os_.put(' ');
}

void JsonWriter::before_value() {
  started_ = true;
  if (after_key_) {  // the key wrote its own separator
    after_key_ = false;
    return;
  }
  if (stack_.empty()) return;
  Level& level = stack_.back();
  assert(!level.object && "an object member needs key() first");
  if (!level.empty) os_.put(',');
  level.empty = false;
  newline(stack_.size());
}

void JsonWriter::key(std::string_view name) {
  assert(!stack_.empty() && stack_.back().object && !after_key_);
  Level& level = stack_.back();
  if (!level.empty) os_.put(',');
  level.empty = false;
  newline(stack_.size());
  os_ << Json(std::string(name)).dump() << (indent_ < 0 ? ":" : ": ");
  after_key_ = true;
}

void JsonWriter::begin_object() {
  before_value();
  os_.put('{');
  stack_.push_back({true, true});
}

void JsonWriter::begin_array() {
  before_value();
  os_.put('[');
  stack_.push_back({false, true});
}

void JsonWriter::end_object() {
  assert(!stack_.empty() && stack_.back().object && !after_key_);
  const bool empty = stack_.back().empty;
  stack_.pop_back();
  if (!empty) newline(stack_.size());
  os_.put('}');
}

void JsonWriter::end_array() {
  assert(!stack_.empty() && !stack_.back().object);
  const bool empty = stack_.back().empty;
  stack_.pop_back();
  if (!empty) newline(stack_.size());
  os_.put(']');
}

void JsonWriter::value(const Json& v) {
  before_value();
  const std::string text = v.dump(indent_);
  if (indent_ <= 0 || stack_.empty()) {
    os_ << text;
    return;
  }
  // dump() lays the value out from column 0; every newline in it is layout
  // (strings escape theirs), so shifting each line by the depth places it.
  const std::size_t shift = stack_.size() * static_cast<std::size_t>(indent_);
  std::size_t from = 0;
  for (std::size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', from)) {
    os_.write(text.data() + from, static_cast<std::streamsize>(at + 1 - from));
    for (std::size_t i = 0; i < shift; ++i) os_.put(' ');
    from = at + 1;
  }
  os_.write(text.data() + from, static_cast<std::streamsize>(text.size() - from));
}

void JsonWriter::members(const Json& object) {
  for (const auto& [k, v] : object.items()) {
    key(k);
    value(v);
  }
}

}  // namespace limbmatch
