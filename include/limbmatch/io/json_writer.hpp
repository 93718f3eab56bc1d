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

 private:
  struct Level {
    bool object = false;
    bool empty = true;
  };
  void before_value();  // separator, newline and indentation for a new value
  void newline(std::size_t depth);
  void spaces(std::size_t n);
  // Straight to the stream's buffer (no sentry per character); a failed
  // write sets the stream's badbit, as the stream's own would.
  void put(char c) {
    if (out_ == nullptr || out_->sputc(c) == std::char_traits<char>::eof())
      os_.setstate(std::ios::badbit);
  }
  void write(std::string_view text) {
    const auto n = static_cast<std::streamsize>(text.size());
    if (out_ == nullptr || out_->sputn(text.data(), n) != n) os_.setstate(std::ios::badbit);
  }

  std::ostream& os_;
  std::streambuf* out_;
  int indent_;
  std::string spaces_;  // indentation, written in one piece
  std::vector<Level> stack_;
  bool after_key_ = false;
  bool started_ = false;
};

}  // namespace limbmatch
