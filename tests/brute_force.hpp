// Obviously-correct reference enumerations for the search tests: nested
// loops over every grid variable, the limb realised with realize(), its
// coefficients from the core coefficients(), compared with the target.
// Nothing here shares code with enumerate.cpp.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "limbmatch/model/coefficients.hpp"
#include "limbmatch/search/design_space.hpp"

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

// A found design as grid indices of its masses and its positions rounded to
// 1e-9 m (positions are solved, not gridded, with solve = positions).
using MassDesign = std::array<long, 8>;

inline MassDesign mass_design(const DesignSpace& s, const DesignVector& x, double mass_step) {
  MassDesign t{};
  for (std::size_t i = 0; i < 4; ++i) {
    t[2 * i] = grid_index(x[2 * i], free_mass(s, i).mass, mass_step);
    t[2 * i + 1] = std::lround(x[2 * i + 1] * 1e9);
  }
  return t;
}

// Eliminate with solve = positions: every mass tuple on the grid (full: the
// second mass of each link is M - m0), and for each link every real root r0 of
// m0 r0^2 + m1 ((S - m0 r0) / m1)^2 = J, the second mass at (S - m0 r0) / m1;
// kept when admissible() and coefficients(realize()) match to 1e-9.
inline std::vector<MassDesign> brute_force_positions(const DesignSpace& s,
                                                     const Coefficients& target, MatchLevel level,
                                                     double mass_step) {
  std::array<std::vector<double>, 4> v;
  for (std::size_t i = 0; i < 4; ++i) v[i] = grid_values(free_mass(s, i).mass, mass_step);
  const bool full = level == MatchLevel::full;
  auto link_roots = [&](const DesignLink& link, double m0, double m1, double S, double J) {
    std::vector<std::array<double, 2>> out;  // (r0, r1)
    // (m0 + m0^2 / m1) r0^2 - (2 m0 S / m1) r0 + (S^2 / m1 - J) = 0
    const double A = m0 + m0 * m0 / m1, B = -2.0 * m0 * S / m1, C = S * S / m1 - J;
    double disc = B * B - 4 * A * C;
    if (disc < 0 && disc > -1e-9 * B * B) disc = 0;
    if (disc < 0) return out;
    for (double sign : {1.0, -1.0}) {
      const double r0 = (-B + sign * std::sqrt(disc)) / (2 * A);
      out.push_back({r0, (S - m0 * r0) / m1});
      if (disc == 0) break;
    }
    (void)link;
    return out;
  };
  std::vector<MassDesign> found;
  const LinkMoments f1 = moments(s.thigh.fixed), f2 = moments(s.shank.fixed);
  const double l1 = s.thigh.length;
  for (double a : v[0])
    for (double b : full ? std::vector<double>{target.k - target.s - f1.mass - a} : v[1])
      for (double c : v[2])
        for (double d : full ? std::vector<double>{target.s - f2.mass - c} : v[3]) {
          if (a == 0 || b == 0 || c == 0 || d == 0) continue;  // a massless point is anywhere
          const double M2 = f2.mass + c + d;
          for (const auto& sh : link_roots(s.shank, c, d, target.d - f2.first, target.a - f2.second))
            for (const auto& th : link_roots(s.thigh, a, b, target.e - M2 * l1 - f1.first,
                                             target.f - M2 * l1 * l1 - f1.second)) {
              const auto var = [](const FreeMass& fm, double r0, double r1) {
                return fm.anchor == PositionAnchor::previous ? r1 - r0 : r1;
              };
              DesignVector x = {a, th[0], b, var(s.thigh.free[1], th[0], th[1]),
                                c, sh[0], d, var(s.shank.free[1], sh[0], sh[1])};
              if (!admissible(s, x, kTieTolerance)) continue;
              if (max_relative_residual(coefficients(realize(s, x)), target, level) < 1e-9)
                found.push_back(mass_design(s, x, mass_step));
            }
        }
  return found;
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
