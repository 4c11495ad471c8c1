#pragma once
// Weibull heterogeneity (DECK.md "Materials"): a material with weibull_m = m and a seed
// gives each particle its own strength and modulus, x · (stated value), with x drawn
// from a Weibull distribution of shape m and mean 1:
//   x = λ (−ln(1 − U))^(1/m),   λ = 1 / Γ(1 + 1/m),   U uniform in [0, 1).
// U comes from a counter-based generator (SplitMix64 of seed and a stream index), so a
// particle's draw depends only on (seed, index), not on the order particles are visited:
// runs are reproducible and independent of threading.
#include <cstdint>

namespace nmmkit::pnmm {

/// Uniform in [0, 1) from (seed, index): 53 random bits of SplitMix64(seed ⊕ mix(index)).
double uniform01(std::uint64_t seed, std::uint64_t index);

/// A Weibull variate of shape m > 0 and mean 1 for (seed, index).
double weibull_factor(double m, std::uint64_t seed, std::uint64_t index);

}  // namespace nmmkit::pnmm
