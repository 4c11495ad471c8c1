// Griffith crack: a traction-free joint of half-length a = 1 in a plate 20a wide under
// remote tension σ = 1 MPa, plane strain (examples/griffith_crack). Closed form for the
// infinite plate: opening at the centre δ = 4σa(1 − ν²)/E. The finite plate opens about
// 1 % more (width correction); the tolerance is 5 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "pipeline.hpp"

namespace nmmkit::testing {
namespace {

TEST(Griffith, CentreOpening) {
  const Solved s = solve_deck(source_path("examples/griffith_crack/deck.lua"), {{"h", "0.04"}});
  const double opening = s.probe("uy_top_face") - s.probe("uy_bottom_face");
  const double exact = 4 * 1e6 * 1.0 * (1 - 0.25 * 0.25) / 10e9;
  std::printf("griffith dofs %d: opening %.5g m vs %.5g m (%.2f %%)\n", s.model->n_dofs(), opening, exact,
              100 * (opening - exact) / exact);
  EXPECT_NEAR(opening, exact, 0.05 * exact);
}

}  // namespace
}  // namespace nmmkit::testing
