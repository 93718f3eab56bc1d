// link_trig() for the dynamics layer's own hot paths (internal): the same
// SLEEF call, inlined into the right-hand sides that take the angles, so
// that an evaluation makes no call and no memory round trip of its own for
// the four numbers (the right-hand side runs ~1000 times a swing).
#pragma once

#include <emmintrin.h>

#include <sleef.h>

#include "limbmatch/dynamics/link_trig.hpp"

namespace limbmatch::detail {

inline LinkTrig link_trig_inline(const Vec2& q) {
  // The dispatcher picks the widest instruction set the processor has.
  const Sleef___m128d_2 sc = Sleef_sincosd2_u10(_mm_set_pd(q[1], q[0]));
  alignas(16) double s[2], c[2];
  _mm_store_pd(s, sc.x);
  _mm_store_pd(c, sc.y);
  return {s[0], c[0], s[1], c[1]};
}

}  // namespace limbmatch::detail
