#include "limbmatch/sim/simulate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <optional>
#include <type_traits>

#include <boost/numeric/odeint/stepper/bulirsch_stoer_dense_out.hpp>
#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/dense_output_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>

#include "limbmatch/core/format.hpp"
#include "limbmatch/model/validate.hpp"
#include "limbmatch/sim/validate.hpp"
#include "dop853.hpp"
#include "event_location.hpp"
#include "limbmatch/sim/impact.hpp"
#include "stop_rules.hpp"
#include "swing_dynamics.hpp"

namespace limbmatch {

namespace odeint = boost::numeric::odeint;

std::string_view to_string(DynamicsPath path) {
  return path == DynamicsPath::coefficients ? "coefficients" : "bodies";
}

std::string_view to_string(EventKind kind) {
  switch (kind) {
    case EventKind::knee_lock: return "knee_lock";
    case EventKind::knee_unlock: return "knee_unlock";
    case EventKind::contact: return "contact";
  }
  return "?";
}

std::string_view to_string(SimStatus status) {
  switch (status) {
    case SimStatus::completed: return "completed";
    case SimStatus::first_contact: return "first_contact";
    case SimStatus::event_count: return "event_count";
    case SimStatus::event_cap: return "event_cap";
    case SimStatus::resting_contact: return "resting_contact";
    case SimStatus::step_failure: return "step_failure";
    case SimStatus::step_budget: return "step_budget";
    case SimStatus::invalid_initial_state: return "invalid_initial_state";
    case SimStatus::cancelled: return "cancelled";
  }
  return "?";
}

SwingSystem swing_system(const Limb& limb, double gravity, DynamicsPath path) {
  return {path, swing_model(limb, gravity), body_model(limb, gravity)};
}

SwingState initial_state(const InitialState& init) {
  return {init.hip, init.hip - init.knee, init.hip_rate, init.hip_rate - init.knee_rate};
}

// The driver's parts: the dynamics dispatch and right-hand side
// (swing_dynamics.hpp), event location and the stop rules.
using namespace detail;

struct SimBuffers {
  using Dop853Stepper = Dop853<4, Rhs>;
  using Dopri = odeint::runge_kutta_dopri5<State>;
  using Controlled = odeint::controlled_runge_kutta<Dopri>;
  using DenseDopri = odeint::dense_output_runge_kutta<Controlled>;
  using DenseBS = odeint::bulirsch_stoer_dense_out<State>;

  std::optional<Dop853Stepper> dop853;
  std::optional<DenseDopri> dopri;
  std::optional<DenseBS> bs;
  Tolerance bs_tolerance;
  double bs_max_step = 0.0;
  std::vector<double> g0;  // guard values at the start of the current step
  std::vector<double> gd0; // and their rates
  std::vector<double> g1, gd1;  // the same at the end of the step
};

SimWorkspace::SimWorkspace() : buffers(std::make_unique<SimBuffers>()) {}
SimWorkspace::~SimWorkspace() = default;
SimWorkspace::SimWorkspace(SimWorkspace&&) noexcept = default;
SimWorkspace& SimWorkspace::operator=(SimWorkspace&&) noexcept = default;

namespace {

template <class Dense>
class Driver {
 public:
  Driver(const SwingSystem& sys, const Scenario& sc, SimBuffers& buf, SimResult& res,
         Dense& stepper, const Cancellation* cancel)
      : sys_(sys), sc_(sc), buf_(buf), res_(res), stepper_(stepper), cancel_(cancel) {}

  void run();

 private:
  // Guard 0 is the knee (lock while free, unlock while locked), guard 1 + i
  // surface i.
  GuardValue guard(int i, const State& x, double t) const {
    if (i == 0) {
      if (locked_) return {-unlock_acc(sys_, x[0], x[2], torques_of(sc_, t)), 0.0};
      return {x[0] - x[1], x[2] - x[3]};
    }
    // Foot position and velocity from one sine-cosine of both angles (this
    // runs at every step end and every root-finding iteration).
    const Surface& s = sc_.surfaces[static_cast<std::size_t>(i - 1)];
    const double l1 = sys_.coefficient_model.l1, l2 = sys_.coefficient_model.l2;
    const LinkTrig tr = link_trig(q_of(x));
    const Vec2 p = foot_position(sys_.coefficient_model, tr);
    const Vec2 v(l1 * x[2] * tr.c1 + l2 * x[3] * tr.c2, l1 * x[2] * tr.s1 + l2 * x[3] * tr.s2);
    return {surface_gap(s, p), s.normal.dot(v)};
  }
  // The first trial step of a start or a restart after an event: DOP853
  // chooses its own from the new state (the dynamics change at an event, so
  // the last step's size is a poor guess); Odeint's steppers take dt.
  static double first_step(double dt) {
    return std::is_same_v<Dense, SimBuffers::Dop853Stepper> ? 0.0 : dt;
  }
  bool guard_active(int i) const { return i > 0 || sc_.knee_lock; }
  int guard_count() const { return 1 + static_cast<int>(sc_.surfaces.size()); }

