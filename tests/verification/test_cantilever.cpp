// Timoshenko–Goodier cantilever (plane stress, L = 48, D = 12, E = 3e7, ν = 0.3,
// P = 1000): exact tip deflection 0.0089 (to the 4 digits the issue gives; the closed
// form PL³/3EI + (4+5ν)PD²L/24EI = 0.0089000). The deck examples/cantilever is run on four
// cover sizes; the error must fall below 2 % on the finest, and the observed rate is
// printed. Constant-strain covers lock in bending, so the rate is about 2 in h for the
// deflection (energy norm rate 1, squared).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "pipeline.hpp"

namespace nmmkit::testing {
namespace {

constexpr double L = 48, D = 12, E = 3e7, nu = 0.3, P = 1000;
constexpr double I = D * D * D / 12;
const double exact_tip = P * L * L * L / (3 * E * I) + (4 + 5 * nu) * P * D * D * L / (24 * E * I);

TEST(Cantilever, TipDeflectionConverges) {
  ASSERT_NEAR(exact_tip, 0.0089, 5e-8);
  const std::vector<double> sizes = {3.0, 1.5, 0.75, 0.375};
  std::vector<double> errors;
  for (double h : sizes) {
    const Solved s = solve_deck(source_path("examples/cantilever/deck.lua"), {{"h", std::to_string(h)}});
    const double tip = s.probe("tip_uy");
    errors.push_back(std::abs(tip - exact_tip) / exact_tip);
    std::printf("cantilever h = %-6g dofs = %-7d tip = %.7f  error = %.3f %%\n", h, s.model->n_dofs(), tip,
                100 * errors.back());
  }
  for (size_t i = 1; i < sizes.size(); ++i) {
    const double rate = std::log(errors[i - 1] / errors[i]) / std::log(sizes[i - 1] / sizes[i]);
    std::printf("cantilever rate h = %g -> %g: %.2f\n", sizes[i - 1], sizes[i], rate);
    EXPECT_LT(errors[i], errors[i - 1]);
  }
  EXPECT_LT(errors.back(), 0.02);
}

}  // namespace
}  // namespace nmmkit::testing
