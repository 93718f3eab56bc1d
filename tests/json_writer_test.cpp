// The streaming JSON writer writes, piece by piece, exactly the text of
// nlohmann's dump() for the same document, at every indentation.
#include "limbmatch/io/json_writer.hpp"

#include <sstream>

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace limbmatch
