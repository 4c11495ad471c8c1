#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>

#include "fixtures.hpp"
#include "nmm/boundary_integrals.hpp"
#include "nmm/elasticity.hpp"
#include "nmm/linear_solver.hpp"
#include "nmm/sparse_assembler.hpp"

using namespace nmmkit;
using namespace nmmkit::nmm;

namespace {

using SpMat = Eigen::SparseMatrix<double>;

/// Stiffness of an nx × ny grid of [0, 2] × [0, 1] (E = 10 GPa, ν = 0.25), plus a
/// penalty (100 E per m) holding its left edge x = 0 when `fixed`.
struct Model {
  geometry::CutResult cut;
  CoverSpace space;
  SparseAssembler assembler;
  Model(int nx, int ny, bool fixed) : cut(test::grid(nx, ny, 2.0, 1.0)), space(cut) {
    DofSets sets;
    for (Id e = 0; e < space.n_elements(); ++e) sets.add(space.dofs(e));
    assembler = SparseAssembler(space.n_dofs(), sets);
    const double E = 10e9;
    const Eigen::Matrix3d D = elasticity_matrix(E, 0.25, Plane::Strain);
    for (Id e = 0; e < space.n_elements(); ++e) {
      assembler.add(e, stiffness(space, e, D, 1.0));
      if (!fixed) continue;
      // The edge of the triangle on x = 0: nodes 2 → 0 of the upper triangle of a cell.
      const auto& tri = cut.mesh.triangles[space.triangle(e)];
      const Vec2 &p0 = cut.mesh.nodes[tri[0]], &p2 = cut.mesh.nodes[tri[2]];
      if (p0.x() == 0 && p2.x() == 0)
        assembler.add(e, segment_penalty(space, e, p2, p0, 100 * E, true, true, 1.0));
    }
  }
  const SpMat& K() const { return assembler.matrix(); }
};

Eigen::VectorXd load(Id n) {
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  for (Id i = 0; i < n; ++i) b[i] = 1e6 * std::sin(0.37 * i + 0.1);
  return b;
}

double relative_error(const Eigen::VectorXd& x, const Eigen::VectorXd& ref) {
  return (x - ref).norm() / ref.norm();
}

}  // namespace

TEST(LinearSolver, CholmodMatchesEigenLdlt) {
  Model m(12, 6, true);
  const Eigen::VectorXd b = load(m.space.n_dofs());
  Eigen::SimplicialLDLT<SpMat> ldlt(m.K());
  ASSERT_EQ(ldlt.info(), Eigen::Success);
  const Eigen::VectorXd ref = ldlt.solve(b);

  LinearSolver solver;
  solver.factorize(m.K());
  EXPECT_LT(relative_error(solver.solve(b), ref), 1e-12);
  Eigen::VectorXd x = b;
  solver.solve_in_place(x);
  EXPECT_LT(relative_error(x, ref), 1e-12);
  EXPECT_EQ(solver.stats().analyses, 1);
  EXPECT_EQ(solver.stats().factorizations, 1);
  EXPECT_EQ(solver.stats().solves, 2);

  // Only the lower triangle is read: lower-triangle storage gives the same answer.
  const SpMat lower = m.K().triangularView<Eigen::Lower>();
  LinearSolver lower_solver;
  lower_solver.factorize(lower);
  EXPECT_LT(relative_error(lower_solver.solve(b), ref), 1e-12);
}

TEST(LinearSolver, RefactorizationReusesAnalysis) {
  Model m(10, 5, true);
  const Eigen::VectorXd b = load(m.space.n_dofs());
  LinearSolver solver;
  solver.analyse(m.K());
  solver.factorize(m.K());
  const Eigen::VectorXd x1 = solver.solve(b);

  // New values on the same pattern (as K + a0 M in a dynamic step): no new analysis.
  m.assembler.add_diagonal(Eigen::VectorXd::Constant(m.space.n_dofs(), 1e9));
  solver.factorize(m.K());
  EXPECT_EQ(solver.stats().analyses, 1);
  EXPECT_EQ(solver.stats().factorizations, 2);
  Eigen::SimplicialLDLT<SpMat> ldlt(m.K());
  EXPECT_LT(relative_error(solver.solve(b), ldlt.solve(b)), 1e-12);
  EXPECT_GT(relative_error(x1, ldlt.solve(b)), 1e-6);  // it really changed

  // A different pattern is analysed again: one more analysis and one more numerical
  // factorisation, each adding its (steady_clock, nanosecond-resolution) time to the sums;
  // a real CHOLMOD factorisation takes microseconds, so the sums strictly grow.
  const SolverStats before = solver.stats();
  Model other(6, 4, true);
  solver.factorize(other.K());
  EXPECT_EQ(solver.stats().analyses, before.analyses + 1);
  EXPECT_EQ(solver.stats().factorizations, before.factorizations + 1);
  EXPECT_EQ(solver.stats().solves, before.solves);
  EXPECT_GT(solver.stats().analyse_s, before.analyse_s);
  EXPECT_GT(solver.stats().factorize_s, before.factorize_s);
}

TEST(LinearSolver, SingularMatrixThrowsClearMessage) {
  Model m(8, 4, false);  // nothing holds it: three rigid-body modes
  LinearSolver solver;
  try {
    solver.factorize(m.K());
    FAIL() << "factorize accepted a singular stiffness";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("singular or not positive definite at column"), std::string::npos) << what;
    EXPECT_NE(what.find("rigid-body mode"), std::string::npos) << what;
    EXPECT_NE(what.find("bc.fix"), std::string::npos) << what;
  }
  EXPECT_THROW(solver.solve(load(m.space.n_dofs())), std::logic_error);

  // Indefinite: CHOLMOD's own not-positive-definite report, with the column.
  SpMat A(3, 3);
  A.insert(0, 0) = 1;
  A.insert(1, 1) = -2;
  A.insert(2, 2) = 3;
  A.makeCompressed();
  try {
    solver.factorize(A);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("at column 1 "), std::string::npos) << e.what();
  }
}

TEST(LinearSolver, PcgMatchesCholmod) {
  Model m(12, 6, true);
  const Eigen::VectorXd b = load(m.space.n_dofs());
  LinearSolver direct;
  direct.factorize(m.K());
  const Eigen::VectorXd ref = direct.solve(b);
  for (const auto pre : {SolverParams::Preconditioner::IncompleteCholesky,
                         SolverParams::Preconditioner::Diagonal}) {
    SolverParams p;
    p.kind = SolverParams::Kind::Pcg;
    p.pcg_preconditioner = pre;
    p.pcg_tolerance = 1e-12;
    LinearSolver pcg(p);
    pcg.factorize(m.K());
    EXPECT_LT(relative_error(pcg.solve(b), ref), 1e-8);
    EXPECT_GT(pcg.stats().pcg_iterations, 0);
    EXPECT_EQ(pcg.stats().analyses, 1);
  }
  SolverParams few;
  few.kind = SolverParams::Kind::Pcg;
  few.pcg_preconditioner = SolverParams::Preconditioner::Diagonal;
  few.pcg_max_iterations = 3;
  LinearSolver pcg(few);
  pcg.factorize(m.K());
  EXPECT_THROW(pcg.solve(b), std::runtime_error);
}
