// Supernodal normal equations of the interior point method via CHOLMOD (interior_point_kkt.hpp,
// docs/numerics.md §5.6).
//
// CHOLMOD analyses and factors F F^T + beta I for an unsymmetric (stype 0) matrix F without
// forming the product: F = A Theta^1/2 shares the pattern of A, so the ordering of A A^T
// (AMD) and the supernodal symbolic factorisation are computed once and every iteration only
// rescales the values of F and refactors numerically. Deterministic: the orderings are
// functions of the pattern, the numeric factorisation is sequential (reference or serial BLAS).
#include <omp.h>
#include <suitesparse/cholmod.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "interior_point_kkt.hpp"
#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"

namespace safeset::detail {

namespace {

// Debian's CHOLMOD runs some loops of the supernodal factorisation in OpenMP regions of 4
// threads (CHOLMOD_OMP_NUM_THREADS, compiled in; OMP_NUM_THREADS does not override it). On
// the 2-core machine that doubled the time of the N = 10 (3.20) program (61 s instead of 31 s,
// 15 s of it system time). With max-active-levels 0 every region runs on the calling thread;
// the setting is restored after each call. The loops write disjoint entries, so the answer
// does not depend on it.
class SerialOpenMp {
 public:
  SerialOpenMp() : saved_(omp_get_max_active_levels()) { omp_set_max_active_levels(0); }
  ~SerialOpenMp() { omp_set_max_active_levels(saved_); }
  SerialOpenMp(const SerialOpenMp&) = delete;
  SerialOpenMp& operator=(const SerialOpenMp&) = delete;

 private:
  int saved_;
};

}  // namespace

struct SupernodalNormalSolver::Impl {
  const SparseMatrix* a = nullptr;
  cholmod_common common{};
  cholmod_factor* factor = nullptr;
  cholmod_sparse f{};                   // view of a_ptr/a_row/values: F = A Theta^1/2 (m x n)
  std::vector<int> a_ptr, a_row;
  std::vector<double> a_val, values;
  cholmod_dense* x = nullptr;           // solve2 workspaces, reused
  cholmod_dense* y = nullptr;
  cholmod_dense* e = nullptr;

