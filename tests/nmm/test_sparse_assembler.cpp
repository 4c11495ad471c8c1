#include <gtest/gtest.h>

#include <random>

#include "fixtures.hpp"
#include "nmm/element_integrals.hpp"
#include "nmm/elasticity.hpp"
#include "nmm/sparse_assembler.hpp"

using namespace nmmkit;
using namespace nmmkit::nmm;

namespace {

using SpMat = Eigen::SparseMatrix<double>;

double max_abs_difference(const SpMat& a, const SpMat& b) {
  return SpMat(a - b).coeffs().cwiseAbs().maxCoeff();
}

}  // namespace

TEST(SparseAssembler, RandomSetsMatchTriplets) {
  std::mt19937 rng(7);
  const Id n = 40;
  std::uniform_int_distribution<Id> dof(-1, n - 1);  // -1: a dropped placeholder
  std::uniform_int_distribution<int> size(1, 8);
  std::uniform_real_distribution<double> value(-1, 1);

  DofSets sets;
  std::vector<Eigen::MatrixXd> mats;
  for (int s = 0; s < 60; ++s) {
    std::vector<Id> d(static_cast<std::size_t>(size(rng)));
    for (Id& x : d) x = dof(rng);  // repeats allowed: they accumulate
    sets.add(d);
    Eigen::MatrixXd m = Eigen::MatrixXd::NullaryExpr(d.size(), d.size(), [&] { return value(rng); });
    mats.push_back(m + m.transpose());
  }
  SparseAssembler assembler(n, sets);
  std::vector<Eigen::Triplet<double>> triplets;
  for (Id s = 0; s < sets.count(); ++s) {
    assembler.add(s, mats[s]);
    for (Id i = 0; i < sets.size(s); ++i)
      for (Id j = 0; j < sets.size(s); ++j)
        if (sets.dofs(s)[i] >= 0 && sets.dofs(s)[j] >= 0)
          triplets.emplace_back(sets.dofs(s)[i], sets.dofs(s)[j], mats[s](i, j));
  }
  SpMat expected(n, n);
  expected.setFromTriplets(triplets.begin(), triplets.end());
  const SpMat& A = assembler.matrix();
  EXPECT_LT(max_abs_difference(A, expected), 1e-14);
  EXPECT_TRUE(A.isCompressed());
  // Full symmetric pattern with every diagonal entry and sorted rows.
  EXPECT_EQ(max_abs_difference(A, SpMat(A.transpose())), 0.0);
  for (Id j = 0; j < n; ++j) {
    bool has_diagonal = false;
    for (int p = A.outerIndexPtr()[j]; p < A.outerIndexPtr()[j + 1]; ++p) {
      has_diagonal |= A.innerIndexPtr()[p] == j;
      if (p > A.outerIndexPtr()[j]) {
        EXPECT_LT(A.innerIndexPtr()[p - 1], A.innerIndexPtr()[p]);
      }
    }
    EXPECT_TRUE(has_diagonal) << j;
  }

  // zero() keeps the pattern; assembling again gives the same values; a second
  // assembler of the same sets has the identical pattern.
  const SpMat first = A;
  assembler.zero();
  EXPECT_EQ(A.coeffs().cwiseAbs().maxCoeff(), 0.0);
  for (Id s = 0; s < sets.count(); ++s) assembler.add(s, mats[s]);
  EXPECT_EQ(max_abs_difference(A, first), 0.0);
  SparseAssembler again(n, sets);
  ASSERT_EQ(again.matrix().nonZeros(), A.nonZeros());
  EXPECT_TRUE(std::equal(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros(),
                         again.matrix().innerIndexPtr()));
}

TEST(SparseAssembler, StiffnessOfAGridMatchesTriplets) {
  const auto cut = test::grid(4, 3, 2.0, 1.5);
  const CoverSpace space(cut);
  const Eigen::Matrix3d D = elasticity_matrix(10e9, 0.2, Plane::Strain);
  DofSets sets;
  for (Id e = 0; e < space.n_elements(); ++e) sets.add(space.dofs(e));
  // An extra set coupling two far covers, as a joint spring would.
  const std::array<Id, 4> joint{0, 1, 2 * 19, 2 * 19 + 1};
  const Id joint_slot = sets.add(joint);
  SparseAssembler assembler(space.n_dofs(), sets);

  std::vector<Eigen::Triplet<double>> triplets;
  for (Id e = 0; e < space.n_elements(); ++e) {
    const Matrix6d K = stiffness(space, e, D, 1.0);
    assembler.add(e, K);
    const auto d = space.dofs(e);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) triplets.emplace_back(d[i], d[j], K(i, j));
  }
  // Local add on the joint slot: a spring between x of cover 0 (local 0) and cover 19 (local 2).
  Eigen::Matrix2d spring;
  spring << 1e9, -1e9, -1e9, 1e9;
  assembler.add(joint_slot, std::array<int, 2>{0, 2}, spring);
  triplets.emplace_back(0, 0, 1e9);
  triplets.emplace_back(0, 38, -1e9);
  triplets.emplace_back(38, 0, -1e9);
  triplets.emplace_back(38, 38, 1e9);
  // A lumped diagonal.
  const Eigen::VectorXd diag = Eigen::VectorXd::LinSpaced(space.n_dofs(), 1, 2);
  assembler.add_diagonal(diag, 3.0);
  for (Id i = 0; i < space.n_dofs(); ++i) triplets.emplace_back(i, i, 3.0 * diag[i]);

  SpMat expected(space.n_dofs(), space.n_dofs());
  expected.setFromTriplets(triplets.begin(), triplets.end());
  EXPECT_LT(max_abs_difference(assembler.matrix(), expected), 1e-6);  // entries ~1e10
}

TEST(SparseAssembler, RejectsDofOutOfRange) {
  DofSets sets;
  sets.add(std::array<Id, 2>{0, 5});
  EXPECT_THROW(SparseAssembler(5, sets), std::invalid_argument);
}