  GuardValue guard_at(int i, double t) {
    State x;
    stepper_.calc_state(t, x);
    return guard(i, x, t);
  }

  Vec2 accelerations(const State& x, double t) const {
    const JointTorques tau = torques_of(sc_, t);
    if (locked_) {
      const double a = locked_acc(sys_, x[0], x[2], tau);
      return {a, a};
    }
    return free_acc(sys_, q_of(x), qd_of(x), tau);
  }

  double energy(const State& x) const { return energy_of(sys_, q_of(x), qd_of(x)); }

  // Every quantity of a sample from one sine-cosine of both angles.
  void push_sample(double t, const State& x) {
    Sample s;
    s.t = t;
    s.state = swing_state(x);
    const LinkTrig tr = link_trig(q_of(x));
    const Vec2 qd = qd_of(x);
    // A locked knee's acceleration needs no trigonometry of both links.
    const Vec2 qdd = locked_ ? accelerations(x, t) : free_acc(sys_, tr, qd, torques_of(sc_, t));
    s.theta1_acc = qdd[0];
    s.phi_acc = qdd[1];
    s.forces = forces_of(sys_, tr, qd, qdd);
    s.energy = energy_of(sys_, tr, qd);
    s.foot = foot_position(sys_.coefficient_model, tr);
    s.locked = locked_;
    res_.samples.push_back(s);
  }

  void emit_samples(double t_limit) {
    while (next_sample_ <= last_sample_) {
      const double ts = std::min(static_cast<double>(next_sample_) * sc_.sample_interval,
                                 sc_.duration);
      if (ts > t_limit) break;
      State xs;
      stepper_.calc_state(ts, xs);
      push_sample(ts, xs);
      ++next_sample_;
    }
  }

  // Assigned into the result's existing buffer: a reused result does not
  // allocate for the common messages.
  void stop(SimStatus status, std::string_view message) {
    stopped_ = true;
    res_.status = status;
    res_.message.assign(message);
  }

  void record(EventKind kind, int surface, const State& before, bool locked_before,
              double e_before) {
    Event ev;
    ev.kind = kind;
    ev.t = t_;
    ev.surface = surface;
    ev.before = swing_state(before);
    ev.after = swing_state(x_);
    ev.locked_before = locked_before;
    ev.locked_after = locked_;
    ev.energy_before = e_before;
    ev.energy_after = energy(x_);
    res_.events.push_back(ev);
  }

  // After the events of one instant: the stop conditions and the cap.
  void check_stops(bool contact_happened) {
    if (stopped_) return;
    if (auto d = stop_after_events(sc_, res_.events.size(), contact_happened, t_))
      stop(d->status, d->message);
  }

  void apply_lock() {
    const State before = x_;
    const double e0 = energy(x_);
    x_[1] = x_[0];  // the mass matrix of the straight leg
    const double omega = knee_lock_rate(mass_of(sys_, q_of(x_)), qd_of(before));
    x_[2] = omega;
    x_[3] = omega;
    locked_ = true;
    record(EventKind::knee_lock, -1, before, false, e0);
  }

  void apply_unlock() {
    const State before = x_;
    locked_ = false;
    released_at_ = t_;
    record(EventKind::knee_unlock, -1, before, true, energy(x_));
  }

