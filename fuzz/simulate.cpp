// The simulator driven by fuzzed numbers: the bytes decode into a limb
// (lengths, point masses, segments) and a scenario (initial state and rates,
// gravity, surfaces, tolerances, stepper, stops, torques), each number within
// a generous range or, now and then, an extreme value (0, -0, 1e-300, 1e300,
// inf, NaN). What the library's validation accepts is simulated on the path
// the input picks, with a modest step budget so that every input is bounded;
// the result must keep its promises (steps within the budget, samples in
// time order on the interval, finite numbers unless the integrator failed).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <vector>

#include "fuzz_support.hpp"
#include "limbmatch/io/limb_json.hpp"
#include "limbmatch/io/scenario_json.hpp"
#include "limbmatch/model/validate.hpp"
#include "limbmatch/sim/simulate.hpp"
#include "limbmatch/sim/validate.hpp"

using namespace limbmatch;

namespace {

constexpr int kMaxSteps = 2000;  // step budget of every run
constexpr double kPi = 3.14159265358979323846;

// Reads the input front to back (fuzz/make_simulate_seeds.py writes it): a
// number is two bytes, big-endian, 0..65519 spread over [lo, hi] and the top
// 16 codes extreme values; a count or a flag is one byte. An exhausted input
// gives the fallbacks, which are paper 2's Sys H swing against a wall
// (problems/sys_h_swing.json): the empty input simulates that.
class Decoder {
 public:
  Decoder(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  double number(double lo, double hi, double fallback) {
    if (size_ - pos_ < 2) return fallback;
    const unsigned v = (unsigned{data_[pos_]} << 8) | data_[pos_ + 1];
    pos_ += 2;
    if (v >= kCodes) return extreme(v - kCodes);
    return lo + (hi - lo) * (v / double(kCodes - 1));
  }
  // 10^number(lo, hi), extremes as they are.
  double magnitude(double lo, double hi, double fallback) {
    const std::size_t before = pos_;
    const double e = number(lo, hi, std::log10(fallback));
    if (pos_ == before) return fallback;
    const unsigned v = (unsigned{data_[before]} << 8) | data_[before + 1];
    return v >= kCodes ? e : std::pow(10.0, e);
  }
  // 0..max.
  int count(int max, int fallback) {
    if (pos_ >= size_) return fallback;
    return data_[pos_++] % (max + 1);
  }
  bool flag(bool fallback) { return count(1, fallback ? 1 : 0) == 1; }

 private:
  static constexpr unsigned kCodes = 65520;
  static double extreme(unsigned i) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    constexpr double values[16] = {0.0,     -0.0,   1e-300, -1e-300, 1e300, -1e300,
                                   inf,     -inf,   std::numeric_limits<double>::quiet_NaN(),
                                   4.9e-324, 1e-12, -1e-12, 1e12,    -1e12, 1.0, -1.0};
    return values[i];
  }
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

struct LinkDefaults {
  double length;
  double mass[3], position[3];
};

// Positions as fractions of the link's length, a little past either end.
Link link(Decoder& in, const LinkDefaults& d) {
  Link l;
  l.length = in.number(0.0, 2.0, d.length);
  const int masses = in.count(3, 2);
  for (int i = 0; i < masses; ++i) {
    const double mass = in.number(-1.0, 100.0, d.mass[i]);
    const double at = in.number(-0.05, 1.05, d.position[i] / d.length);
    l.masses.push_back({mass, at * l.length});
  }
  const int segments = in.count(2, 0);
  for (int i = 0; i < segments; ++i) {
    const double mass = in.number(-1.0, 100.0, 1.0);
    const double at = in.number(-0.05, 1.05, 0.5);
    l.segments.push_back({mass, at * l.length, in.number(-0.1, 5.0, 0.01)});
  }
  return l;
}

Surface surface(Decoder& in) {
  const int kind = in.count(2, 0);
  Surface s;
  if (kind == 0) {
    s = make_wall(in.number(-3.0, 3.0, 0.3));
  } else if (kind == 1) {
    s = make_ground(in.number(-4.0, 0.5, -0.9));
  } else {
    s.kind = SurfaceKind::half_plane;
    const double x = in.number(-3.0, 3.0, 0.3);
    s.point = Vec2(x, in.number(-3.0, 3.0, -0.8));
    const double angle = in.number(-kPi, kPi, 2.5);
    s.normal = Vec2(std::cos(angle), std::sin(angle));
  }
  s.restitution = in.number(-0.1, 1.1, 0.0);
  s.knee = in.flag(false) ? KneeImpact::impulse : KneeImpact::rigid;
  return s;
}

Scenario scenario(Decoder& in) {
  Scenario sc;
  sc.initial.hip = in.number(-kPi, kPi, -0.349066);
  sc.initial.knee = in.number(-0.5, kPi, 0.698132);
  sc.initial.hip_rate = in.number(-50.0, 50.0, 0.5);
  sc.initial.knee_rate = in.number(-50.0, 50.0, 0.0);
  sc.duration = in.number(-0.1, 3.0, 2.0);
  sc.sample_interval = in.number(1e-3, 0.5, 0.01);
  sc.gravity = in.number(-1.0, 30.0, 9.81);
  sc.knee_lock = in.flag(true);
  const int surfaces = in.count(3, 1);
  for (int i = 0; i < surfaces; ++i) sc.surfaces.push_back(surface(in));
  sc.tolerance.relative = in.magnitude(-16.0, 0.1, 1e-10);
  sc.tolerance.absolute = in.magnitude(-16.0, 0.1, 1e-10);
  sc.stepper = static_cast<StepperKind>(in.count(2, 0));
  sc.stop.first_contact = in.flag(false);
  sc.stop.after_events = in.count(11, 1) - 1;
  sc.max_events = in.count(200, 100);
  sc.max_step = in.magnitude(-4.0, 0.0, 0.05);
  sc.max_steps = in.count(255, 255) * (kMaxSteps / 255) - 1;
  const int knots = in.count(4, 0);
  double t = in.number(-1.0, 1.0, 0.0);
  for (int i = 0; i < knots; ++i) {
    const double hip = in.number(-300.0, 300.0, 0.0);
    sc.torques.push_back({t, hip, in.number(-300.0, 300.0, 0.0)});
    t += in.number(-0.1, 1.0, 0.1);
  }
  return sc;
}

bool finite(const SwingState& s) {
  return std::isfinite(s.theta1) && std::isfinite(s.phi) && std::isfinite(s.theta1_rate) &&
         std::isfinite(s.phi_rate);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Decoder in(data, size);
  Limb limb;
  limb.thigh = link(in, {0.6, {4.0, 3.5, 1.0}, {0.2, 0.4, 0.5}});
  limb.shank = link(in, {0.5, {2.0, 1.5, 1.0}, {0.1, 0.3, 0.25}});
  const Scenario sc = scenario(in);
  const DynamicsPath path = in.flag(true) ? DynamicsPath::bodies : DynamicsPath::coefficients;
  // LIMBMATCH_FUZZ_DUMP=1 prints each input as a `limbmatch simulate` file
  // (a finding's limb and scenario, for its regression test).
  static const bool dump = std::getenv("LIMBMATCH_FUZZ_DUMP") != nullptr;
  if (dump)
    std::cerr << Json{{"limb", limb_to_json(limb)},
                      {"scenario", scenario_to_json(sc)},
                      {"path", to_string(path)}}.dump()
              << '\n';
  if (!validate(limb).empty() || !validate(sc).empty()) return 0;
  fuzz::check(sc.max_steps <= kMaxSteps, "the step budget is not modest");

  SimResult r;
  try {
    r = simulate(limb, sc, path);
  } catch (const InputError& e) {
    fuzz::fail("simulate refuses a limb and scenario that validate() accepts:", e.what());
  } catch (const std::exception& e) {
    fuzz::fail("an exception other than InputError escaped:", e.what());
  }

  fuzz::check(r.steps <= sc.max_steps, "more steps than the budget");
  fuzz::check(r.end_time <= sc.duration, "the run ends past its duration");
  fuzz::check(static_cast<int>(r.events.size()) <= sc.max_events, "more events than max_events");
  if (r.status == SimStatus::invalid_initial_state) return 0;
  fuzz::check(!r.samples.empty(), "no sample, not even the initial state");
  const bool failed = r.status == SimStatus::step_failure;
  double previous = -1.0;
  for (const Sample& s : r.samples) {
    fuzz::check(s.t > previous && s.t >= 0.0 && s.t <= sc.duration, "a sample out of order");
    previous = s.t;
    if (!failed) fuzz::check(finite(s.state), "a non-finite sample without a step failure");
  }
  for (const Event& e : r.events)
    fuzz::check(e.t >= 0.0 && e.t <= r.end_time, "an event outside the run");
  if (!failed) fuzz::check(finite(r.final_state), "a non-finite final state without a step failure");
  return 0;
}
