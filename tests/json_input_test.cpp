// Reading JSON under limbmatch's input limits: what a document may not be
// (too deep, a key given twice, a number past a double, not a regular file,
// too large) is refused with an InputError at the JSON path where it occurs,
// never a crash or a hang.
#include "limbmatch/io/json_input.hpp"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace limbmatch {
namespace {

// The one problem a text is refused with.
InputProblem refusal(const std::string& text) {
  try {
    parse_json_text(text, "doc.json");
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "doc.json");
    EXPECT_EQ(e.problems().size(), 1u);
    if (!e.problems().empty()) return e.problems()[0];
  }
  ADD_FAILURE() << "not refused: " << text.substr(0, 80);
  return {};
}

TEST(JsonInput, ValidTextParses) {
  const Json j = parse_json_text(R"({"a": [1, {"b": 2.5}], "c": "x"})", "doc.json");
  EXPECT_EQ(j["a"][1]["b"].get<double>(), 2.5);
}

// Once a crash: a value nested ~60k levels deep overflowed the stack.
TEST(JsonInput, NestingSixtyThousandLevelsDeepIsRefusedAtItsPath) {
  const std::string deep = R"({"thigh": {"masses": )" + std::string(60000, '[') +
                           std::string(60000, ']') + "}}";
  const InputProblem p = refusal(deep);
  EXPECT_EQ(p.path.rfind("thigh.masses[0][0]", 0), 0u) << p.path;
  EXPECT_NE(p.reason.find("nested deeper than 64"), std::string::npos) << p.reason;
  // Just within the limit parses.
  const std::string ok = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  EXPECT_NO_THROW(parse_json_text(ok, "doc.json"));
}

// Once silently the last value: a key given twice.
TEST(JsonInput, DuplicateKeyIsRefusedAtItsPath) {
  const InputProblem p = refusal(R"({"thigh": {"masses": [{"mass": 1, "mass": 2}]}})");
  EXPECT_EQ(p.path, "thigh.masses[0].mass");
  EXPECT_NE(p.reason.find("twice"), std::string::npos);
  // The same key in two objects is fine.
  EXPECT_NO_THROW(parse_json_text(R"([{"mass": 1}, {"mass": 2}])", "doc.json"));
}

// Once exit 1 with the parser's raw message: 1e309 and a 401-digit integer.
TEST(JsonInput, NumberBeyondADoubleIsRefusedAtItsPath) {
  for (const std::string& number : {std::string("1e309"), std::string(401, '9')}) {
    const InputProblem p =
        refusal(R"({"thigh": {"masses": [{"position": 0.2, "mass": )" + number + "}]}}");
    EXPECT_EQ(p.path, "thigh.masses[0].mass");
    EXPECT_NE(p.reason.find("beyond a double"), std::string::npos);
  }
  const InputProblem in_array = refusal("[1, 2, -1e400]");
  EXPECT_EQ(in_array.path, "[2]");
}

// Once reported as a negative number ("max_events: ... got -1"): a whole
// number past 2^63 - 1, which the JSON holds unsigned.
TEST(Regression, WholeNumberPastTwoToTheSixtyThreeIsReportedAsWritten) {
  const Json j = parse_json_text(
      R"({"max_events": 18446744073709551615, "max_steps": 9223372036854775808,
          "sample": 9223372036854775807})",
      "doc.json");
  Diagnostics diag;
  ObjectReader r(j, "scenario", diag);
  EXPECT_EQ(r.int_number("max_events", 100), 100);
  EXPECT_EQ(r.integer("max_steps", 7), 7);
  EXPECT_EQ(r.count("sample", 0), std::size_t{9223372036854775807});
  r.finish();
  ASSERT_EQ(diag.problems().size(), 2u);
  EXPECT_EQ(diag.problems()[0].path, "scenario.max_events");
  EXPECT_NE(diag.problems()[0].reason.find("got 18446744073709551615"), std::string::npos)
      << diag.problems()[0].reason;
  EXPECT_EQ(diag.problems()[1].path, "scenario.max_steps");
  EXPECT_NE(diag.problems()[1].reason.find("got 9223372036854775808"), std::string::npos)
      << diag.problems()[1].reason;
}

TEST(JsonInput, SyntaxErrorsNameTheDocument) {
  const InputProblem p = refusal(R"({"a": )");
  EXPECT_EQ(p.path, "");
  EXPECT_NE(p.reason.find("not valid JSON"), std::string::npos);
}

// Once read forever: `limbmatch coeffs /dev/zero`.
TEST(JsonInput, DeviceFileIsRefusedWithoutReadingIt) {
  try {
    load_json_file("/dev/zero");
    ADD_FAILURE() << "/dev/zero was read";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_NE(e.problems()[0].reason.find("not a regular file"), std::string::npos);
  }
}

TEST(JsonInput, FileLargerThanTheLimitIsRefusedBeforeReading) {
  const std::string path = test::write_temp("large.json", "");
  // A sparse file: its size is past the limit, no disk is used.
  std::filesystem::resize_file(path, kMaxJsonBytes + 1);
  try {
    load_json_file(path);
    ADD_FAILURE() << "a file past the limit was read";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_NE(e.problems()[0].reason.find("more than the"), std::string::npos);
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace limbmatch