  void apply_contact(int surface) {
    const Surface& s = sc_.surfaces[static_cast<std::size_t>(surface)];
    const State before = x_;
    const bool locked_before = locked_;
    const double e0 = energy(x_);
    const Vec2 q = q_of(x_);
    const Vec2 jn = foot_jacobian(sys_.coefficient_model, q).transpose() * s.normal;
    const FootImpact impact =
        foot_impact(mass_of(sys_, q), jn, qd_of(x_), s.restitution, locked_, s.knee);
    x_[2] = impact.qd[0];
    x_[3] = impact.qd[1];
    locked_ = impact.locked;
    const bool unlocked = impact.unlocked;
    record(EventKind::contact, surface, before, locked_before, e0);
    if (unlocked) record(EventKind::knee_unlock, -1, x_, true, energy(x_));
  }

  // Acceleration of the gap of surface s along the current mode's motion.
  double gap_acceleration(const Surface& s) const {
    const Vec2 q = q_of(x_), qd = qd_of(x_);
    const Vec2 qdd = accelerations(x_, t_);
    const double l1 = sys_.coefficient_model.l1, l2 = sys_.coefficient_model.l2;
    const Vec2 a = l1 * (qdd[0] * across(q[0]) - qd[0] * qd[0] * along(q[0])) +
                   l2 * (qdd[1] * across(q[1]) - qd[1] * qd[1] * along(q[1]));
    return s.normal.dot(a);
  }

  // Applies every event due at the current instant (coinciding events, the
  // lock-and-release of a knee the stop cannot hold), until none is due.
  void settle() {
    while (!stopped_) {
      bool contact = false, acted = false;
      if (sc_.knee_lock) {
        if (!locked_) {
          const double kappa = x_[0] - x_[1], rate = x_[2] - x_[3];
          auto flexing = [&] {
            const Vec2 a = accelerations(x_, t_);
            return a[0] - a[1] > 0.0;
          };
          // Closing, or at rest at full extension with the free knee pushed
          // into hyperextension: the stop engages.
          if (kappa <= kAtZero &&
              (rate < -kApproach ||
               (released_at_ != t_ && rate <= kApproach && !flexing()))) {
            apply_lock();
            acted = true;
          }
        } else if (unlock_acc(sys_, x_[0], x_[2], torques_of(sc_, t_)) > 0.0) {
          apply_unlock();
          acted = true;
        }
      }
      if (!acted) {
        for (int i = 1; i < guard_count(); ++i) {
          const GuardValue gv = guard(i, x_, t_);
          if (gv.g <= kAtZero && gv.gd < -kApproach) {
            apply_contact(i - 1);
            acted = contact = true;
            break;
          }
        }
      }
      if (!acted) {
        for (int i = 1; i < guard_count(); ++i) {
          const GuardValue gv = guard(i, x_, t_);
          const Surface& s = sc_.surfaces[static_cast<std::size_t>(i - 1)];
          if (gv.g <= kAtZero && std::abs(gv.gd) <= kApproach && gap_acceleration(s) < 0.0)
            stop(SimStatus::resting_contact,
                 "the foot rests pressed against surface " + std::to_string(i - 1) +
                     " at t = " + std::to_string(t_) +
                     " s (sliding contact is not modelled)");
        }
        return;
      }
      check_stops(contact);
    }
  }

  // The earliest time in (t0, t1] at which guard i strikes, or nothing.
  std::optional<double> crossing(int i, double t0, double t1, const GuardValue& v0,
                                 const GuardValue& v1) {
    auto g = [&](double t) { return guard_at(i, t).g; };
    auto gd = [&](double t) { return guard_at(i, t).gd; };
    if (i == 0 && locked_) return margin_crossing(t0, t1, v0, v1, g);
    return gap_crossing(t0, t1, v0, v1, g, gd);
  }

  void refresh_guards() {
    for (int i = 0; i < guard_count(); ++i) {
      const GuardValue v = guard(i, x_, t_);
      buf_.g0[static_cast<std::size_t>(i)] = v.g;
      buf_.gd0[static_cast<std::size_t>(i)] = v.gd;
    }
  }

