#include "nmm/linear_solver.hpp"

#include <cholmod.h>
#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/OrderingMethods>

namespace nmmkit::nmm {

namespace {

using SpMat = Eigen::SparseMatrix<double>;
static_assert(std::is_same_v<SpMat::StorageIndex, int>,
              "the CHOLMOD view below uses CHOLMOD_INT indices");

class Stopwatch {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// The BLAS under CHOLMOD runs on one thread. OpenBLAS's threaded kernels split their
/// sums by thread count, so with its default (one thread per core) the factor, and a
/// fracture run's broken links with it, changed with the machine (the tunnel example:
/// 1326 against 1323 broken links with OPENBLAS_NUM_THREADS=1). The step loops use the
/// cores through OpenMP instead (common/parallel.hpp), in a fixed order. Looked up at run
/// time, so the reference BLAS (no such function) needs nothing.
void pin_blas_to_one_thread() {
  static const bool pinned = [] {
    using SetThreads = void (*)(int);
    if (auto* set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(1);
    return true;
  }();
  (void)pinned;
}

/// cholmod_common with its lifetime: started on construction, finished on destruction.
struct CholmodCommon {
  cholmod_common c;
  CholmodCommon() {
    pin_blas_to_one_thread();
    cholmod_start(&c);
    c.print = 0;  // library code does not print; errors come back as exceptions
    c.supernodal = CHOLMOD_SUPERNODAL;
    c.quick_return_if_not_posdef = 1;
  }
  ~CholmodCommon() { cholmod_finish(&c); }
  CholmodCommon(const CholmodCommon&) = delete;
  CholmodCommon& operator=(const CholmodCommon&) = delete;
};

/// A read-only CHOLMOD view of A's lower triangle (stype = -1: entries above the diagonal
/// are ignored), sharing A's arrays. CHOLMOD does not write through it.
cholmod_sparse view_of(const SpMat& A) {
  cholmod_sparse s{};
  s.nrow = static_cast<std::size_t>(A.rows());
  s.ncol = static_cast<std::size_t>(A.cols());
  s.nzmax = static_cast<std::size_t>(A.nonZeros());
  s.p = const_cast<int*>(A.outerIndexPtr());
  s.i = const_cast<int*>(A.innerIndexPtr());
  s.x = const_cast<double*>(A.valuePtr());
  s.stype = -1;
  s.itype = CHOLMOD_INT;
  s.xtype = CHOLMOD_REAL;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;
  s.packed = 1;
  return s;
}

std::string format_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

void check_matrix(const SpMat& A) {
  if (A.rows() != A.cols())
    throw std::invalid_argument("LinearSolver: the matrix is " + std::to_string(A.rows()) +
                                " x " + std::to_string(A.cols()) + ", not square");
  if (!A.isCompressed())
    throw std::invalid_argument("LinearSolver: the matrix must be compressed (makeCompressed)");
}

double diagonal_entry(const SpMat& A, int c) {
  const int* first = A.innerIndexPtr() + A.outerIndexPtr()[c];
  const int* last = A.innerIndexPtr() + A.outerIndexPtr()[c + 1];
  const int* it = std::lower_bound(first, last, c);
  return it != last && *it == c ? A.valuePtr()[it - A.innerIndexPtr()] : 0.0;
}

[[noreturn]] void throw_singular(int column, int n_small) {
  std::string where = "column " + std::to_string(column) + " (cover " +
                      std::to_string(column / 2) + ", " + (column % 2 ? "y" : "x") + ")";
  if (n_small > 1) where += ", " + std::to_string(n_small) + " pivots near zero";
  throw std::runtime_error("the stiffness matrix is singular or not positive definite at " +
                           where +
                           ": the model probably has a rigid-body mode; add bc.fix on "
                           "enough boundary to hold every block");
}

/// Cholesky pivots d_j = L_jj² (LLᵀ) or D_jj (LDLᵀ) against the diagonal of A: a pivot
/// that is not above tol · A_jj is a zero to working precision (a singular A factorises
/// "successfully" with rounding-size pivots). Reports the smallest ratio's column.
void check_pivots(const cholmod_factor& L, const SpMat& A, double tol) {
  const int* perm = static_cast<const int*>(L.Perm);
  const double* x = static_cast<const double*>(L.x);
  int worst = -1, n_small = 0;
  double worst_ratio = 0;
  auto check = [&](std::size_t j, double pivot) {
    const int col = perm ? perm[j] : static_cast<int>(j);
    const double ratio = pivot / diagonal_entry(A, col);
    if (!(ratio > tol)) {
      ++n_small;
      if (worst < 0 || !(ratio >= worst_ratio)) worst = col, worst_ratio = ratio;
    }
  };
  if (L.is_super) {
    // Supernode s holds columns super[s] .. super[s+1]-1 as a dense column-major block
    // of nsrow rows starting at x[px[s]]; its diagonal is at (j, j) of that block.
    const int* super = static_cast<const int*>(L.super);
    const int* pi = static_cast<const int*>(L.pi);
    const int* px = static_cast<const int*>(L.px);
    for (std::size_t s = 0; s < L.nsuper; ++s) {
      const int nsrow = pi[s + 1] - pi[s];
      for (int j = 0; j < super[s + 1] - super[s]; ++j) {
        const double d = x[px[s] + j + static_cast<std::size_t>(j) * nsrow];
        check(static_cast<std::size_t>(super[s] + j), d * d);
      }
    }
  } else {
    const int* p = static_cast<const int*>(L.p);  // diagonal first in each column
    for (std::size_t j = 0; j < L.n; ++j) {
      const double d = x[p[j]];
      check(j, L.is_ll ? d * d : d);
    }
  }
  if (worst >= 0) throw_singular(worst, n_small);
}

using IcPreconditioner = Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>;
using CgIc = Eigen::ConjugateGradient<SpMat, Eigen::Lower, IcPreconditioner>;
using CgDiag = Eigen::ConjugateGradient<SpMat, Eigen::Lower, Eigen::DiagonalPreconditioner<double>>;

}  // namespace

struct LinearSolver::Impl {
  // Pattern of the analysed matrix, to detect a change.
  std::vector<int> outer, inner;
  bool analysed = false, factorized = false;

