// Patch test (docs/design.md "Testing tiers", item 2): a linear field is reproduced on a cut, graded
// cover. The exact field lies in the order-0 NMM space, so only rounding remains:
// 1e-10 relative allows a condition number up to ~1e5 times the penalty ratio.
#include <gtest/gtest.h>

#include "pipeline.hpp"

namespace nmmkit::testing {
namespace {

TEST(PatchTest, LinearFieldOnCutGradedCover) {
  const Solved s = solve_deck(source_path("tests/verification/decks/patch.lua"));
  const auto& m = *s.model;
  ASSERT_GT(m.cut.n_cut_triangles, 10);
  // Joints split covers: more covers than mesh nodes.
  ASSERT_GT(m.cut.covers.size(), m.cut.mesh.nodes.size());
  auto exact = [](const Vec2& x) {
    return Vec2(1e-3 + 2e-4 * x.x() - 1e-4 * x.y(), -5e-4 + 3e-4 * x.x() + 1.5e-4 * x.y());
  };
  double max_u = 0, max_err = 0;
  for (Id e = 0; e < m.n_elements(); ++e)
    for (Id a : m.cut.elements[e].atoms)
      for (const Vec2& x : m.cut.atoms[a].ring) {
        const Vec2 u = m.space->displacement(e, x, m.displacement);
        max_u = std::max(max_u, exact(x).norm());
        max_err = std::max(max_err, (u - exact(x)).norm());
      }
  EXPECT_LT(max_err, 1e-10 * max_u) << "max error " << max_err << " m";
  // Constant stress everywhere.
  const double E = 20e9, nu = 0.2, lam = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
  const Eigen::Vector3d sigma(lam * 3.5e-4 + 2 * mu * 2e-4, lam * 3.5e-4 + 2 * mu * 1.5e-4, mu * 2e-4);
  for (Id e = 0; e < m.n_elements(); ++e)
    EXPECT_LT((m.stress[e] - sigma).norm(), 1e-8 * sigma.norm()) << "element " << e;
}

}  // namespace
}  // namespace nmmkit::testing
