#include "limbmatch/model/anthropometry.hpp"

#include <cmath>

#include <Eigen/Dense>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <gtest/gtest.h>

#include "limbmatch/model/coefficients.hpp"
#include "limbmatch/io/json_input.hpp"
#include "limbmatch/core/format.hpp"
#include "limbmatch/io/job.hpp"
#include "limbmatch/io/limb_json.hpp"
#include "test_support.hpp"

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

// The residual limb computed independently of the library: the quadratic
// profile from an Eigen LU solve of the moment equations (not the closed-form
// Hilbert inverse), and its moments by Gauss-Kronrod quadrature.
struct IndependentPart {
  double mass, com, inertia_com;
};
IndependentPart independent_part(const SegmentFractions& f, double mass, double length,
                                 double to) {
  Eigen::Matrix3d h;
  Eigen::Vector3d mu(1.0, f.com, f.com * f.com + f.gyration * f.gyration);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) h(i, j) = 1.0 / (i + j + 1);
  const Eigen::Vector3d c = h.partialPivLu().solve(mu);
  using boost::math::quadrature::gauss_kronrod;
  const auto integral = [&](int k) {
    return gauss_kronrod<double, 15>::integrate(
        [&](double xi) { return std::pow(xi, k) * (c[0] + c[1] * xi + c[2] * xi * xi); }, 0.0, to);
  };
  const double m0 = integral(0), m1 = integral(1), m2 = integral(2);
  const double com = m1 / m0;
  return {mass * m0, com * length, mass * length * length * (m2 - m0 * com * com)};
}

TEST(Anthropometry, DensityProfileReproducesEachTablesThreeNumbers) {
  for (const AnthropometricTable& t : anthropometric_tables())
    for (const SegmentFractions* f : {&t.thigh, &t.shank}) {
      const DensityProfile p = density_profile(*f);
      const Segment whole = segment_part(p, 10.0, 0.5, 0.0, 1.0);
      EXPECT_NEAR(whole.mass, 10.0, 1e-12) << t.name;
      EXPECT_NEAR(whole.com, f->com * 0.5, 1e-12) << t.name;
      EXPECT_NEAR(whole.inertia_com, 10.0 * std::pow(f->gyration * 0.5, 2), 1e-12) << t.name;
    }
  // de Leva's female thigh (centre at 0.36, gyration 0.369) needs mass at
  // both ends: its quadratic profile dips below zero mid-thigh.
  EXPECT_TRUE(density_profile(find_anthropometric_table("winter2009")->thigh).non_negative());
  EXPECT_TRUE(density_profile(find_anthropometric_table("deleva1996_male")->thigh).non_negative());
  EXPECT_FALSE(
      density_profile(find_anthropometric_table("deleva1996_female")->thigh).non_negative());
}

TEST(Anthropometry, ResidualThighEqualsAnIndependentIntegrationOfTheTable) {
  // The patient of a transfemoral fitting: 78 kg, 1.82 m, residual limb
  // ending 35 % down the thigh.
  for (const char* name : {"winter2009", "deleva1996_male"}) {
    const AnthropometricTable& t = *find_anthropometric_table(name);
    const double L = t.thigh_per_height > 0 ? t.thigh_per_height * 1.82 : t.mean_thigh_length;
    const AnthropometrySpec spec{name, 78.0, L, 0.44, true};
    const Amputation a = amputation_at(t, spec, 0.35);
    const IndependentPart ref = independent_part(t.thigh, t.thigh.mass * 78.0, L, 0.35);
    EXPECT_NEAR(a.length, 0.35 * L, 1e-15);
    EXPECT_NEAR(a.residual_limb.mass, ref.mass, 1e-12 * ref.mass) << name;
    EXPECT_NEAR(a.residual_limb.com, ref.com, 1e-12) << name;
    EXPECT_NEAR(a.residual_limb.inertia_com, ref.inertia_com, 1e-12 * ref.inertia_com) << name;
    // More than its share of the length: the thigh is heavier near the hip.
    EXPECT_GT(a.residual_limb.mass, 0.35 * t.thigh.mass * 78.0) << name;
    EXPECT_NE(a.model.find(t.source), std::string::npos);
    // The residual part and the rest add up to the whole thigh's moments.
    const DensityProfile p = density_profile(t.thigh);
    const Segment rest = segment_part(p, t.thigh.mass * 78.0, L, 0.35, 1.0);
    const LinkMoments whole = moments(anthropometric_limb(t, spec).thigh);
    const LinkMoments sum = moments(Link{L, {}, {a.residual_limb, rest}});
    EXPECT_NEAR(sum.mass, whole.mass, 1e-12 * whole.mass);
    EXPECT_NEAR(sum.first, whole.first, 1e-12 * whole.first);
    EXPECT_NEAR(sum.second, whole.second, 1e-12 * whole.second);
  }
}

