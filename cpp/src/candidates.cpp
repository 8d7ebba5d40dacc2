#include "graspopt/candidates.hpp"

#include <algorithm>

namespace graspopt {

long count_candidates(const Scenario& s) {
  const long P = static_cast<long>(s.object.candidates.size());
  long tuples = 1;
  for (size_t i = 0; i < s.hand.fingers.size(); ++i) tuples *= std::max(0L, P - static_cast<long>(i));
  return static_cast<long>(s.search.bases.size()) * tuples;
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
