#pragma once
// The linear solver for symmetric positive definite systems (docs/design.md "Solvers").
// Default: CHOLMOD supernodal Cholesky, analysed (fill-reducing ordering + symbolic
// factor) once per sparsity pattern and refactorised numerically when the values change;
// the factor is reused for any number of right-hand sides. Option: Eigen preconditioned
// conjugate gradients, for comparison.
//
// The matrix is an Eigen column-major compressed matrix holding at least its lower
// triangle; only the lower triangle is read (so full symmetric storage, as
// SparseAssembler makes, and lower-triangle storage both work). CHOLMOD types stay in
// linear_solver.cpp.
#include <Eigen/Sparse>
#include <memory>

namespace nmmkit::nmm {

struct SolverParams {
  enum class Kind { Cholmod, Pcg } kind = Kind::Cholmod;
  enum class Preconditioner { IncompleteCholesky, Diagonal };
  Preconditioner pcg_preconditioner = Preconditioner::IncompleteCholesky;
  double pcg_tolerance = 1e-12;  // relative residual ‖b - A x‖ / ‖b‖
  int pcg_max_iterations = 10000;
  /// Cholesky: a pivot below this fraction of its column's diagonal entry A_jj means the
  /// matrix is singular to working precision (a floating body leaves rounding-size
  /// pivots, not exact zeros). Measured on grids of up to 80 000 elements: floating
  /// bodies give ratios below 1e-13 (ν = 0.4999) or fail outright, held ones above 1e-5
  /// (a 2000 × 4 strip held at one end by a penalty of 0.01 E, or ν = 0.4999).
  double singular_pivot_ratio = 1e-10;
};

struct SolverStats {
  int analyses = 0, factorizations = 0, solves = 0;
  double analyse_s = 0, factorize_s = 0, solve_s = 0;  // wall-clock seconds, summed
  int pcg_iterations = 0;  // of the last PCG solve
};

class LinearSolver {
 public:
  explicit LinearSolver(SolverParams params = {});
  ~LinearSolver();
  LinearSolver(LinearSolver&&) noexcept;
  LinearSolver& operator=(LinearSolver&&) noexcept;

  /// Ordering and symbolic factorisation of A's pattern (square, compressed).
  void analyse(const Eigen::SparseMatrix<double>& A);
  /// Numerical factorisation of A; analyses first when A's pattern differs from the
  /// analysed one. Throws std::runtime_error when A is singular or not positive definite,
  /// naming the column (global dof) where it failed.
  void factorize(const Eigen::SparseMatrix<double>& A);
  /// x = A⁻¹ b with the last factorised A. Throws std::logic_error when nothing is
  /// factorised; PCG throws std::runtime_error when it does not converge.
  Eigen::VectorXd solve(const Eigen::VectorXd& b);
  /// x ← A⁻¹ x; with CHOLMOD it allocates nothing after the first call of each size.
  void solve_in_place(Eigen::VectorXd& x);

  const SolverStats& stats() const { return stats_; }
  const SolverParams& params() const { return params_; }

 private:
  struct Impl;
  SolverParams params_;
  SolverStats stats_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nmmkit::nmm
