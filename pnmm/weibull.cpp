#include "pnmm/weibull.hpp"

#include <cmath>
#include <stdexcept>

namespace nmmkit::pnmm {

namespace {

/// SplitMix64 (Steele, Lea, Flood 2014): one step of the generator from state x.
std::uint64_t splitmix64(std::uint64_t x) {
  std::uint64_t z = x + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

double uniform01(std::uint64_t seed, std::uint64_t index) {
  // The index is mixed before it meets the seed so that neighbouring (seed, index) pairs
  // do not give related states.
  const std::uint64_t z = splitmix64(seed ^ splitmix64(index));
  return static_cast<double>(z >> 11) * 0x1.0p-53;  // top 53 bits: exact in [0, 1)
}

double weibull_factor(double m, std::uint64_t seed, std::uint64_t index) {
  if (!(m > 0) || !std::isfinite(m)) throw std::invalid_argument("weibull_factor: the shape m must be finite and > 0");
  const double lambda = 1 / std::tgamma(1 + 1 / m);  // scale for a mean of 1
  const double u = uniform01(seed, index);
  // −ln(1 − U) is finite for U < 1; log1p keeps precision for small U.
  return lambda * std::pow(-std::log1p(-u), 1 / m);
}

}  // namespace nmmkit::pnmm
