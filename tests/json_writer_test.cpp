// The streaming JSON writer writes, piece by piece, exactly the text of
// nlohmann's dump() for the same document, at every indentation.
#include "limbmatch/io/json_writer.hpp"

#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "limbmatch/io/scenario_json.hpp"
#include "limbmatch/io/simulation_json.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

// Streams `doc` through the writer: objects and arrays opened and closed by
// the writer, scalars (and every value below `depth`) as whole values.
void stream(JsonWriter& w, const Json& doc, int depth) {
  if (depth == 0 || !doc.is_structured()) {
    w.value(doc);
    return;
  }
  if (doc.is_object()) {
    w.begin_object();
    for (const auto& [k, v] : doc.items()) {
      w.key(k);
      stream(w, v, depth - 1);
    }
    w.end_object();
  } else {
    w.begin_array();
    for (const Json& v : doc) stream(w, v, depth - 1);
    w.end_array();
  }
}

Json sample_document() {
  return Json::parse(R"({
    "name": "a \"quoted\"\nline", "count": 3, "ratio": 0.1, "none": null, "yes": true,
    "empty_array": [], "empty_object": {},
    "designs": [{"variables": {"m1a": 1.5, "l1a": 0.2}, "tags": ["x", "y"], "nested": [[1, 2], []]},
                {"variables": {}, "tags": [], "nested": [{}]}],
    "unicode": "\u00e9\u4e2d",
    "z_last": {"deep": {"deeper": [1, {"deepest": "ok"}]}}
  })");
}

TEST(JsonWriter, SameTextAsDumpAtEveryIndentAndDepth) {
  const Json doc = sample_document();
  for (int indent : {-1, 0, 1, 2, 4})
    for (int depth : {0, 1, 2, 3, 10}) {
      std::ostringstream out;
      JsonWriter w(out, indent);
      stream(w, doc, depth);
      EXPECT_TRUE(w.complete());
      EXPECT_EQ(out.str(), doc.dump(indent)) << "indent " << indent << ", depth " << depth;
    }
}

TEST(JsonWriter, MembersAndScalarsAtTheTop) {
  const Json doc = sample_document();
  std::ostringstream out;
  JsonWriter w(out, 2);
  w.begin_object();
  w.members(doc);
  w.end_object();
  EXPECT_EQ(out.str(), doc.dump(2));
  std::ostringstream scalar;
  JsonWriter s(scalar, 2);
  s.value(42);
  EXPECT_EQ(scalar.str(), "42");
  EXPECT_TRUE(s.complete());
}

// The array written element by element is valid JSON that reads back as the
// document (the writer's reason to exist: the Pareto set, the samples).
TEST(JsonWriter, LargeArrayElementByElement) {
  std::ostringstream out;
  JsonWriter w(out, 2);
  w.begin_object();
  w.key("count");
  w.value(1000);
  w.key("pareto");
  w.begin_array();
  Json expected = {{"count", 1000}, {"pareto", Json::array()}};
  for (int i = 0; i < 1000; ++i) {
    const Json d = {{"index", i}, {"variables", {{"m1a", 0.5 * i}}}};
    w.value(d);
    expected["pareto"].push_back(d);
  }
  w.end_array();
  w.end_object();
  EXPECT_EQ(out.str(), expected.dump(2));
  EXPECT_EQ(Json::parse(out.str()), expected);
}

// The writer gathers its text but hands a large document to the stream
// while it is still being written (its buffer stays bounded), and the whole
// text once it is complete, with the writer still alive.
// A writer destroyed while an exception unwinds the stack, over a stream
// that throws too (an output file whose write was cancelled): the second
// exception stays inside the destructor instead of terminating the program.
TEST(JsonWriter, AStreamThatThrowsWhileTheStackUnwindsDoesNotTerminate) {
  struct Throwing : std::streambuf {
    int_type overflow(int_type) override { throw std::runtime_error("write cancelled"); }
    std::streamsize xsputn(const char*, std::streamsize) override {
      throw std::runtime_error("write cancelled");
    }
  };
  Throwing buffer;
  std::ostream os(&buffer);
  EXPECT_THROW(
      {
        JsonWriter w(os, 2);
        w.begin_array();
        w.number(1.0);
        throw std::logic_error("unwinding");
      },
      std::logic_error);
}

TEST(JsonWriter, HandsALargeDocumentToTheStreamInPieces) {
  std::ostringstream out;
  JsonWriter w(out, 2);
  w.begin_array();
  Json expected = Json::array();
  for (int i = 0; i < 20000; ++i) {
    w.number(0.1 * i);
    expected.push_back(0.1 * i);
  }
  const std::size_t before_end = out.view().size();
  EXPECT_GT(before_end, 0u);
  EXPECT_LT(before_end, expected.dump(2).size());
  w.end_array();
  EXPECT_EQ(out.str(), expected.dump(2));
}

// number() and boolean() write what dump() writes for the same scalar.
TEST(JsonWriter, ScalarsAsDumpWritesThem) {
  for (double x : {0.0, -0.0, 2.0, -3.5, 0.1, 1e-5, 1.5e-4, 123456789012345680.0, 1e15, 1e16,
                   1e21, 9.620082508376981e-14, -43.287778447803205, 5e-324,
                   std::numeric_limits<double>::max(), std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity()}) {
    std::ostringstream out;
    JsonWriter w(out, 1);
    w.begin_array();
    w.number(x);
    w.boolean(x > 0.0);
    w.end_array();
    EXPECT_EQ(out.str(), Json::array({x, x > 0.0}).dump(1)) << x;
  }
}

// A swing's document, written in pieces (samples without a Json each), is
// the dump of the document built from sample_json and event_json.
TEST(JsonWriter, SimulationDocumentIsTheDumpOfItsJson) {
  const SimulationFile input = load_simulation_file(test::source_path("problems/sys_h_swing.json"));
  const SimResult result = simulate(input.limb, input.scenario, DynamicsPath::bodies);
  ASSERT_GT(result.samples.size(), 100u);
  ASSERT_FALSE(result.events.empty());
  Json doc = {{"status", to_string(result.status)},
              {"message", result.message},
              {"path", to_string(DynamicsPath::bodies)},
              {"end_time", result.end_time},
              {"steps", result.steps},
              {"rhs_evaluations", result.rhs_evaluations},
              {"scenario", scenario_to_json(input.scenario)},
              {"samples", Json::array()},
              {"events", Json::array()}};
  for (const Sample& s : result.samples) doc["samples"].push_back(sample_json(s));
  for (const Event& e : result.events) doc["events"].push_back(event_json(e));
  for (int indent : {-1, 0, 1, 2}) {
    std::ostringstream out;
    write_simulation_json(out, result, input.scenario, DynamicsPath::bodies, indent);
    EXPECT_TRUE(out.str() == doc.dump(indent)) << "indent " << indent;
  }
}

}  // namespace
}  // namespace limbmatch