  Impl() { cholmod_start(&common); }
  ~Impl() {
    cholmod_free_dense(&x, &common);
    cholmod_free_dense(&y, &common);
    cholmod_free_dense(&e, &common);
    cholmod_free_factor(&factor, &common);
    cholmod_finish(&common);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
};

SupernodalNormalSolver::~SupernodalNormalSolver() = default;

SupernodalNormalSolver::SupernodalNormalSolver(const SparseMatrix& a) : impl_(std::make_unique<Impl>()) {
  const Stopwatch clock;
  Impl& s = *impl_;
  s.a = &a;
  cholmod_common& c = s.common;
  c.print = 0;
  c.supernodal = CHOLMOD_SUPERNODAL;
  c.quick_return_if_not_posdef = 1;
  c.nmethods = 1;
  // Nested dissection (METIS on the graph of A A^T, CAMD on the separators). Measured on the
  // (3.20) programs of the mass-spring-damper chain (k_x0 = 10): flops of one factorisation
  // N = 4: AMD 1.25e8, METIS 6.1e7, NESDIS 5.3e7; N = 10: AMD 1.55e10, METIS 2.0e9, NESDIS
  // 1.9e9, for 0.1 s (N = 4) to 1 s (N = 10) of analysis.
  c.method[0].ordering = CHOLMOD_NESDIS;
  // Relaxed supernodal amalgamation (CHOLMOD's defaults: nrelax 4/16/48, zrelax 0.8/0.1/0.05):
  // larger supernodes with a few explicit zeros, so more of the work runs in BLAS-3. Measured
  // back to back (one run each, loaded): (3.15) with 100 generators, MSD N = 5, factorisations
  // 3.3 s -> 2.0 s; (3.20) N = 10 k_x0 = 10 (sum) 32.3 s -> 26.8 s (peak RSS 262 -> 303 MB);
  // (3.20) N = 6 unchanged within the noise.
  c.nrelax[0] = 32;
  c.nrelax[1] = 128;
  c.nrelax[2] = 256;
  c.zrelax[0] = 0.9;
  c.zrelax[1] = 0.4;
  c.zrelax[2] = 0.2;
  const Index m = a.rows(), n = a.cols();
  const auto nnz = static_cast<std::size_t>(a.nonZeros());
  s.a_ptr.assign(a.outerIndexPtr(), a.outerIndexPtr() + n + 1);
  s.a_row.assign(a.innerIndexPtr(), a.innerIndexPtr() + nnz);
  s.a_val.assign(a.valuePtr(), a.valuePtr() + nnz);
  s.values = s.a_val;
  cholmod_sparse& f = s.f;
  f.nrow = static_cast<std::size_t>(m);
  f.ncol = static_cast<std::size_t>(n);
  f.nzmax = nnz;
  f.p = s.a_ptr.data();
  f.i = s.a_row.data();
  f.x = s.values.data();
  f.stype = 0;
  f.itype = CHOLMOD_INT;
  f.xtype = CHOLMOD_REAL;
  f.dtype = CHOLMOD_DOUBLE;
  f.sorted = 1;
  f.packed = 1;
  s.factor = cholmod_analyze(&f, &c);
  require(s.factor != nullptr && c.status >= CHOLMOD_OK,
          "solveInteriorPoint: CHOLMOD analysis failed (status " + std::to_string(c.status) + ")");
  stats_.newton = InteriorPointNewton::Supernodal;
  stats_.supernodal_flops = c.fl;
  stats_.factor_nonzeros = c.lnz;
  stats_.analysis_seconds += clock.seconds();
}

bool SupernodalNormalSolver::factor(const Vector& theta, double delta) {
  const Stopwatch clock;
  Impl& s = *impl_;
  const auto n = static_cast<Index>(s.f.ncol);
  for (Index j = 0; j < n; ++j) {
    const double r = std::sqrt(theta[j]);
    for (int q = s.a_ptr[static_cast<std::size_t>(j)]; q < s.a_ptr[static_cast<std::size_t>(j) + 1]; ++q) {
      s.values[static_cast<std::size_t>(q)] = r * s.a_val[static_cast<std::size_t>(q)];
    }
  }
  double beta[2] = {delta, 0.0};
  const SerialOpenMp serial;
  const int ok = cholmod_factorize_p(&s.f, beta, nullptr, 0, s.factor, &s.common);
  stats_.factor_seconds += clock.seconds();
  return ok != 0 && s.common.status == CHOLMOD_OK && s.factor->minor == s.factor->n;
}

void SupernodalNormalSolver::refreshColumns(std::span<const Index> cols) {
  Impl& s = *impl_;
  for (const Index j : cols) {
    const int lo = s.a_ptr[static_cast<std::size_t>(j)], hi = s.a_ptr[static_cast<std::size_t>(j) + 1];
    require(s.a->outerIndexPtr()[j] == lo && s.a->outerIndexPtr()[j + 1] == hi,
            "SupernodalNormalSolver::refreshColumns: the pattern of a column changed");
    std::memcpy(s.a_val.data() + lo, s.a->valuePtr() + lo, sizeof(double) * static_cast<std::size_t>(hi - lo));
  }
}

void SupernodalNormalSolver::solve(Vector& rhs) {
  const Stopwatch clock;
  Impl& s = *impl_;
  cholmod_dense b{};
  b.nrow = static_cast<std::size_t>(rhs.size());
  b.ncol = 1;
  b.nzmax = b.nrow;
  b.d = b.nrow;
  b.x = rhs.data();
  b.xtype = CHOLMOD_REAL;
  b.dtype = CHOLMOD_DOUBLE;
  const SerialOpenMp serial;
  const int ok = cholmod_solve2(CHOLMOD_A, s.factor, &b, nullptr, &s.x, nullptr, &s.y, &s.e, &s.common);
  require(ok != 0 && s.x != nullptr, "solveInteriorPoint: CHOLMOD solve failed");
  std::memcpy(rhs.data(), s.x->x, sizeof(double) * b.nrow);
  stats_.solve_seconds += clock.seconds();
}

}  // namespace safeset::detail