  // CHOLMOD (common is declared first, so it is finished last).
  CholmodCommon common;
  cholmod_factor* L = nullptr;
  cholmod_dense *X = nullptr, *Y = nullptr, *E = nullptr;  // solve2 workspace, reused

  // PCG works on its own copy of A (Eigen's solver keeps a reference to the matrix).
  SpMat A;
  CgIc cg_ic;
  CgDiag cg_diag;

  ~Impl() {
    cholmod_free_factor(&L, &common.c);
    cholmod_free_dense(&X, &common.c);
    cholmod_free_dense(&Y, &common.c);
    cholmod_free_dense(&E, &common.c);
  }

  bool same_pattern(const SpMat& M) const {
    return analysed && M.rows() + 1 == static_cast<Eigen::Index>(outer.size()) &&
           std::equal(outer.begin(), outer.end(), M.outerIndexPtr()) &&
           std::equal(inner.begin(), inner.end(), M.innerIndexPtr());
  }
  void keep_pattern(const SpMat& M) {
    outer.assign(M.outerIndexPtr(), M.outerIndexPtr() + M.rows() + 1);
    inner.assign(M.innerIndexPtr(), M.innerIndexPtr() + M.nonZeros());
  }
};

LinearSolver::LinearSolver(SolverParams params)
    : params_(params), impl_(std::make_unique<Impl>()) {}
LinearSolver::~LinearSolver() = default;
LinearSolver::LinearSolver(LinearSolver&&) noexcept = default;
LinearSolver& LinearSolver::operator=(LinearSolver&&) noexcept = default;

void LinearSolver::analyse(const Eigen::SparseMatrix<double>& A) {
  check_matrix(A);
  Stopwatch clock;
  Impl& m = *impl_;
  m.analysed = m.factorized = false;
  if (params_.kind == SolverParams::Kind::Cholmod) {
    cholmod_free_factor(&m.L, &m.common.c);
    cholmod_sparse a = view_of(A);
    m.L = cholmod_analyze(&a, &m.common.c);
    if (!m.L)
      throw std::runtime_error("CHOLMOD analysis failed (status " +
                               std::to_string(m.common.c.status) + "): out of memory?");
  } else {
    m.A = A;
    if (params_.pcg_preconditioner == SolverParams::Preconditioner::IncompleteCholesky)
      m.cg_ic.analyzePattern(m.A);
    else
      m.cg_diag.analyzePattern(m.A);
  }
  m.keep_pattern(A);
  m.analysed = true;
  ++stats_.analyses;
  stats_.analyse_s += clock.seconds();
}

void LinearSolver::factorize(const Eigen::SparseMatrix<double>& A) {
  check_matrix(A);
  Impl& m = *impl_;
  if (!m.same_pattern(A)) analyse(A);
  Stopwatch clock;
  m.factorized = false;
  if (params_.kind == SolverParams::Kind::Cholmod) {
    cholmod_sparse a = view_of(A);
    double beta[2] = {0, 0};  // factorise A + 0·I
    if (!cholmod_factorize_p(&a, beta, nullptr, 0, m.L, &m.common.c))
      throw std::runtime_error("CHOLMOD factorisation failed (status " +
                               std::to_string(m.common.c.status) + "): out of memory?");
    if (m.common.c.status == CHOLMOD_NOT_POSDEF) {
      // L->minor is the first failed column in elimination order.
      const int* perm = static_cast<const int*>(m.L->Perm);
      const auto j = static_cast<int>(m.L->minor);
      throw_singular(perm ? perm[j] : j, 1);
    }
    check_pivots(*m.L, A, params_.singular_pivot_ratio);
  } else {
    m.A = A;
    const bool ic = params_.pcg_preconditioner == SolverParams::Preconditioner::IncompleteCholesky;
    if (ic) {
      m.cg_ic.setTolerance(params_.pcg_tolerance);
      m.cg_ic.setMaxIterations(params_.pcg_max_iterations);
      m.cg_ic.factorize(m.A);
    } else {
      m.cg_diag.setTolerance(params_.pcg_tolerance);
      m.cg_diag.setMaxIterations(params_.pcg_max_iterations);
      m.cg_diag.factorize(m.A);
    }
    if ((ic ? m.cg_ic.info() : m.cg_diag.info()) != Eigen::Success)
      throw std::runtime_error(
          "the PCG preconditioner failed: the matrix is probably not positive definite");
  }
  m.factorized = true;
  ++stats_.factorizations;
  stats_.factorize_s += clock.seconds();
}

Eigen::VectorXd LinearSolver::solve(const Eigen::VectorXd& b) {
  Eigen::VectorXd x = b;
  solve_in_place(x);
  return x;
}

void LinearSolver::solve_in_place(Eigen::VectorXd& x) {
  Impl& m = *impl_;
  if (!m.factorized) throw std::logic_error("LinearSolver::solve before a successful factorize");
  const auto n = static_cast<Eigen::Index>(m.outer.size()) - 1;
  if (x.size() != n)
    throw std::invalid_argument("LinearSolver::solve: right-hand side of size " +
                                std::to_string(x.size()) + " for a matrix of size " +
                                std::to_string(n));
  Stopwatch clock;
  if (params_.kind == SolverParams::Kind::Cholmod) {
    cholmod_dense b{};
    b.nrow = b.d = b.nzmax = static_cast<std::size_t>(n);
    b.ncol = 1;
    b.x = x.data();
    b.xtype = CHOLMOD_REAL;
    b.dtype = CHOLMOD_DOUBLE;
    if (!cholmod_solve2(CHOLMOD_A, m.L, &b, nullptr, &m.X, nullptr, &m.Y, &m.E, &m.common.c))
      throw std::runtime_error("CHOLMOD solve failed (status " +
                               std::to_string(m.common.c.status) + ")");
    const double* X = static_cast<const double*>(m.X->x);
    std::copy(X, X + n, x.data());
  } else {
    const bool ic = params_.pcg_preconditioner == SolverParams::Preconditioner::IncompleteCholesky;
    const Eigen::VectorXd b = x;
    x = ic ? Eigen::VectorXd(m.cg_ic.solve(b)) : Eigen::VectorXd(m.cg_diag.solve(b));
    const auto info = ic ? m.cg_ic.info() : m.cg_diag.info();
    stats_.pcg_iterations = static_cast<int>(ic ? m.cg_ic.iterations() : m.cg_diag.iterations());
    if (info != Eigen::Success)
      throw std::runtime_error(
          "PCG did not converge in " + std::to_string(stats_.pcg_iterations) +
          " iterations (relative residual " +
          format_g(ic ? m.cg_ic.error() : m.cg_diag.error()) + ", tolerance " +
          format_g(params_.pcg_tolerance) + ")");
  }
  ++stats_.solves;
  stats_.solve_s += clock.seconds();
}

}  // namespace nmmkit::nmm
