#include "graspopt/candidates.hpp"

#include "graspopt/errors.hpp"

#include <algorithm>
#include <string>

namespace graspopt {

long count_candidates(const Scenario& s) {
  const long P = static_cast<long>(s.object.candidates.size());
  const long F = static_cast<long>(s.hand.fingers.size());
  long count = static_cast<long>(s.search.bases.size());
  // Checked: four fingers on ~50,000 points already pass 2^63, and a wrapped
  // count would index candidates out of bounds.
  for (long i = 0; i < F; ++i)
    if (__builtin_mul_overflow(count, std::max(0L, P - i), &count))
      throw FieldError("search", std::to_string(s.search.bases.size()) + " bases x " + std::to_string(P) +
                                     " points for " + std::to_string(F) +
                                     " fingers are more candidates than a 64-bit count holds (2^63 - 1)");
  return count;
}

void point_tuple(int points, int fingers, long k, int* out) {
  // Lexicographic order of tuples of distinct points: a mixed-radix number
  // whose i-th digit d chooses the d-th point not taken by fingers before i.
  for (int i = fingers - 1; i >= 0; --i) {
    out[i] = static_cast<int>(k % (points - i));
    k /= points - i;
  }
  for (int i = 1; i < fingers; ++i) {
    const int d = out[i];
    int p = d;
    for (;;) {  // p = d + (earlier points ≤ p), found by fixed-point iteration
      int below = 0;
      for (int j = 0; j < i; ++j) below += out[j] <= p ? 1 : 0;
      if (d + below == p) break;
      p = d + below;
    }
    out[i] = p;
  }
}

std::vector<int> point_tuple(int points, int fingers, long k) {
  std::vector<int> out(static_cast<size_t>(fingers));
  point_tuple(points, fingers, k, out.data());
  return out;
}

}  // namespace graspopt
