// Halton points of a box: the quasi-random starts of the multi-start
// solves (feasibility.cpp, nearest.cpp). Internal to the search layer.
#pragma once

#include <cstddef>

namespace limbmatch {

// The radical-inverse (Halton) coordinate of index i in a prime base.
inline double halton(unsigned i, unsigned base) {
  double f = 1.0, r = 0.0;
  for (; i > 0; i /= base) {
    f /= base;
    r += f * (i % base);
  }
  return r;
}

// The prime base of coordinate i (cycling through the first 20 primes).
inline unsigned halton_base(std::size_t i) {
  static constexpr unsigned kPrimes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47,
                                         53, 59, 61, 67, 71};
  return kPrimes[i % 20];
}

}  // namespace limbmatch
