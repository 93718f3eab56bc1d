// A streaming JSON writer: a document written piece by piece (objects,
// arrays, keys, whole values) with exactly the layout of nlohmann's
// dump(indent), so that a large array (the Pareto set, thousands of designs;
// a simulation's samples) goes out element by element, each element built
// and dumped on its own, without the document being held in memory.
//
//   JsonWriter w(std::cout, 2);
//   w.begin_object();
//   w.key("count"); w.value(3);
//   w.key("designs"); w.begin_array();
//   for (...) w.value(design_json(...));
//   w.end_array();
//   w.end_object();
//
// Keys are written in the order given: to reproduce dump()'s text for
// nlohmann::json (whose objects sort their keys) give them sorted, e.g. by
// iterating a Json object's items() (members() does that).
//
// The text is gathered in the writer's own buffer and handed to the stream
// in large pieces (when the buffer fills, when the document is complete, and
// on destruction): a character at a time, a synchronised std::cout costs a
// C stdio call per character, most of a simulation answer's writing time.
#pragma once

#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "limbmatch/io/json_input.hpp"

namespace limbmatch {

class JsonWriter {
 public:
  // indent < 0: compact, as dump() without indentation.
  explicit JsonWriter(std::ostream& os, int indent = 2);
  ~JsonWriter();
  JsonWriter(const JsonWriter&) = delete;
  JsonWriter& operator=(const JsonWriter&) = delete;

  void begin_object();
  void end_object();
  void begin_array();
  void end_array();
  // The next member's key (inside an object; its value follows).
  void key(std::string_view name);
  // A whole value: an array element, a member's value after key(), or the
  // document itself.
  void value(const Json& v);
  // Scalars written straight to the stream, in the very text dump() gives
  // them (a non-finite number as null), without a Json built: for the
  // elements of a large array, such as a simulation's samples.
  void number(double x);
  void boolean(bool b);
  // Every member of a Json object, in its order, as key() + value().
  void members(const Json& object);

  // Whether every object and array begun has been ended.
  bool complete() const { return stack_.empty() && started_; }

  // Hands the buffered text to the stream (done by itself when the document
  // is complete).
  void flush();

 private:
  struct Level {
    bool object = false;
    bool empty = true;
  };
  void before_value();  // separator, newline and indentation for a new value
  void newline(std::size_t depth);
  void spaces(std::size_t n);
  // Into the writer's buffer; flush() hands it to the stream's buffer (no
  // sentry), and a failed write sets the stream's badbit, as the stream's
  // own would.
  void put(char c) { buffer_.push_back(c); }
  void write(std::string_view text) {
    buffer_.append(text);
    if (buffer_.size() >= kFlushBytes) flush();
  }
  void top_level_done() {
    if (stack_.empty()) flush();
  }
  static constexpr std::size_t kFlushBytes = std::size_t{1} << 16;

  std::ostream& os_;
  std::streambuf* out_;
  int indent_;
  std::string buffer_;  // text not yet handed to the stream
  std::string spaces_;  // indentation, written in one piece
  std::vector<Level> stack_;
  bool after_key_ = false;
  bool started_ = false;
};

}  // namespace limbmatch