constexpr const char* kAmputeeJob = R"({
  "limbmatch": 1,
  "reference": {"anthropometry": {"table": "winter2009", "body_mass": 78, "height": 1.82,
                                  "amputation": AMPUTATION}},
  "design": {
    "thigh": {"fixed": {"masses": [{"mass": 1.2, "position": 0.1}]},
              "free": [{"name": "m1a", "mass": [0, 6], "position": [POSITION, 0.4459]},
                       {"name": "m1b", "mass": [0, 6], "offset": [0, 0.4459]}]},
    "shank": {"free": [{"name": "m2a", "mass": [0, 4], "position": [0, 0.44772]},
                       {"name": "m2b", "mass": [0, 4], "offset": [0, 0.44772]}]}
  },
  "match": {"level": "similar", "lambda": [0.3, 1]},
  "search": {"position_step": 0.02}
})";

Job amputee_job(const std::string& amputation, const std::string& position = "0") {
  std::string text = kAmputeeJob;
  text.replace(text.find("AMPUTATION"), 10, amputation);
  text.replace(text.find("POSITION"), 8, position);
  return parse_job(parse_json_text(text, "amputee.json"), "amputee.json");
}

TEST(Anthropometry, AmputationGivesTheDesignItsResidualLimbAndKeepsFreeMassesBelowIt) {
  const Job job = amputee_job(R"({"level": 0.35})");
  const AnthropometricTable& t = *find_anthropometric_table("winter2009");
  const double L = 0.245 * 1.82;
  const DesignLink& thigh = job.search.space.thigh;
  ASSERT_EQ(thigh.fixed.segments.size(), 1u);
  ASSERT_EQ(thigh.segment_roles.size(), 1u);
  EXPECT_EQ(thigh.segment_roles[0], PartRole::residual_limb);
  const IndependentPart ref = independent_part(t.thigh, t.thigh.mass * 78.0, L, 0.35);
  EXPECT_NEAR(thigh.fixed.segments[0].mass, ref.mass, 1e-12);
  EXPECT_NEAR(residual_limb_mass(thigh), ref.mass, 1e-12);
  // The socket stays a prosthesis part; m1a now starts at the cut.
  ASSERT_EQ(thigh.fixed.masses.size(), 1u);
  EXPECT_DOUBLE_EQ(thigh.free[0].position.lo, 0.35 * L);
  EXPECT_DOUBLE_EQ(thigh.free[1].position.lo, 0.0);  // measured from m1a
  // The reference is the healthy leg, untouched.
  EXPECT_NEAR(total_mass(job.search.reference), (0.1 + 0.0465 + 0.0145) * 78.0, 1e-12);
  bool noted = false;
  for (const auto& n : job.search.notes) noted = noted || n.find("residual limb") != std::string::npos;
  EXPECT_TRUE(noted);
  // A length in metres is the same cut; opting out keeps the range.
  const Job by_length = amputee_job("{\"length\": " + format_number(0.35 * L) + "}");
  EXPECT_NEAR(by_length.search.space.thigh.fixed.segments[0].mass, ref.mass, 1e-12);
  const Job free = amputee_job(R"({"level": 0.35, "confine_free_masses": false})");
  EXPECT_DOUBLE_EQ(free.search.space.thigh.free[0].position.lo, 0.0);
}

TEST(Anthropometry, BadAmputationsAreRefusedAtTheirPath) {
  using test::one_problem;
  using test::refused;
  const std::string at = "reference.anthropometry.amputation";
  EXPECT_TRUE(one_problem(refused([] { amputee_job(R"({"level": 1.2})"); }, "amputee.json"),
                          at + ".level", "in (0, 1)"));
  EXPECT_TRUE(one_problem(refused([] { amputee_job(R"({"length": 0.9})"); }, "amputee.json"),
                          at + ".length", "inside the thigh"));
  EXPECT_TRUE(one_problem(
      refused([] { amputee_job(R"({"level": 0.3, "length": 0.1})"); }, "amputee.json"), at,
      "exactly one"));
  EXPECT_TRUE(one_problem(refused([] { amputee_job(R"({"level": 0.3, "side": 1})"); }, "amputee.json"),
                          at + ".side", ""));
  // A free mass whose whole range lies in the residual limb.
  std::string text = kAmputeeJob;
  text.replace(text.find("AMPUTATION"), 10, R"({"level": 0.5})");
  text.replace(text.find("POSITION"), 8, "0");
  text.replace(text.find("0.4459]},"), 6, "0.1");
  EXPECT_TRUE(one_problem(
      refused([&] { parse_job(parse_json_text(text, "amputee.json"), "amputee.json"); },
              "amputee.json"),
      "design.thigh.free[0].position", "lies within the residual limb"));
  // A table whose profile cannot be cut (its mean lengths: no height).
  EXPECT_THROW(amputation_at(*find_anthropometric_table("deleva1996_female"),
                             {"deleva1996_female", 60.0, 0.3685, 0.4323, true}, 0.35),
               std::invalid_argument);
  Diagnostics diag;
  parse_reference(Json::parse(R"({"anthropometry": {"table": "deleva1996_female",
      "body_mass": 60, "amputation": {"level": 0.35}}})"), "reference", diag);
  EXPECT_TRUE(one_problem(diag.problems(), at, "negative along the thigh"));
}

}  // namespace
}  // namespace limbmatch
