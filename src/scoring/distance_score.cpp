#include <fhdrl/scoring/distance_score.hpp>

#include <cassert>
#include <cmath>

namespace fhdrl {

double logistic(double x) {
  // Two branches so that exp never overflows: e^(−x) for x >= 0, e^x for x < 0.
  if (x >= 0.0) return 1.0 / (1.0 + std::exp(-x));
  const double e = std::exp(x);
  return e / (1.0 + e);
}

double distance_score(double d, double alpha, double beta) {
  assert(d >= 0.0 && alpha > 0.0 && beta > 0.0);
  if (!(d > 0.0)) return 0.0;  // the limit as d -> 0; sinh(0) = 0 would make csch infinite
  const double grow = std::exp(d / beta);
  const double s = std::sinh(d / alpha);
  // For tiny d, 1/sinh is huge or infinite; the product is then −∞ and logistic() returns 0 cleanly.
  const double inner = grow * (1.0 - 1.0 / s);
  return std::tanh(grow * logistic(inner));
}

}  // namespace fhdrl
