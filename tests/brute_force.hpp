// Obviously-correct reference enumerations for the search tests: nested
// loops over every grid variable, the limb realised with realize(), its
// coefficients from the core coefficients(), compared with the target.
// Nothing here shares code with enumerate.cpp.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "limbmatch/coefficients.hpp"
#include "limbmatch/design_space.hpp"

namespace limbmatch::test {

// Grid indices of one design's 8 variables (two free masses per link).
using Tuple = std::array<long, 8>;

inline std::vector<double> grid_values(Range r, double step) {
  std::vector<double> v;
  for (long i = 0; r.lo + static_cast<double>(i) * step <= r.hi + 1e-9 * step; ++i)
    v.push_back(r.lo + static_cast<double>(i) * step);
  return v;
}

inline long grid_index(double x, Range r, double step) { return std::lround((x - r.lo) / step); }

inline const FreeMass& free_mass(const DesignSpace& s, std::size_t i) {
  return i < 2 ? s.thigh.free[i] : s.shank.free[i - 2];
}

// The masses that give the design's a, d, e, f the target's at the given
// position variables: coefficients are linear in the masses, so the columns
// of the system are the coefficients of each unit mass alone (minus the fixed
// parts' own), found by calling coefficients() itself.
inline bool masses_for(const DesignSpace& s, DesignVector x, const Coefficients& target,
                       double lambda, DesignVector& out) {
  auto adef = [](const Coefficients& c) { return Eigen::Vector4d(c.a, c.d, c.e, c.f); };
  for (int i = 0; i < 4; ++i) x[2 * i] = 0.0;
  const Eigen::Vector4d base = adef(coefficients(realize(s, x)));
  Eigen::Matrix4d A;
  for (int i = 0; i < 4; ++i) {
    DesignVector y = x;
    y[2 * i] = 1.0;
    A.col(i) = adef(coefficients(realize(s, y))) - base;
  }
  Eigen::FullPivLU<Eigen::Matrix4d> lu(A);
  if (lu.rank() < 4) return false;
  const Eigen::Vector4d m = lu.solve(lambda * adef(target) - base);
  out = x;
  for (int i = 0; i < 4; ++i) out[2 * i] = m[i];
  return true;
}

// Eliminate, kinematic (lambda = 1) or similar (masses affine in lambda: the
// admissible lambdas are where both end designs' interpolation stays in
// bounds): every position tuple on the grid whose solved masses are admissible.
inline std::vector<Tuple> brute_force_eliminate(const DesignSpace& s, const Coefficients& target,
                                                const MatchSpec& match, double step) {
  std::vector<Tuple> out;
  std::array<std::vector<double>, 4> pos;
  for (std::size_t i = 0; i < 4; ++i) pos[i] = grid_values(free_mass(s, i).position, step);
  DesignVector x(8, 0.0), lo_design, hi_design;
  for (double p0 : pos[0])
    for (double p1 : pos[1])
      for (double p2 : pos[2])
        for (double p3 : pos[3]) {
          x[1] = p0, x[3] = p1, x[5] = p2, x[7] = p3;
          const double l0 = match.level == MatchLevel::similar ? match.lambda.lo : 1.0;
          const double l1 = match.level == MatchLevel::similar ? match.lambda.hi : 1.0;
          if (!masses_for(s, x, target, l0, lo_design) || !masses_for(s, x, target, l1, hi_design))
            continue;
          // Masses are affine in lambda: intersect, mass by mass, the stretch of
          // t in [0, 1] (lambda = l0 + t (l1 - l0)) where it stays in range.
          double tlo = 0.0, thi = 1.0;
          for (std::size_t i = 0; i < 4; ++i) {
            const FreeMass& fm = free_mass(s, i);
            const double tie = kTieTolerance * std::max(1.0, std::abs(fm.mass.hi));
            const double a = lo_design[2 * i], b = hi_design[2 * i];
            if (a == b) {
              if (a < fm.mass.lo - tie || a > fm.mass.hi + tie) thi = -1.0;
              continue;
            }
            double u = (fm.mass.lo - tie - a) / (b - a), w = (fm.mass.hi + tie - a) / (b - a);
            if (b < a) std::swap(u, w);
            tlo = std::max(tlo, u);
            thi = std::min(thi, w);
          }
          bool found = false;
          if (tlo <= thi) {
            const double t = 0.5 * (tlo + thi);
            DesignVector y = lo_design;
            for (int i = 0; i < 8; ++i) y[i] = (1 - t) * lo_design[i] + t * hi_design[i];
            const Coefficients c = coefficients(realize(s, y));
            // 1e-9: the masses come from a 4x4 solve with condition number ~1e4.
            found = admissible(s, y, 2 * kTieTolerance) &&
                    max_relative_residual(c, target, match.level, (1 - t) * l0 + t * l1) < 1e-9;
          }
          if (found)
            out.push_back({0, grid_index(p0, free_mass(s, 0).position, step), 0,
                           grid_index(p1, free_mass(s, 1).position, step), 0,
                           grid_index(p2, free_mass(s, 2).position, step), 0,
                           grid_index(p3, free_mass(s, 3).position, step)});
        }
  return out;
}

// Grid method: every grid point (masses and positions) within `tol`.
inline std::vector<Tuple> brute_force_grid(const DesignSpace& s, const Coefficients& target,
                                           MatchLevel level, double mass_step,
                                           double position_step, double tol) {
  std::array<std::vector<double>, 8> v;
  for (std::size_t i = 0; i < 4; ++i) {
    v[2 * i] = grid_values(free_mass(s, i).mass, mass_step);
    v[2 * i + 1] = grid_values(free_mass(s, i).position, position_step);
  }
  std::vector<Tuple> out;
  DesignVector x(8);
  Tuple t{};
  for (t[0] = 0; t[0] < long(v[0].size()); ++t[0])
    for (t[1] = 0; t[1] < long(v[1].size()); ++t[1])
      for (t[2] = 0; t[2] < long(v[2].size()); ++t[2])
        for (t[3] = 0; t[3] < long(v[3].size()); ++t[3])
          for (t[4] = 0; t[4] < long(v[4].size()); ++t[4])
            for (t[5] = 0; t[5] < long(v[5].size()); ++t[5])
              for (t[6] = 0; t[6] < long(v[6].size()); ++t[6])
                for (t[7] = 0; t[7] < long(v[7].size()); ++t[7]) {
                  for (int i = 0; i < 8; ++i) x[i] = v[i][t[i]];
                  if (!admissible(s, x, kTieTolerance)) continue;
                  if (max_relative_residual(coefficients(realize(s, x)), target, level) <= tol)
                    out.push_back(t);
                }
  return out;
}

// The grid tuple of a found design (eliminate: masses left at 0).
inline Tuple tuple_of(const DesignSpace& s, const DesignVector& x, bool with_masses,
                      double mass_step, double position_step) {
  Tuple t{};
  for (std::size_t i = 0; i < 4; ++i) {
    const FreeMass& fm = free_mass(s, i);
    t[2 * i] = with_masses ? grid_index(x[2 * i], fm.mass, mass_step) : 0;
    t[2 * i + 1] = grid_index(x[2 * i + 1], fm.position, position_step);
  }
  return t;
}

}  // namespace limbmatch::test