  const SwingSystem& sys_;
  const Scenario& sc_;
  SimBuffers& buf_;
  SimResult& res_;
  Dense& stepper_;
  const Cancellation* cancel_;
  State x_{};
  double t_ = 0.0;
  bool locked_ = false;
  bool stopped_ = false;
  // When the unlock rule last released the knee [s]. At that instant only a
  // closing knee locks it again: at kappa = kappa' = 0 the free kappa'' and
  // the unlock rule's are one number computed two ways, and round-off must
  // not turn their two sign tests into a lock-unlock loop.
  double released_at_ = -std::numeric_limits<double>::infinity();
  long next_sample_ = 0;
  long last_sample_ = 0;
};

template <class Dense>
void Driver<Dense>::run() {
  const SwingState s0 = initial_state(sc_.initial);
  x_ = {s0.theta1, s0.phi, s0.theta1_rate, s0.phi_rate};
  t_ = 0.0;
  locked_ = false;
  last_sample_ = static_cast<long>(std::floor(sc_.duration / sc_.sample_interval + 1e-9));
  res_.samples.reserve(static_cast<std::size_t>(last_sample_ + 1));
  res_.events.reserve(static_cast<std::size_t>(sc_.max_events) + 2);
  buf_.g0.resize(static_cast<std::size_t>(guard_count()));
  buf_.gd0.resize(static_cast<std::size_t>(guard_count()));
  buf_.g1.resize(static_cast<std::size_t>(guard_count()));
  buf_.gd1.resize(static_cast<std::size_t>(guard_count()));

  // (A hyperextended start with the lock on, or another gravity than the
  // system's, was refused at entry.)
  for (std::size_t i = 0; i < sc_.surfaces.size() && !stopped_; ++i)
    if (surface_gap(sc_.surfaces[i], foot_position(sys_.coefficient_model, q_of(x_))) < 0.0)
      stop(SimStatus::invalid_initial_state,
           "the foot starts inside surface " + std::to_string(i));
  if (stopped_) {
    res_.final_state = swing_state(x_);
    return;
  }
  push_sample(0.0, x_);
  next_sample_ = 1;
  settle();

  double dt = std::min(sc_.max_step, 1e-3);
  stepper_.initialize(x_, t_, first_step(dt));
  refresh_guards();
  const double T = sc_.duration;
  while (!stopped_) {
    // A step costs microseconds: polling every 16 keeps the stop prompt and
    // the load out of the profile.
    if ((res_.steps & 15) == 0 && cancelled(cancel_)) {
      stop(SimStatus::cancelled, "cancelled at t = " + std::to_string(t_) + " s");
      break;
    }
    const Rhs rhs{&sys_, &sc_, locked_, &res_.rhs_evaluations};
    try {
      stepper_.do_step(rhs);
    } catch (const std::exception& e) {
      stop(SimStatus::step_failure, std::string("integration failed: ") + e.what());
      break;
    }
    ++res_.steps;
    if (res_.steps >= sc_.max_steps) {
      // Checked after the step's events below would be more exact, but the
      // budget is a guard against runs that never end, not a result.
      stop(SimStatus::step_budget, "the step budget of " + std::to_string(sc_.max_steps) +
                                       " steps (max_steps) was spent at t = " +
                                       std::to_string(stepper_.current_time()) + " s");
      break;
    }
    const double t0 = stepper_.previous_time(), t1 = stepper_.current_time();
    const State& x1 = stepper_.current_state();
    if (!std::all_of(x1.begin(), x1.end(), [](double v) { return std::isfinite(v); })) {
      stop(SimStatus::step_failure, "the state became non-finite at t = " + std::to_string(t1));
      break;
    }
    const double t_end = std::min(t1, T);
    State x_end = x1;
    if (t_end < t1) stepper_.calc_state(t_end, x_end);

    double best_t = std::numeric_limits<double>::infinity();
    int best = -1;
    for (int i = 0; i < guard_count(); ++i) {
      if (!guard_active(i)) continue;
      const GuardValue v0{buf_.g0[static_cast<std::size_t>(i)],
                          buf_.gd0[static_cast<std::size_t>(i)]};
      const GuardValue v1 = guard(i, x_end, t_end);
      buf_.g1[static_cast<std::size_t>(i)] = v1.g;
      buf_.gd1[static_cast<std::size_t>(i)] = v1.gd;
      if (const auto tc = crossing(i, t0, t_end, v0, v1); tc && *tc < best_t) {
        best_t = *tc;
        best = i;
      }
    }

    if (best >= 0) {
      emit_samples(best_t);
      stepper_.calc_state(best_t, x_);
      t_ = best_t;
      bool contact = false;
      if (best == 0) {
        if (locked_) apply_unlock(); else apply_lock();
      } else {
        apply_contact(best - 1);
        contact = true;
      }
      check_stops(contact);
      settle();
      if (stopped_) break;
      dt = std::min(sc_.max_step, std::max(stepper_.current_time_step(), 1e-6));
      stepper_.initialize(x_, t_, first_step(dt));
      refresh_guards();
      continue;
    }
    emit_samples(t_end);
    x_ = x_end;
    t_ = t_end;
    if (t1 >= T) {
      stop(SimStatus::completed, "reached the end time");
      break;
    }
    std::swap(buf_.g0, buf_.g1);  // the step's end values start the next step
    std::swap(buf_.gd0, buf_.gd1);
  }
  res_.end_time = t_;
  res_.final_state = swing_state(x_);
  res_.final_locked = locked_;
}

// Refuses a scenario that breaks its rules, or whose gravity is not the one
// the system's models were built with (the scenario's is the truth). A few
// comparisons and no allocation when all is well: this runs on every call.
void check_inputs(const SwingSystem& system, const Scenario& sc) {
  const std::vector<InputProblem> scenario = validate(sc);
  const double gc = system.coefficient_model.gravity, gb = system.body_model.gravity;
  if (scenario.empty() && gc == sc.gravity && gb == sc.gravity) return;
  std::vector<InputProblem> problems;
  append_problems(problems, "scenario", scenario);
  if (gc != gb)
    problems.push_back({"system", "its models were built for different gravities, " +
                                      format_number(gc) + " m/s^2 (coefficients) and " +
                                      format_number(gb) + " m/s^2 (bodies); build it with "
                                      "swing_system()"});
  else if (gc != sc.gravity && std::isfinite(sc.gravity))
    problems.push_back({"scenario.gravity",
                        "is " + format_number(sc.gravity) +
                            " m/s^2, but the swing system was built for " + format_number(gc) +
                            " m/s^2; build it with swing_system(limb, scenario.gravity, path)"});
  throw InputError("simulate", std::move(problems));
}

}  // namespace

void simulate(const SwingSystem& system, const Scenario& sc, SimWorkspace& ws, SimResult& result,
              const Cancellation* cancel) {
  check_inputs(system, sc);
  result.status = SimStatus::completed;
  result.message.clear();
  result.samples.clear();
  result.events.clear();
  result.steps = 0;
  result.rhs_evaluations = 0;
  result.end_time = 0.0;
  result.final_state = {};
  result.final_locked = false;
  SimBuffers& buf = *ws.buffers;
  // Odeint's step test with the dt |dx/dt| term off: |err_i| <= atol + rtol |x_i|.
  const double atol = sc.tolerance.absolute, rtol = sc.tolerance.relative;
  if (sc.stepper == StepperKind::dop853) {
    buf.dop853.emplace(atol, rtol, sc.max_step);
    Driver<SimBuffers::Dop853Stepper>(system, sc, buf, result, *buf.dop853, cancel).run();
  } else if (sc.stepper == StepperKind::dopri5) {
    buf.dopri.emplace(SimBuffers::Controlled(
        SimBuffers::Controlled::error_checker_type(atol, rtol, 1.0, 0.0),
        SimBuffers::Controlled::step_adjuster_type(sc.max_step)));
    Driver<SimBuffers::DenseDopri>(system, sc, buf, result, *buf.dopri, cancel).run();
  } else {
    if (!buf.bs || buf.bs_tolerance.absolute != atol || buf.bs_tolerance.relative != rtol ||
        buf.bs_max_step != sc.max_step) {
      buf.bs.emplace(atol, rtol, 1.0, 0.0, sc.max_step, true);
      buf.bs_tolerance = sc.tolerance;
      buf.bs_max_step = sc.max_step;
    }
    Driver<SimBuffers::DenseBS>(system, sc, buf, result, *buf.bs, cancel).run();
  }
}

SimResult simulate(const Limb& limb, const Scenario& sc, DynamicsPath path,
                   const Cancellation* cancel) {
  std::vector<InputProblem> problems;
  append_problems(problems, "limb", validate_numbers(limb));
  append_problems(problems, "scenario", validate(sc));
  throw_if_any("simulate", problems);
  const SwingSystem system = swing_system(limb, sc.gravity, path);
  SimWorkspace ws;
  SimResult result;
  simulate(system, sc, ws, result, cancel);
  return result;
}

}  // namespace limbmatch
