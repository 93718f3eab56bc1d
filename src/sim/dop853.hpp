// DOP853: the explicit Runge-Kutta method of order 8 of Dormand and Prince
// with the 5th/3rd-order error estimator and the 7th-order dense output of
// Hairer's DOP853 (E. Hairer, S. P. Norsett, G. Wanner, Solving Ordinary
// Differential Equations I, 2nd ed., Springer 1993, sec. II.5 and II.6).
// Odeint offers no 8th-order pair with dense output; at the tolerances a
// verification swing needs (1e-10) this method takes about 2.5x fewer
// right-hand-side evaluations than Dormand-Prince 5(4).
//
// Coefficients are Hairer's (as tabulated in his Fortran code and in
// scipy.integrate's dop853_coefficients); the error norm and the step-size
// rule are those of scipy's DOP853, so a tolerance means the same here and
// there: the RMS over components of err_i / (atol + rtol max(|x_i|, |x_i new|))
// must be below 1.
//
// The interface is that of Odeint's dense-output steppers (initialize,
// do_step, calc_state, ...). The dense output needs three more evaluations of
// the system per step, made on the first calc_state of a step; the stepper
// keeps a copy of the last system passed to do_step for them.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace limbmatch {

namespace dop853_tableau {
  inline constexpr std::array<double, 16> kC = {0, 0.05260015195876773, 0.0789002279381516, 0.1183503419072274, 0.2816496580927726, 0.3333333333333333, 0.25, 0.3076923076923077, 0.6512820512820513, 0.6, 0.8571428571428571, 1.0, 1.0, 0.1, 0.2, 0.7777777777777778};
  inline constexpr std::array<std::array<double, 16>, 16> kA = {{
      {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
      {0.05260015195876773, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
      {0.0197250569845379, 0.0591751709536137, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
      {0.02958758547680685, 0, 0.08876275643042054, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
      {0.2413651341592667, 0, -0.8845494793282861, 0.924834003261792, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
      {0.037037037037037035, 0, 0, 0.17082860872947386, 0.12546768756682242, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
      {0.037109375, 0, 0, 0.17025221101954405, 0.06021653898045596, -0.017578125, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
      {0.03709200011850479, 0, 0, 0.17038392571223998, 0.10726203044637328, -0.015319437748624402, 0.008273789163814023, 0, 0, 0, 0, 0, 0, 0, 0, 0},
      {0.6241109587160757, 0, 0, -3.3608926294469414, -0.868219346841726, 27.59209969944671, 20.154067550477894, -43.48988418106996, 0, 0, 0, 0, 0, 0, 0, 0},
      {0.47766253643826434, 0, 0, -2.4881146199716677, -0.590290826836843, 21.230051448181193, 15.279233632882423, -33.28821096898486, -0.020331201708508627, 0, 0, 0, 0, 0, 0, 0},
      {-0.9371424300859873, 0, 0, 5.186372428844064, 1.0914373489967295, -8.149787010746927, -18.52006565999696, 22.739487099350505, 2.4936055526796523, -3.0467644718982196, 0, 0, 0, 0, 0, 0},
      {2.273310147516538, 0, 0, -10.53449546673725, -2.0008720582248625, -17.9589318631188, 27.94888452941996, -2.8589982771350235, -8.87285693353063, 12.360567175794303, 0.6433927460157636, 0, 0, 0, 0, 0},
      {0.054293734116568765, 0, 0, 0, 0, 4.450312892752409, 1.8915178993145003, -5.801203960010585, 0.3111643669578199, -0.1521609496625161, 0.20136540080403034, 0.04471061572777259, 0, 0, 0, 0},
      {0.056167502283047954, 0, 0, 0, 0, 0, 0.25350021021662483, -0.2462390374708025, -0.12419142326381637, 0.15329179827876568, 0.00820105229563469, 0.007567897660545699, -0.008298, 0, 0, 0},
      {0.03183464816350214, 0, 0, 0, 0, 0.028300909672366776, 0.053541988307438566, -0.05492374857139099, 0, 0, -0.00010834732869724932, 0.0003825710908356584, -0.00034046500868740456, 0.1413124436746325, 0, 0},
      {-0.42889630158379194, 0, 0, 0, 0, -4.697621415361164, 7.683421196062599, 4.06898981839711, 0.3567271874552811, 0, 0, 0, -0.0013990241651590145, 2.9475147891527724, -9.15095847217987, 0},
  }};
  // Error estimators: row 0 the 5th-order one, row 1 the 3rd-order one.
  inline constexpr std::array<std::array<double, 16>, 2> kE = {{
      {0.01312004499419488, 0, 0, 0, 0, -1.2251564463762044, -0.4957589496572502, 1.6643771824549864, -0.35032884874997366, 0.3341791187130175, 0.08192320648511571, -0.022355307863886294, 0, 0, 0, 0},
      {-0.18980075407240762, 0, 0, 0, 0, 4.450312892752409, 1.8915178993145003, -5.801203960010585, -0.4226823213237919, -0.1521609496625161, 0.20136540080403034, 0.02265179219836082, 0, 0, 0, 0},
  }};
  inline constexpr std::array<std::array<double, 16>, 4> kD = {{
      {-8.428938276109013, 0, 0, 0, 0, 0.5667149535193777, -3.0689499459498917, 2.38466765651207, 2.117034582445028, -0.871391583777973, 2.2404374302607883, 0.6315787787694688, -0.08899033645133331, 18.148505520854727, -9.194632392478356, -4.436036387594894},
      {10.427508642579134, 0, 0, 0, 0, 242.28349177525817, 165.20045171727028, -374.5467547226902, -22.113666853125306, 7.733432668472264, -30.674084731089398, -9.332130526430229, 15.697238121770845, -31.139403219565178, -9.35292435884448, 35.81684148639408},
      {19.985053242002433, 0, 0, 0, 0, -387.0373087493518, -189.17813819516758, 527.8081592054236, -11.57390253995963, 6.8812326946963, -1.0006050966910838, 0.7777137798053443, -2.778205752353508, -60.19669523126412, 84.32040550667716, 11.99229113618279},
      {-25.69393346270375, 0, 0, 0, 0, -154.18974869023643, -231.5293791760455, 357.6391179106141, 93.40532418362432, -37.45832313645163, 104.0996495089623, 29.8402934266605, -43.53345659001114, 96.32455395918828, -39.17726167561544, -149.72683625798564},
  }};
}  // namespace dop853_tableau

template <std::size_t N, class System>
class Dop853 {
 public:
  using State = std::array<double, N>;

  Dop853(double absolute, double relative, double max_step)
      : atol_(absolute), rtol_(relative), max_step_(max_step) {}

  // Restarts at (x, t) with dt as the first trial step [s]; dt = 0 lets the
  // first do_step choose it as Hairer's and scipy's DOP853 do (one more
  // evaluation of the system).
  void initialize(const State& x, double t, double dt) {
    x_ = x;
    t_ = t;
    t_old_ = t;
    h_abs_ = std::min(std::abs(dt), max_step_);
    have_f_ = false;
    dense_ready_ = false;
  }

  // One accepted step; throws std::runtime_error when the step size
  // underflows (a non-finite right-hand side shrinks it until it does).
  void do_step(const System& sys) {
    system_.emplace(sys);
    if (!have_f_) {
      sys(x_, k_[0], t_);
      have_f_ = true;
      if (h_abs_ == 0.0) h_abs_ = std::min(initial_step(sys), max_step_);
    }
    const double min_step = 10.0 * std::abs(std::nextafter(t_, kInf) - t_);
    double h = std::min(h_abs_, max_step_);
    bool rejected = false;
    State x_new;
    for (;;) {
      // Written so that a NaN step (a starting step from non-finite
      // derivatives) fails here too instead of looping for ever.
      if (!(h >= min_step))
        throw std::runtime_error("DOP853 step size underflow at t = " + std::to_string(t_));
      trial_step(sys, h, x_new);
      const double err = error_norm(h, x_new);
      if (err < 1.0) {
        double factor =
            err == 0.0 ? kMaxFactor : std::min(kMaxFactor, kSafety * inverse_eighth_root(err));
        if (rejected) factor = std::min(1.0, factor);
        h_abs_ = h * factor;
        break;
      }
      // err may be NaN: then the step shrinks by the largest factor.
      h *= err < kInf ? std::max(kMinFactor, kSafety * inverse_eighth_root(err)) : kMinFactor;
      rejected = true;
    }
    x_old_ = x_;
    t_old_ = t_;
    h_ = h;
    x_ = x_new;
    t_ += h;
    k_old0_ = k_[0];
    k_[0] = k_[12];  // first same as last
    dense_ready_ = false;
  }

  double current_time() const { return t_; }
  double previous_time() const { return t_old_; }
  const State& current_state() const { return x_; }
  double current_time_step() const { return h_abs_; }  // the next trial step [s]

  // The state at t in [previous_time, current_time] from the 7th-order
  // interpolant of the last step.
  void calc_state(double t, State& x) {
    if (t == t_) {
      x = x_;
      return;
    }
    if (!dense_ready_) prepare_dense();
    const double s = (t - t_old_) / h_, r = 1.0 - s;
    for (std::size_t i = 0; i < N; ++i) {
      // Hairer's form: F0 + (1-s)(F1 + s(F2 + (1-s)(F3 + s(F4 + (1-s)(F5 + s F6))))).
      double y = F_[6][i] * s;
      y = (y + F_[5][i]) * r;
      y = (y + F_[4][i]) * s;
      y = (y + F_[3][i]) * r;
      y = (y + F_[2][i]) * s;
      y = (y + F_[1][i]) * r;
      y = (y + F_[0][i]) * s;
      x[i] = x_old_[i] + y;
    }
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr double kSafety = 0.9, kMinFactor = 0.2, kMaxFactor = 10.0;

  // err^(-1/8) of the step-size rule (the error estimate has order 7), by
  // three square roots: cheaper than std::pow, equal to round-off.
  static double inverse_eighth_root(double err) { return 1.0 / std::sqrt(std::sqrt(std::sqrt(err))); }

  // sum_j T[Row][j] k[j] over the nonzero weights of a tableau row; the
  // zeros are dropped at compile time. (The table and the row index are
  // template arguments apart: a reference to an array element is no valid
  // template argument for every compiler.)
  template <const auto& T, std::size_t Row, std::size_t... J>
  double weighted(std::size_t i, std::index_sequence<J...>) const {
    double sum = 0.0;
    ([&] { if constexpr (T[Row][J] != 0.0) sum += T[Row][J] * k_[J][i]; }(), ...);
    return sum;
  }
  // The stage sums sum_j A[S][j] k[j] (S = 1..12) and the two error
  // estimators' sum_j E[r][j] k[j] are accumulated column by column, each
  // stage's k[j] added to every later sum as soon as it is known: the same
  // additions in the same order as summing each row when its stage comes
  // (the same bits), but only the last term of a stage's sum stays between
  // one evaluation of the system and the next; the others overlap it.
  template <std::size_t J, std::size_t... S>
  void add_column(std::index_sequence<S...>) {
    for (std::size_t i = 0; i < N; ++i) {
      const double kj = k_[J][i];
      ([&] {
        if constexpr (S > J && dop853_tableau::kA[S][J] != 0.0)
          acc_[S][i] += dop853_tableau::kA[S][J] * kj;
      }(), ...);
      if constexpr (dop853_tableau::kE[0][J] != 0.0) err5_[i] += dop853_tableau::kE[0][J] * kj;
      if constexpr (dop853_tableau::kE[1][J] != 0.0) err3_[i] += dop853_tableau::kE[1][J] * kj;
    }
  }
  template <std::size_t J>
  void add_column() {
    add_column<J>(std::make_index_sequence<13>{});
  }
  // x0 + h (the accumulated sum of row S).
  template <std::size_t S>
  void stage_state(double h, State& y) const {
    for (std::size_t i = 0; i < N; ++i) y[i] = x_[i] + h * acc_[S][i];
  }
  template <std::size_t S>
  void stage(const System& sys, double t0, double h) {
    State y;
    stage_state<S>(h, y);
    sys(y, k_[S], t0 + dop853_tableau::kC[S] * h);
    add_column<S>();
  }
  template <std::size_t... S>
  void stages(const System& sys, double t0, double h, std::index_sequence<S...>) {
    (stage<S + 1>(sys, t0, h), ...);
  }

  // Stages 1..11, the 8th-order solution (row 12 of the tableau) and its
  // derivative k[12].
  void trial_step(const System& sys, double h, State& x_new) {
    for (State& a : acc_) a.fill(0.0);
    err5_.fill(0.0);
    err3_.fill(0.0);
    add_column<0>();
    stages(sys, t_, h, std::make_index_sequence<11>{});
    stage_state<12>(h, x_new);
    sys(x_new, k_[12], t_ + h);
    add_column<12>();
  }

  // Hairer's starting step (Solving ODEs I, sec. II.4), in scipy's form:
  // from the sizes of x, f and an estimate of f' in the tolerance's scale.
  double initial_step(const System& sys) {
    const auto rms = [&](auto&& component) {
      double sum = 0.0;
      for (std::size_t i = 0; i < N; ++i) {
        const double v = component(i) / (atol_ + rtol_ * std::abs(x_[i]));
        sum += v * v;
      }
      return std::sqrt(sum / static_cast<double>(N));
    };
    const double d0 = rms([&](std::size_t i) { return x_[i]; });
    const double d1 = rms([&](std::size_t i) { return k_[0][i]; });
    const double h0 = d0 < 1e-5 || d1 < 1e-5 ? 1e-6 : 0.01 * d0 / d1;
    State y, f1;
    for (std::size_t i = 0; i < N; ++i) y[i] = x_[i] + h0 * k_[0][i];
    sys(y, f1, t_ + h0);
    const double d2 = rms([&](std::size_t i) { return f1[i] - k_[0][i]; }) / h0;
    const double h1 = d1 <= 1e-15 && d2 <= 1e-15 ? std::max(1e-6, h0 * 1e-3)
                                                 : std::pow(0.01 / std::max(d1, d2), 1.0 / 8.0);
    return std::min(100.0 * h0, h1);
  }

  double error_norm(double h, const State& x_new) const {
    double e5 = 0.0, e3 = 0.0;
    for (std::size_t i = 0; i < N; ++i) {
      const double scale = atol_ + rtol_ * std::max(std::abs(x_[i]), std::abs(x_new[i]));
      const double d5 = err5_[i] / scale;
      const double d3 = err3_[i] / scale;
      e5 += d5 * d5;
      e3 += d3 * d3;
    }
    if (e5 == 0.0 && e3 == 0.0) return 0.0;
    return std::abs(h) * e5 / std::sqrt((e5 + 0.01 * e3) * static_cast<double>(N));
  }

  // The three extra stages and the interpolant's coefficients of the last
  // step (k_[1..12] still hold its stages; k_[0] already holds its end
  // derivative, its first one is k_old0_).
  void prepare_dense() {
    const System& sys = *system_;
    std::swap(k_[0], k_old0_);  // the step's own first stage back in place
    const double h = h_;
    const auto extra = [&](auto s_const) {
      constexpr std::size_t S = decltype(s_const)::value;
      State y;
      for (std::size_t i = 0; i < N; ++i)
        y[i] = x_old_[i] + h * weighted<dop853_tableau::kA, S>(i, std::make_index_sequence<S>{});
      sys(y, k_[S], t_old_ + dop853_tableau::kC[S] * h);
    };
    extra(std::integral_constant<std::size_t, 13>{});
    extra(std::integral_constant<std::size_t, 14>{});
    extra(std::integral_constant<std::size_t, 15>{});
    const auto seq = std::make_index_sequence<16>{};
    for (std::size_t i = 0; i < N; ++i) {
      const double dy = x_[i] - x_old_[i];
      F_[0][i] = dy;
      F_[1][i] = h * k_[0][i] - dy;
      F_[2][i] = 2.0 * dy - h * (k_[12][i] + k_[0][i]);
      F_[3][i] = h * weighted<dop853_tableau::kD, 0>(i, seq);
      F_[4][i] = h * weighted<dop853_tableau::kD, 1>(i, seq);
      F_[5][i] = h * weighted<dop853_tableau::kD, 2>(i, seq);
      F_[6][i] = h * weighted<dop853_tableau::kD, 3>(i, seq);
    }
    std::swap(k_[0], k_old0_);  // k_[0] is again the next step's first stage
    dense_ready_ = true;
  }

  double atol_, rtol_, max_step_;
  State x_{}, x_old_{};
  double t_ = 0.0, t_old_ = 0.0;
  double h_ = 0.0;       // the last accepted step [s]
  double h_abs_ = 0.0;   // the next trial step [s]
  bool have_f_ = false;  // k_[0] holds f(t_, x_)
  bool dense_ready_ = false;
  std::array<State, 16> k_{};
  std::array<State, 13> acc_{};  // the stage sums of the trial step (row S in acc_[S])
  State err5_{}, err3_{};        // the error estimators' sums
  State k_old0_{};  // first stage of the last step (k_[0] is the next one's)
  std::array<State, 7> F_{};
  std::optional<System> system_;
};

}  // namespace limbmatch
