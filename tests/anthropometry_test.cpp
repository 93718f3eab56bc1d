#include "limbmatch/model/anthropometry.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "limbmatch/model/coefficients.hpp"
#include "limbmatch/io/json_input.hpp"
#include "limbmatch/io/limb_json.hpp"

namespace limbmatch {
namespace {

TEST(Anthropometry, WinterSegmentsFromTheTable) {
  const AnthropometricTable& t = *find_anthropometric_table("winter2009");
  const Limb leg = anthropometric_limb(t, {"winter2009", 80.0, 0.44, 0.43, false});
  ASSERT_EQ(leg.thigh.segments.size(), 1u);
  EXPECT_NEAR(leg.thigh.segments[0].mass, 8.0, 1e-12);
  EXPECT_NEAR(leg.thigh.segments[0].com, 0.433 * 0.44, 1e-12);
  EXPECT_NEAR(leg.shank.segments[0].mass, 0.0465 * 80.0, 1e-12);
  EXPECT_TRUE(leg.shank.masses.empty());
}

// Winter's Table 4.1 also prints the radius of gyration about the proximal
// end (thigh 0.540, leg 0.528); the parallel-axis theorem applied to the
// centre-of-mass radius and position must reproduce it to the table's 3 digits.
TEST(Anthropometry, WinterProximalGyrationFollowsFromTheParallelAxisTheorem) {
  const AnthropometricTable& t = *find_anthropometric_table("winter2009");
  const double L = 0.5, m = 70.0;
  const Limb leg = anthropometric_limb(t, {"winter2009", m, L, L, false});
  const double thigh_rog = std::sqrt(moments(leg.thigh).second / (t.thigh.mass * m)) / L;
  const double shank_rog = std::sqrt(moments(leg.shank).second / (t.shank.mass * m)) / L;
  EXPECT_NEAR(thigh_rog, 0.540, 5e-4);
  EXPECT_NEAR(shank_rog, 0.528, 5e-4);
}

TEST(Anthropometry, FootAddsItsMassAtTheAnkle) {
  const AnthropometricTable& t = *find_anthropometric_table("deleva1996_male");
  const Limb leg = anthropometric_limb(t, {"deleva1996_male", 75.0, 0.42, 0.43, true});
  ASSERT_EQ(leg.shank.masses.size(), 1u);
  EXPECT_NEAR(leg.shank.masses[0].mass, 0.0137 * 75.0, 1e-12);
  EXPECT_DOUBLE_EQ(leg.shank.masses[0].position, 0.43);
  EXPECT_NEAR(coefficients(leg).k, (0.1416 + 0.0433 + 0.0137) * 75.0, 1e-12);
}

TEST(Anthropometry, ReferenceFromJsonWithHeightOrMeanLengths) {
  Diagnostics diag;
  const Limb a = parse_reference(
      Json::parse(R"({"anthropometry": {"table": "winter2009", "body_mass": 75, "height": 1.8}})"),
      "reference", diag);
  EXPECT_TRUE(diag.empty());
  EXPECT_NEAR(a.thigh.length, 0.245 * 1.8, 1e-12);
  EXPECT_NEAR(a.shank.length, 0.246 * 1.8, 1e-12);
  const Limb b = parse_reference(
      Json::parse(R"({"anthropometry": {"table": "deleva1996_female", "body_mass": 60}})"),
      "reference", diag);
  EXPECT_TRUE(diag.empty());
  EXPECT_NEAR(b.thigh.length, 0.3685, 1e-12);
}

TEST(Anthropometry, BadPresetsNameTheirFields) {
  Diagnostics diag;
  parse_reference(Json::parse(R"({"anthropometry": {"table": "nope", "body_mass": -3, "colour": 1}})"),
                  "reference", diag);
  std::string all;
  for (const auto& p : diag.problems()) all += p.path + ": " + p.reason + "\n";
  EXPECT_NE(all.find("reference.anthropometry.table: must be one of"), std::string::npos) << all;
  EXPECT_NE(all.find("reference.anthropometry.body_mass: must be a body mass"), std::string::npos) << all;
  EXPECT_NE(all.find("reference.anthropometry.colour: unknown field"), std::string::npos) << all;
  Diagnostics d2;
  parse_reference(Json::parse(R"({"anthropometry": {"table": "winter2009", "body_mass": 70}})"),
                  "reference", d2);
  ASSERT_FALSE(d2.empty());
  EXPECT_EQ(d2.problems()[0].path, "reference.anthropometry.thigh_length");
}

}  // namespace
}  // namespace limbmatch
