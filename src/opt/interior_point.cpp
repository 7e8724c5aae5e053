// Structured primal-dual interior point method (opt/interior_point.hpp, docs/numerics.md §5.6).
//
// Internal program (after the presolve and scaling below):
//   min c^T v - sum_k w_k log v_k   s.t.  A v = b,  l <= v <= u,
// v = [structural variables that are not fixed; one slack per inequality row] (row i of an
// inequality becomes a_i^T x - s_i = 0 with row_lower_i <= s_i <= row_upper_i, so every
// constraint is an equality and every bound a variable bound). Iterates keep l < v < u
// strictly, so the bound slacks t_l = v - l, t_u = u - v need no residual of their own.
// KKT (Lagrangian c^T v + phi(v) - y^T (A v - b) - z_l^T (v - l) - z_u^T (u - v)):
//   c + grad phi - A^T y - z_l + z_u = 0,  A v = b,  t_l z_l = mu e,  t_u z_u = mu e.
// Newton step (Mehrotra 1992, "On the implementation of a primal-dual interior point method";
// Wright, "Primal-Dual Interior-Point Methods", ch. 10 for the bounded form):
//   D dv - A^T dy = f,  A dv = r_p,   D = hess phi + z_l/t_l + z_u/t_u + rho,
// reduced to the normal equations (A D^-1 A^T + delta I) dy = r_p - A D^-1 f, which
// StructuredNormalSolver factors block by block (interior_point_kkt.hpp).
//
// Regularisation. rho and delta are the primal and dual regularisations of the quasidefinite
// system [-D A^T; A delta I] (Friedlander & Orban 2012, "A primal-dual regularized interior-
// point method for convex quadratic programs"; Altman & Gondzio 1999): with the *original*
// residuals on the right-hand side the regularised step is a Newton step of the proximal-point
// subproblem around the current iterate, so the fixed point is still the solution of the
// program. rho makes the free variables (reachable-set centres and generators, defined by
// equality rows) contribute a_j a_j^T / rho instead of an undefined term; delta keeps M
// positive definite for dependent rows. See kPrimalReg below for the measured choice.
#include "safeset/opt/interior_point.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdio>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "interior_point_kkt.hpp"
#include "residual.hpp"
#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/opt/log_sum.hpp"
#include "safeset/opt/lp_solver.hpp"

namespace safeset {

namespace {

using detail::checkResidual;
using detail::formatNumber;

// The certificate checks of isFarkasCertificate / isUnboundedRay on a prebuilt matrix.
bool checkFarkas(const LinearProgram& lp, const SparseMatrix& a, const Eigen::Ref<const Vector>& y, double tol);
bool checkRay(const LinearProgram& lp, const SparseMatrix& a, const Eigen::Ref<const Vector>& d, bool maximize,
              std::span<const Term> log_terms, double tol);

// Primal regularisation rho (scaled units). Measured on the random LPs and block-angular LPs
// of tests/opt/test_interior_point.cpp (36 programs, many free variables): 1e-13 to 1e-4 all
// converged, in 245-250 iterations in total; 1e-2 took 372 and failed 8 programs (the proximal
// term dominates). 1e-8 sits in the middle of the flat range, about sqrt(eps), where the
// cancellation in (f + A^T dy) / rho for free variables costs ~1e-8 relative accuracy at most.
// On the (3.20) programs (free variables are most of the program) 1e-8 stalled: the MSD
// chain N = 10 still had a primal residual of 2e-9 after 43 iterations (theta = 1e8 on the
// free variables makes the normal matrix lose ~8 digits), 1e-6 converged in 27; so 1e-6.
constexpr double kPrimalReg = 1e-6;
// The proximal floor. For a variable without an active bound the dual residual after a step is
// rho dx: on a flat direction of the optimal face (an improvement of 1e-7 per unit that only a
// bound 90 units away stops) the iterate then drifts by |r_d| / rho per iteration and the dual
// residual stays at rho |dx| (the platoon (3.22) geometric-mean programs: 1.35e-7 relative at
// dx = 0.135 for 30 iterations, then Ipopt). Once the rows hold and the largest dual residual
// equals rho |dx| (within 2x) for kFloorIterations iterations, rho is cut by kPrimalRegCut,
// down to kMinPrimalReg; measured in docs/numerics.md §5.6.
constexpr double kPrimalRegCut = 100.0;
constexpr double kMinPrimalReg = 1e-10;
constexpr int kFloorIterations = 3;
// Dual regularisation delta; raised by kDualGrowth (up to kMaxDualReg) if a pivot fails.
constexpr double kDualReg = 1e-10;
constexpr double kMaxDualReg = 1e-2;
constexpr double kDualGrowth = 10.0;
constexpr double kDualDecay = 10.0;
// Growth of the iterates (relative to the cost or the start) after which they are tested as
// infeasibility / unboundedness certificates.
constexpr double kDivergence = 1e4;
// Iterative refinement of the Newton direction: at most this many extra solves, until the
// primal equation holds to kRefineFraction times the convergence tolerance.
constexpr int kMaxRefinements = 3;
constexpr double kRefineFraction = 0.01;
// Gondzio correctors per iteration, and how much longer a trial step they aim at.
constexpr int kMaxCorrectors = 2;
constexpr double kTrialStep = 0.2;
// Fraction of the step to the boundary.
constexpr double kStepFraction = 0.995;
// Stall test: iterations without halving max(relative residuals, gap), and the merit below
// which a stalled point is checked for acceptance.
constexpr int kStallIterations = 10;
// With the primal residual and the gap already converged, a dual residual that stopped halving
// is checked after this many iterations instead: the complementarity keeps shrinking meanwhile,
// and on (3.20) with log det (MSD N = 4, k_x0 = 15) the slacks underflowed to a non-finite
// step 5 iterations after the dual residual had stalled at 5e-9 (the primal regularisation
// rho dx of free variables the rows do not determine).
constexpr int kConvergedStallIterations = 2;
constexpr double kStallMerit = 1e-6;
// A stalled point that still fails the acceptance checks this many iterations after the merit
// last halved ends the solve (NumericalFailure), so that the fallback gets the time: the
// platoon (3.22) geometric-mean program (k_x0 = 10) sat at a dual residual of 9e-7 for 200
// iterations (~270 s) before Ipopt solved it.
constexpr int kGiveUpStallIterations = 30;
// After a cut of rho the iterates move along the directions the proximal term had held back
// (bounds become active, the gap rises for a while): the platoon (3.22) geometric mean, k_x0 = 6,
// took 73 iterations from the cut to acceptance (instead of a stall and 80 s of Ipopt).
constexpr int kGiveUpAfterCutIterations = 90;

// ---- Presolve and scaling --------------------------------------------------------------

struct Model {
  Index num_struct = 0;  // internal structural variables (the non-fixed columns)
  Index num_vars = 0;    // + slacks
  Index num_rows = 0;    // active rows
  SparseMatrix a;        // num_rows x num_vars, scaled
  Vector b, c, lo, up, logw;
  std::vector<char> linking;        // per active row
  std::vector<Index> var_col;       // structural internal variable -> column of lp
  std::vector<Index> row_orig;      // active row -> row of lp
  std::vector<Index> slack_row;     // slack (internal var - num_struct) -> active row
  Vector col_scale;                 // x_lp = col_scale * v  (structural)
  Vector row_scale;                 // (A_int v)_i = row_scale_i (A_lp x)_i
  std::vector<double> col_lower;    // lp's lower bounds with the log domain (x >= 0)
  std::vector<double> weights;      // log weight per column of lp (repeats summed)
  Index infeasible_row = -1;        // an empty row that excludes 0: its Farkas certificate
  double infeasible_sign = 0.0;
};

double powerOfTwo(double v) { return std::exp2(std::round(std::log2(v))); }

Model presolve(const LinearProgram& lp, const SparseMatrix& a, std::span<const Term> log_terms,
               double sigma, const InteriorPointOptions& options) {
  Model md;
  const Index n = lp.numVariables();
  const Index m = lp.numRows();
  md.weights.assign(static_cast<std::size_t>(n), 0.0);
  for (const Term& t : log_terms) md.weights[static_cast<std::size_t>(t.variable)] += t.coefficient;
  md.col_lower = lp.colLower();
  for (Index j = 0; j < n; ++j) {
    const auto k = static_cast<std::size_t>(j);
    if (md.weights[k] > 0.0) md.col_lower[k] = std::max(md.col_lower[k], 0.0);
  }
  // Fixed columns move into the row bounds.
  std::vector<Index> internal(static_cast<std::size_t>(n), -1);
  Vector shift = Vector::Zero(m);
  for (Index j = 0; j < n; ++j) {
    const auto k = static_cast<std::size_t>(j);
    if (md.col_lower[k] == lp.colUpper()[k]) {
      for (SparseMatrix::InnerIterator it(a, j); it; ++it) shift[it.row()] += it.value() * md.col_lower[k];
    } else {
      internal[k] = static_cast<Index>(md.var_col.size());
      md.var_col.push_back(j);
    }
  }
  md.num_struct = static_cast<Index>(md.var_col.size());
  std::vector<Index> count(static_cast<std::size_t>(m), 0);
  for (const Index j : md.var_col) {
    for (SparseMatrix::InnerIterator it(a, j); it; ++it) {
      if (it.value() != 0.0) ++count[static_cast<std::size_t>(it.row())];
    }
  }
  std::vector<Index> active(static_cast<std::size_t>(m), -1);
  std::vector<double> lower, upper;
  for (Index i = 0; i < m; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double rl = lp.rowLower()[k] - shift[i];
    const double ru = lp.rowUpper()[k] - shift[i];
    if (rl == -kInf && ru == kInf) continue;  // a free row constrains nothing
    if (count[k] == 0) {
      const double slack = options.residual_tolerance * (1.0 + std::abs(shift[i]));
      if (rl > slack || ru < -slack) {
        md.infeasible_row = i;
        md.infeasible_sign = rl > slack ? 1.0 : -1.0;
      }
      continue;
    }
    active[k] = static_cast<Index>(md.row_orig.size());
    md.row_orig.push_back(i);
    md.linking.push_back(lp.isLinking(i) ? 1 : 0);
    lower.push_back(rl);
    upper.push_back(ru);
  }
  md.num_rows = static_cast<Index>(md.row_orig.size());
  const Index ms = md.num_rows;
  // The internal matrix [A_active, -I_slack] in compressed columns, filled directly (the
  // columns of `a` are sorted and the active-row map is monotone; triplets would cost a sort
  // of every nonzero, seconds on the 20M-nonzero containment LPs).
  std::vector<char> is_slack_row(static_cast<std::size_t>(ms), 0);
  Index num_slacks = 0;
  for (Index i = 0; i < ms; ++i) {
    if (lower[static_cast<std::size_t>(i)] != upper[static_cast<std::size_t>(i)]) {
      is_slack_row[static_cast<std::size_t>(i)] = 1;
      md.slack_row.push_back(i);
      ++num_slacks;
    }
  }
  SparseMatrix as(ms, md.num_struct + num_slacks);
  {
    Index nnz = num_slacks;
    for (const Index j : md.var_col) {
      for (SparseMatrix::InnerIterator it(a, j); it; ++it) {
        if (active[static_cast<std::size_t>(it.row())] >= 0 && it.value() != 0.0) ++nnz;
      }
    }
    as.resizeNonZeros(nnz);
    int* outer = as.outerIndexPtr();
    int* inner = as.innerIndexPtr();
    double* value = as.valuePtr();
    Index q = 0;
    for (Index k = 0; k < md.num_struct; ++k) {
      outer[k] = static_cast<int>(q);
      for (SparseMatrix::InnerIterator it(a, md.var_col[static_cast<std::size_t>(k)]); it; ++it) {
        const Index r = active[static_cast<std::size_t>(it.row())];
        if (r < 0 || it.value() == 0.0) continue;
        inner[q] = static_cast<int>(r);
        value[q] = it.value();
        ++q;
      }
    }
    for (Index s = 0; s < num_slacks; ++s) {
      outer[md.num_struct + s] = static_cast<int>(q);
      inner[q] = static_cast<int>(md.slack_row[static_cast<std::size_t>(s)]);
      value[q] = -1.0;
      ++q;
    }
    outer[md.num_struct + num_slacks] = static_cast<int>(q);
  }
  // Ruiz equilibration (Ruiz 2001, "A scaling algorithm to equilibrate both rows and columns
  // norms in matrices"): divide rows and columns by the square root of their max entries,
  // a few sweeps; rounded to powers of two so scaling adds no rounding error.
  md.row_scale = Vector::Ones(ms);
  md.col_scale = Vector::Ones(md.num_struct);
  if (options.scaling && as.nonZeros() > 0) {
    Vector rmax(ms), cmax(md.num_struct);
    for (int pass = 0; pass < 8; ++pass) {
      rmax.setZero();
      cmax.setZero();
      for (Index k = 0; k < md.num_struct; ++k) {
        for (SparseMatrix::InnerIterator it(as, k); it; ++it) {
          const double v = std::abs(it.value()) * md.row_scale[it.row()] * md.col_scale[k];
          rmax[it.row()] = std::max(rmax[it.row()], v);
          cmax[k] = std::max(cmax[k], v);
        }
      }
      for (Index i = 0; i < ms; ++i) {
        if (rmax[i] > 0.0) md.row_scale[i] /= std::sqrt(rmax[i]);
      }
      for (Index k = 0; k < md.num_struct; ++k) {
        if (cmax[k] > 0.0) md.col_scale[k] /= std::sqrt(cmax[k]);
      }
    }
    for (Index i = 0; i < ms; ++i) md.row_scale[i] = powerOfTwo(md.row_scale[i]);
    for (Index k = 0; k < md.num_struct; ++k) md.col_scale[k] = powerOfTwo(md.col_scale[k]);
    for (Index k = 0; k < md.num_struct; ++k) {
      for (SparseMatrix::InnerIterator it(as, k); it; ++it) it.valueRef() *= md.row_scale[it.row()] * md.col_scale[k];
    }
  }
  // Internal variables: structural, then one slack per inequality row.
  md.num_vars = md.num_struct + num_slacks;
  const Index nv = md.num_vars;
  md.c = Vector::Zero(nv);
  md.lo.resize(nv);
  md.up.resize(nv);
  md.logw = Vector::Zero(nv);
  for (Index k = 0; k < md.num_struct; ++k) {
    const auto j = static_cast<std::size_t>(md.var_col[static_cast<std::size_t>(k)]);
    const double s = md.col_scale[k];
    md.c[k] = sigma * lp.cost()[j] * s;
    md.lo[k] = md.col_lower[j] / s;
    md.up[k] = lp.colUpper()[j] / s;
    md.logw[k] = md.weights[j];  // w log(s v) = w log v + const: the same form in v
  }
  md.b = Vector::Zero(ms);
  for (Index i = 0; i < ms; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (lower[k] == upper[k]) md.b[i] = md.row_scale[i] * lower[k];
  }
  for (Index s = 0; s < num_slacks; ++s) {
    const Index i = md.slack_row[static_cast<std::size_t>(s)];
    const auto k = static_cast<std::size_t>(i);
    md.lo[md.num_struct + s] = md.row_scale[i] * lower[k];
    md.up[md.num_struct + s] = md.row_scale[i] * upper[k];
  }
  md.a = std::move(as);
  return md;
}

// ---- Checks on the original data -----------------------------------------------------------

struct DualCheck {
  double max_abs = 0.0;
  double relative_gap = 0.0;
  bool accepted = true;
  Vector reduced;  // d = g - A^T y in the minimisation sense
};

// Dual certificate of the minimisation (as LpOptions' checkDual in lp_solver_clp.cpp): y_i > 0
// belongs to row_lower, < 0 to row_upper; d_j = g_j - (A^T y)_j with g the objective gradient,
// > 0 belongs to the lower bound (with the log domain), < 0 to the upper bound. Wrong-sign
// multipliers on infinite bounds are the dual residual; the gap is the difference of primal and
// dual objectives for an LP and the complementarity sum with log terms.
DualCheck checkDual(const LinearProgram& lp, const Model& md, const SparseMatrix& a, const Vector& x,
                    const Vector& activity, const Vector& y, double sigma, bool has_logs,
                    const Vector& log_det_gradient, double log_det_value, const InteriorPointOptions& options) {
  DualCheck check;
  const Index n = lp.numVariables();
  const Index m = lp.numRows();
  const Eigen::Map<const Vector> c(lp.cost().data(), n);
  Vector d = sigma * c;
  Vector scale = c.cwiseAbs();
  double primal = sigma * (c.dot(x) + lp.objectiveOffset()) - log_det_value;
  for (Index j = 0; j < n; ++j) {
    if (log_det_gradient.size() > 0) {  // w log det B enters like the log terms
      d[j] -= log_det_gradient[j];
      scale[j] += std::abs(log_det_gradient[j]);
    }
    const double w = md.weights[static_cast<std::size_t>(j)];
    if (w > 0.0) {
      d[j] -= w / x[j];
      scale[j] += w / x[j];
      primal -= w * std::log(x[j]);
    }
    for (SparseMatrix::InnerIterator it(a, j); it; ++it) {
      d[j] -= it.value() * y[it.row()];
      scale[j] += std::abs(it.value() * y[it.row()]);
    }
  }
  double dual = sigma * lp.objectiveOffset();
  double complementarity = 0.0;
  auto account = [&](double mult, double lower, double upper, double value, double term_scale) {
    double wrong = 0.0;
    if (mult > 0.0) {
      if (lower == -kInf) {
        wrong = mult;
      } else {
        dual += mult * lower;
        complementarity += mult * std::abs(value - lower);
      }
    } else if (mult < 0.0) {
      if (upper == kInf) {
        wrong = -mult;
      } else {
        dual += mult * upper;
        complementarity += -mult * std::abs(upper - value);
      }
    }
    check.max_abs = std::max(check.max_abs, wrong);
    if (!(wrong <= options.dual_tolerance * (1.0 + term_scale))) check.accepted = false;
  };
  for (Index j = 0; j < n; ++j) {
    const auto k = static_cast<std::size_t>(j);
    account(d[j], md.col_lower[k], lp.colUpper()[k], x[j], scale[j]);
  }
  for (Index i = 0; i < m; ++i) {
    const auto k = static_cast<std::size_t>(i);
    account(y[i], lp.rowLower()[k], lp.rowUpper()[k], activity[i], 0.0);
  }
  const double gap = has_logs ? complementarity : std::abs(primal - dual);
  check.relative_gap = gap / (1.0 + std::abs(primal));
  if (!(check.relative_gap <= options.gap_tolerance)) check.accepted = false;
  check.reduced = std::move(d);
  return check;
}

void validate(const LinearProgram& lp, std::span<const Term> log_terms, const LogDetTerm* log_det,
              const InteriorPointOptions& o) {
  if (log_det != nullptr) {
    const VariableBlock& b = log_det->sym_matrix;
    require(log_det->n >= 1, "solveInteriorPoint: the order of the log det matrix must be >= 1");
    require(std::isfinite(log_det->weight) && log_det->weight > 0.0,
            "solveInteriorPoint: the log det weight must be finite and > 0");
    require(b.size == log_det->n * (log_det->n + 1) / 2 && b.start >= 0 && b.start + b.size <= lp.numVariables(),
            "solveInteriorPoint: the log det block must hold n (n + 1) / 2 variables of the program");
    for (const Term& t : log_terms) {
      require(t.variable < b.start || t.variable >= b.start + b.size,
              "solveInteriorPoint: a log variable lies in the log det block");
    }
  }
  require(std::isfinite(o.tolerance) && o.tolerance > 0.0, "InteriorPointOptions::tolerance must be finite and > 0");
  require(o.max_iterations > 0, "InteriorPointOptions::max_iterations must be > 0");
  require(o.time_limit_seconds > 0.0, "InteriorPointOptions::time_limit_seconds must be > 0");
  require(std::isfinite(o.residual_tolerance) && o.residual_tolerance > 0.0,
          "InteriorPointOptions::residual_tolerance must be finite and > 0");
  require(std::isfinite(o.dual_tolerance) && o.dual_tolerance > 0.0,
          "InteriorPointOptions::dual_tolerance must be finite and > 0");
  require(std::isfinite(o.gap_tolerance) && o.gap_tolerance > 0.0,
          "InteriorPointOptions::gap_tolerance must be finite and > 0");
  require(std::isfinite(o.warm_start_shift) && o.warm_start_shift > 0.0 && o.warm_start_shift <= 0.5,
          "InteriorPointOptions::warm_start_shift must be in (0, 0.5]");
  require(o.dense_block_max_rows >= 0, "InteriorPointOptions::dense_block_max_rows must be >= 0");
  require(o.large_block_rows >= 0, "InteriorPointOptions::large_block_rows must be >= 0");
  require(o.threads >= 1, "InteriorPointOptions::threads must be >= 1");
  require(o.newton == InteriorPointNewton::Automatic || o.newton == InteriorPointNewton::Blocks ||
              o.newton == InteriorPointNewton::Supernodal || o.newton == InteriorPointNewton::Reduced,
          "InteriorPointOptions::newton is not a valid InteriorPointNewton");
  const Index n = lp.numVariables();
  require(o.initial_point.size() == 0 || o.initial_point.size() == n,
          "InteriorPointOptions::initial_point must be empty or have one entry per variable");
  require(o.initial_point.allFinite(), "InteriorPointOptions::initial_point holds NaN or Inf");
  require(o.initial_row_duals.size() == 0 || o.initial_row_duals.size() == lp.numRows(),
          "InteriorPointOptions::initial_row_duals must be empty or have one entry per row");
  require(o.initial_row_duals.allFinite(), "InteriorPointOptions::initial_row_duals holds NaN or Inf");
  std::vector<double> weights(static_cast<std::size_t>(n), 0.0);
  for (const Term& t : log_terms) {
    require(t.variable >= 0 && t.variable < n,
            "solveInteriorPoint: log variable index " + std::to_string(t.variable) + " out of range");
    require(std::isfinite(t.coefficient) && t.coefficient > 0.0,
            "solveInteriorPoint: weight of log variable " + std::to_string(t.variable) + " must be finite and > 0");
    require(lp.colUpper()[static_cast<std::size_t>(t.variable)] > 0.0,
            "solveInteriorPoint: log variable " + std::to_string(t.variable) + " has upper bound <= 0 (log undefined)");
  }
}

// ---- The Newton system ----------------------------------------------------------------------

// Automatic choice. The block analysis is always made (it gives the structure statistics and
// costs O(nonzeros)); CHOLMOD's analysis only when the block method's estimate is large
// enough to matter. Supernodal is taken when its predicted time is below the block method's:
// seconds per estimated flop, measured (one run each, docs/numerics.md §5.6) with the serial
// OpenBLAS of scripts/install-deps.sh: dense blocks (Eigen syrk + LLT) 1.3e-10 on the (3.20)
// program of the MSD chain N = 4; sparse blocks (Eigen SimplicialLLT, whose estimate counts
// 50 flops per nonzero and link) 4.8e-10 to 6.9e-10 on (3.15) with 100 generators, N = 3..5;
// CHOLMOD 1.0e-9 to 1.3e-9 per flop of its count on the same programs (small supernodes).
// Only the ratios matter.
constexpr double kAnalyseSupernodalFlops = 1e8;
constexpr double kDenseBlockSecondsPerFlop = 1.3e-10;
constexpr double kSparseBlockSecondsPerFlop = 5.5e-10;
constexpr double kSupernodalSecondsPerFlop = 1.0e-9;
constexpr double kReducedSecondsPerFlop = 3.0e-11;
// Below this estimate the other methods are fast anyway and Automatic keeps them (the random LPs
// of the tests: one small block, where the variable-space matrices of the reduced method are
// worse conditioned than the normal equations).
constexpr double kReducedMinFlops = 1e7;
// Above this estimate the accuracy of the reduced solves gave out before the optimum: (3.20) MSD
// N = 20 (3e10 flops) ran 24 of its iterations reduced, then every probe failed and the switch to
// Supernodal took longer than Supernodal alone; N = 10 (2e9) stays reduced to the end. Until the
// solves keep their accuracy (docs/numerics.md §5.6), larger programs keep Blocks/Supernodal.
constexpr double kReducedMaxFlops = 1e10;

double blocksPredictedSeconds(const InteriorPointStructure& st) {
  const double dense = st.block_flops - st.sparse_block_flops;
  return kDenseBlockSecondsPerFlop * dense + kSparseBlockSecondsPerFlop * st.sparse_block_flops;
}

// Blocks or Supernodal by their predicted times (or the one `o` forces); `st` carries the
// analyses made so far and is completed.
std::unique_ptr<detail::NormalSolver> makeFactorizingSolver(const SparseMatrix& a, const std::vector<char>& linking,
                                                            const InteriorPointOptions& o, InteriorPointStructure st,
                                                            std::unique_ptr<detail::StructuredNormalSolver> blocks) {
  const Stopwatch clock;
  const double earlier = st.analysis_seconds;
  if (!blocks) {
    blocks = std::make_unique<detail::StructuredNormalSolver>(a, linking, o);
    const double reduced_flops = st.reduced_flops;
    st = blocks->stats();
    st.reduced_flops = reduced_flops;
  }
  const bool empty = a.rows() == 0 || a.cols() == 0 || a.nonZeros() == 0;
  const bool analyse = !empty && (o.newton == InteriorPointNewton::Supernodal ||
                                  (o.newton != InteriorPointNewton::Blocks && st.block_flops > kAnalyseSupernodalFlops));
  if (!analyse) {
    st.analysis_seconds = earlier + clock.seconds();
    blocks->stats() = st;
    return blocks;
  }
  auto super = std::make_unique<detail::SupernodalNormalSolver>(a);
  st.supernodal_flops = super->stats().supernodal_flops;
  st.factor_nonzeros = super->stats().factor_nonzeros;
  st.analysis_seconds = earlier + clock.seconds();
  if (o.newton != InteriorPointNewton::Supernodal &&
      !(kSupernodalSecondsPerFlop * st.supernodal_flops < blocksPredictedSeconds(st))) {
    blocks->stats() = st;
    return blocks;
  }
  st.newton = InteriorPointNewton::Supernodal;
  super->stats() = st;
  return super;
}

// The reduced method with a safety net. Its solves lose accuracy as the weights spread (the
// active rows' y comes from a residual divided by a small d_i), so every factorisation is
// probed: r = M 1, and the backward error |M y - r| / (|r| + |A Theta A^T y|) of y after k = 0,
// 1, .. kMaxReducedRefinements steps of iterative refinement (y += solve(r - M y), two products
// with A each) must reach kReducedSolveTolerance for some k: then the refinement of the Newton
// direction that the interior point method makes itself converges, and the solves are used as
// they are (refining every solve here as well took 36 instead of 29 iterations on the (3.20)
// log det program of MSD N = 10, 17.2 s instead of 13.9 s). If none does, or the factorisation
// fails after its shifts, that
// iteration and every later one are factored and solved by the Blocks/Supernodal choice (built
// on first use). Measured on (3.20) MSD N = 10 (sum): the probe error grows from 1e-13 to 1e-4
// over the 24 iterations (CHOLMOD: 1e-15), with the iterates and objective of Supernodal; on
// N = 20 it grows past 1e-2 at iteration 24 and stays at 0.1-0.9 after, where stationary
// refinement and a CG preconditioned by the reduced solve both failed to converge; on the
// random LPs of the tests the broken solves had errors of order one.
constexpr double kReducedSolveTolerance = 1e-2;
constexpr int kMaxReducedRefinements = 3;

class ReducedWithFallback final : public detail::NormalSolver {
 public:
  ReducedWithFallback(const SparseMatrix& a, const std::vector<char>& linking, const InteriorPointOptions& o,
                      std::unique_ptr<detail::ReducedNormalSolver> reduced)
      : a_(a), linking_(linking), o_(o), reduced_(std::move(reduced)) {
    stats_ = reduced_->stats();
  }
  bool factor(const Vector& theta, double delta) override {
    theta_ = &theta;
    delta_ = delta;
    // Once a probe fails the iterates have reached weights the reduced solves cannot resolve
    // (MSD (3.20) N = 20: from iteration 24 on the error of every later probe was 0.1-0.9), so
    // the fallback keeps the rest of the solve.
    use_fallback_ = sticky_ || !reduced_->factor(theta, delta) || !probe();
    sticky_ = use_fallback_;
    syncStats();
    if (!use_fallback_) return true;
    if (!fallback_) {
      InteriorPointOptions other = o_;
      other.newton = InteriorPointNewton::Automatic;
      InteriorPointStructure st;
      st.reduced_flops = stats_.reduced_flops;
      fallback_ = makeFactorizingSolver(a_, linking_, other, st, nullptr);
    }
    ++fallback_factorizations_;
    const bool ok = fallback_->factor(theta, delta);
    syncStats();
    return ok;
  }
  void solve(Vector& rhs) override {
    if (use_fallback_) {
      fallback_->solve(rhs);
    } else {
      reduced_->solve(rhs);
    }
    syncStats();
  }
  void refreshColumns(std::span<const Index> cols) override {
    reduced_->refreshColumns(cols);
    if (fallback_) fallback_->refreshColumns(cols);
  }

 private:
  // y += solve(r - M y); returns the backward error of y before the step, |r - M y| /
  // (|r| + |A Theta A^T y|) in the max norm.
  double refine(const Vector& r, Vector& y) {
    work_ = theta_->cwiseProduct(a_.transpose() * y);
    Vector my = a_ * work_;
    const double scale = r.lpNorm<Eigen::Infinity>() + my.lpNorm<Eigen::Infinity>();
    my += delta_ * y;
    Vector res = r - my;
    const double error = res.lpNorm<Eigen::Infinity>() / std::max(scale, std::numeric_limits<double>::min());
    reduced_->solve(res);
    y += res;
    ++stats_.reduced_refinements;
    return error;
  }
  // Whether refinement with the current factorisation reaches the tolerance on r = M 1.
  bool probe() {
    const Index m = a_.rows();
    if (m == 0) return true;
    work_ = theta_->cwiseProduct(a_.transpose() * Vector::Ones(m));
    const Vector r = a_ * work_ + delta_ * Vector::Ones(m);
    Vector y = r;
    reduced_->solve(y);
    for (int k = 0; k <= kMaxReducedRefinements; ++k) {
      if (!y.allFinite()) return false;
      const double error = refine(r, y);
      if (!(error <= 1.0)) return false;  // diverging or non-finite
      if (error <= kReducedSolveTolerance) return true;
    }
    return false;
  }
  void syncStats() {
    const InteriorPointStructure& rs = reduced_->stats();
    stats_.block_seconds = rs.block_seconds;
    stats_.schur_seconds = rs.schur_seconds;
    stats_.solve_seconds = rs.solve_seconds;
    stats_.shifted_factorizations = rs.shifted_factorizations;
    stats_.fallback_factorizations = fallback_factorizations_;
    if (fallback_) {
      const InteriorPointStructure& fs = fallback_->stats();
      stats_.block_seconds += fs.block_seconds;
      stats_.schur_seconds += fs.schur_seconds;
      stats_.factor_seconds = fs.factor_seconds;
      stats_.solve_seconds += fs.solve_seconds;
    }
  }

  const SparseMatrix& a_;
  std::vector<char> linking_;
  InteriorPointOptions o_;
  std::unique_ptr<detail::ReducedNormalSolver> reduced_;
  std::unique_ptr<detail::NormalSolver> fallback_;
  const Vector* theta_ = nullptr;
  double delta_ = 0.0;
  bool use_fallback_ = false;
  bool sticky_ = false;
  Index fallback_factorizations_ = 0;
  Vector work_;
};

// The Newton method: Reduced when it applies and its prediction beats the block method's (and
// is small enough not to need CHOLMOD's analysis for a comparison) or beats both; else Blocks or
// Supernodal as before. Deterministic: a function of the pattern and the marks only.
std::unique_ptr<detail::NormalSolver> makeNormalSolver(const SparseMatrix& a, const std::vector<char>& linking,
                                                       const std::vector<char>& free_columns,
                                                       const InteriorPointOptions& o) {
  const Stopwatch clock;
  auto blocks = std::make_unique<detail::StructuredNormalSolver>(a, linking, o);
  InteriorPointStructure st = blocks->stats();
  const bool empty = a.rows() == 0 || a.cols() == 0 || a.nonZeros() == 0;
  std::unique_ptr<detail::ReducedNormalSolver> reduced;
  if (!empty && (o.newton == InteriorPointNewton::Reduced || o.newton == InteriorPointNewton::Automatic)) {
    reduced = std::make_unique<detail::ReducedNormalSolver>(a, linking, free_columns);
    if (reduced->applicable()) {
      st.reduced_flops = reduced->estimatedFlops();
    } else {
      reduced.reset();
    }
  }
  st.analysis_seconds = clock.seconds();
  const auto takeReduced = [&](const InteriorPointStructure& analysed) -> std::unique_ptr<detail::NormalSolver> {
    if (!reduced || !reduced->prepare()) return nullptr;
    InteriorPointStructure rs = reduced->stats();
    rs.block_flops = analysed.block_flops;
    rs.sparse_block_flops = analysed.sparse_block_flops;
    rs.supernodal_flops = analysed.supernodal_flops;
    rs.factor_nonzeros = analysed.factor_nonzeros;
    rs.analysis_seconds = clock.seconds();  // every analysis made, the reduced setup included
    reduced->stats() = rs;
    return std::make_unique<ReducedWithFallback>(a, linking, o, std::move(reduced));
  };
  const double reduced_seconds = reduced ? kReducedSecondsPerFlop * st.reduced_flops : kInf;
  const bool worth = st.reduced_flops >= kReducedMinFlops && st.reduced_flops <= kReducedMaxFlops;
  // CHOLMOD's analysis is skipped where Reduced wins clearly: it took 1 s of the 5 s of (3.20)
  // N = 10, and Supernodal was at most 5x faster than Blocks on any program measured.
  if (o.newton == InteriorPointNewton::Reduced ||
      (o.newton == InteriorPointNewton::Automatic && worth &&
       (st.block_flops <= kAnalyseSupernodalFlops ? reduced_seconds < blocksPredictedSeconds(st)
                                                  : reduced_seconds < 0.1 * blocksPredictedSeconds(st)))) {
    if (auto r = takeReduced(st)) return r;
  }
  if (o.newton == InteriorPointNewton::Reduced) reduced.reset();
  InteriorPointOptions other = o;
  if (other.newton == InteriorPointNewton::Reduced) other.newton = InteriorPointNewton::Automatic;
  auto chosen = makeFactorizingSolver(a, linking, other, st, std::move(blocks));
  const InteriorPointStructure& cs = chosen->stats();
  if (other.newton == InteriorPointNewton::Automatic && worth && reduced &&
      reduced_seconds < blocksPredictedSeconds(cs) &&
      (cs.supernodal_flops == 0.0 || reduced_seconds < kSupernodalSecondsPerFlop * cs.supernodal_flops)) {
    if (auto r = takeReduced(cs)) return r;
  }
  return chosen;
}

// ---- The iteration -----------------------------------------------------------------------

// (i, j), i <= j, of entry a of an upper triangle stored column by column (symmetricIndex).
std::pair<Index, Index> symmetricPosition(Index a) {
  auto j = static_cast<Index>((std::sqrt(8.0 * static_cast<double>(a) + 1.0) - 1.0) / 2.0);
  while (j * (j + 1) / 2 > a) --j;
  while ((j + 1) * (j + 2) / 2 <= a) ++j;
  return {a - j * (j + 1) / 2, j};
}

class Ipm {
 public:
  Ipm(const LinearProgram& lp, std::span<const Term> log_terms, const LogDetTerm* log_det,
      const InteriorPointOptions& options)
      : lp_(lp), logs_(log_terms), log_det_(log_det), o_(options), sigma_(options.maximize ? -1.0 : 1.0) {}

  InteriorPointSolution run();

 private:
  void boundSlacks();
  void residuals();
  void computeTheta();
  bool factor();
  void applyInverseD(const Vector& in, Vector& out);
  // The log det term (log_det_ != nullptr).
  void setupLogDet();
  Matrix groupMatrix(const Vector& v, bool direction) const;
  bool groupFactor();
  double maxDefiniteStep() const;
  void pushDefinite(double margin);
  double logDetAt(const Vector& x, Vector* gradient) const;
  double objectiveAt(const Vector& x, Vector* log_det_gradient) const;
  void direction(const Vector& rcl, const Vector& rcu, bool with_residuals = true);
  void stepLengths(double& ap, double& ad) const;
  void start();
  bool tryFarkas(const Vector& y_int);
  bool tryRay(const Vector& d_int);
  Vector originalX(const Vector& v) const;
  InteriorPointSolution finish(SolveStatus status, std::string message);

  const LinearProgram& lp_;
  std::span<const Term> logs_;
  const LogDetTerm* log_det_;
  const InteriorPointOptions& o_;
  double sigma_;
  SparseMatrix a_orig_;
  Model md_;
  std::unique_ptr<detail::NormalSolver> kkt_;
  Stopwatch clock_;
  double delta_ = kDualReg;
  bool has_logs_ = false;
  bool has_free_ = false;  // a variable without finite bounds or log term (theta = 1/rho)
  std::vector<Index> log_vars_;  // internal variables with a log term
  Index num_bounds_ = 0;
  // Iterate and workspaces (allocated once).
  Vector x_, y_, zl_, zu_, tl_, tu_, hl_, hu_;  // hl_/hu_: 1 where the bound is finite
  Vector rp_, rd_, theta_, f_, rhs_, res_, dx_, dy_, dzl_, dzu_, rcl_, rcu_, tmp_n_;
  Vector sx_, sy_, szl_, szu_;  // the direction before a centrality corrector
  // Log det term: phi(v) += -w log det B(v). B's entries that the presolve kept are the
  // internal variables group_ (entry group_entry_[k] of the upper triangle, symmetricIndex);
  // fixed entries are constants. Their block of D is dense (group_d_), so A D^-1 A^T gets
  // A_G D_GG^-1 A_G^T = U U^T with U = A_G L^-T, D_GG = L L^T: the normal solvers see U as the
  // values of the group's columns in kkt_a_ (pattern: every row any group column touches,
  // group_rows_) with theta = 1 there.
  std::vector<Index> group_;
  std::vector<Index> group_entry_;
  std::vector<Index> group_rows_;
  Matrix group_a_;        // A_G^T, dense (group x group_rows), scaled program
  Matrix group_d_;        // D_GG
  Eigen::LLT<Matrix> group_llt_;
  Vector group_in_;
  Matrix group_u_;        // U^T
  Matrix b_inverse_;      // B(x)^-1 at the current iterate (residuals())
  Eigen::LLT<Matrix> b_llt_;
  SparseMatrix kkt_a_;    // md_.a with the dense group pattern
  std::vector<char> kkt_linking_;
  Vector tmp2_n_;
  double mu_ = 0.0;
  double rho_ = kPrimalReg;  // primal regularisation, cut at a dual-residual stall (kPrimalRegCut)
  double b_norm_ = 0.0, c_norm_ = 0.0, x_start_norm_ = 0.0;
  InteriorPointSolution sol_;
};

// t_l = v - l, t_u = u - v where the bound is finite, 0 elsewhere (not inf * 0 = NaN).
void Ipm::boundSlacks() {
  for (Index k = 0; k < md_.num_vars; ++k) {
    tl_[k] = hl_[k] != 0.0 ? x_[k] - md_.lo[k] : 0.0;
    tu_[k] = hu_[k] != 0.0 ? md_.up[k] - x_[k] : 0.0;
  }
}

void Ipm::residuals() {
  // r_p = b - A v,  r_d = c + grad phi - A^T y - z_l + z_u.
  rp_ = md_.b;
  rp_.noalias() -= md_.a * x_;
  rd_ = md_.c - zl_ + zu_;
  rd_.noalias() -= md_.a.transpose() * y_;
  for (const Index k : log_vars_) rd_[k] -= md_.logw[k] / x_[k];
  if (log_det_ != nullptr) {
    // d(-w log det B)/dB_ij = -w tr(B^-1 E_ij), E_ij = e_i e_j^T + e_j e_i^T (i != j) or
    // e_i e_i^T; times the column scale for the internal variable.
    const Matrix b = groupMatrix(x_, false);
    b_llt_.compute(b);
    if (b_llt_.info() != Eigen::Success) {
      rd_.setConstant(std::numeric_limits<double>::quiet_NaN());
    } else {
      b_inverse_ = b_llt_.solve(Matrix::Identity(b.rows(), b.cols()));
      for (std::size_t g = 0; g < group_.size(); ++g) {
        const auto [i, j] = symmetricPosition(group_entry_[g]);
        const double tr = i == j ? b_inverse_(i, i) : 2.0 * b_inverse_(i, j);
        rd_[group_[g]] -= log_det_->weight * md_.col_scale[group_[g]] * tr;
      }
    }
  }
  boundSlacks();
  mu_ = num_bounds_ > 0 ? (tl_.dot(zl_) + tu_.dot(zu_)) / static_cast<double>(num_bounds_) : 0.0;
}

void Ipm::computeTheta() {
  for (Index k = 0; k < md_.num_vars; ++k) {
    double dk = rho_;
    if (hl_[k] != 0.0) dk += zl_[k] / tl_[k];
    if (hu_[k] != 0.0) dk += zu_[k] / tu_[k];
    if (has_logs_ && md_.logw[k] > 0.0) dk += md_.logw[k] / (x_[k] * x_[k]);
    theta_[k] = 1.0 / dk;
  }
  if (log_det_ == nullptr) return;
  // Hessian of -w log det B: w tr(C E_a C E_b), C = B^-1; with E_a = f_a (e_i e_j^T + e_j e_i^T),
  // f_a = 1/2 on the diagonal, 1 off it: 2 w f_a f_b (C_il C_jk + C_ik C_jl) for b = (k, l).
  const auto p = static_cast<Index>(group_.size());
  const double w = log_det_->weight;
  for (Index g = 0; g < p; ++g) {
    const auto [i, j] = symmetricPosition(group_entry_[static_cast<std::size_t>(g)]);
    const double fa = i == j ? 0.5 : 1.0;
    const double sa = md_.col_scale[group_[static_cast<std::size_t>(g)]];
    for (Index h = 0; h <= g; ++h) {
      const auto [k, l] = symmetricPosition(group_entry_[static_cast<std::size_t>(h)]);
      const double fb = k == l ? 0.5 : 1.0;
      const double sb = md_.col_scale[group_[static_cast<std::size_t>(h)]];
      const double hv = 2.0 * w * fa * fb * sa * sb *
                        (b_inverse_(i, l) * b_inverse_(j, k) + b_inverse_(i, k) * b_inverse_(j, l));
      group_d_(g, h) = hv;
      group_d_(h, g) = hv;
    }
    const Index v = group_[static_cast<std::size_t>(g)];
    group_d_(g, g) += 1.0 / theta_[v];
    theta_[v] = 1.0;  // the normal solvers read U in the group's columns
  }
}

// D^-1 in: the diagonal part, and the dense group block through its factorisation.
void Ipm::applyInverseD(const Vector& in, Vector& out) {
  out = theta_.cwiseProduct(in);
  if (log_det_ == nullptr) return;
  const auto p = static_cast<Index>(group_.size());
  for (Index g = 0; g < p; ++g) group_in_[g] = in[group_[static_cast<std::size_t>(g)]];
  group_llt_.solveInPlace(group_in_);
  for (Index g = 0; g < p; ++g) out[group_[static_cast<std::size_t>(g)]] = group_in_[g];
}

bool Ipm::factor() {
  // A raised delta is used only as long as it is needed: every iteration first tries a
  // kDualDecay times smaller one (down to kDualReg). A delta that stayed raised (1e-6) kept
  // the primal residual of the (3.20) programs at 3e-9 for 60 iterations.
  delta_ = std::max(kDualReg, delta_ / kDualDecay);
  if (log_det_ != nullptr && !groupFactor()) return false;
  while (!kkt_->factor(theta_, delta_)) {
    delta_ *= kDualGrowth;
    if (delta_ > kMaxDualReg) return false;
  }
  return true;
}

// Solves for (dx, dy, dzl, dzu) with the complementarity right-hand sides rcl = target - t_l
// z_l (- corrector), rcu likewise, for the current factorisation.
void Ipm::direction(const Vector& rcl, const Vector& rcu, bool with_residuals) {
  // f = -r_d + rcl / t_l - rcu / t_u (bounds that exist only). Without the residuals (a
  // centrality corrector) r_d and r_p count as 0.
  for (Index k = 0; k < md_.num_vars; ++k) {
    double fk = with_residuals ? -rd_[k] : 0.0;
    if (hl_[k] != 0.0) fk += rcl[k] / tl_[k];
    if (hu_[k] != 0.0) fk -= rcu[k] / tu_[k];
    f_[k] = fk;
  }
  applyInverseD(f_, tmp_n_);
  if (with_residuals) {
    rhs_ = rp_;
  } else {
    rhs_.setZero();
  }
  rhs_.noalias() -= md_.a * tmp_n_;
  kkt_->solve(rhs_);
  dy_ = rhs_;
  tmp2_n_ = f_;
  tmp2_n_.noalias() += md_.a.transpose() * dy_;
  applyInverseD(tmp2_n_, dx_);
  // Iterative refinement of the primal equation A dx = r_p. The dual equation D dx - A^T dy
  // = f holds by construction; A dx misses r_p by delta dy plus the rounding error of the
  // normal equations, whose condition grows like max theta / min theta (free variables have
  // theta = 1/rho). Without refinement the primal residual of the (3.20) programs stalled at
  // 1e-8 (relative) from iteration 7 on. Each step is one more solve with the factorisation;
  // only programs with free variables refine (the containment LPs have none, and the residual
  // products alone cost them 10-20 %).
  const double res_target = kRefineFraction * o_.tolerance * (1.0 + b_norm_);
  double res_norm = kInf;
  for (int step = 0; step < kMaxRefinements && has_free_ && md_.num_rows > 0; ++step) {
    if (with_residuals) {
      res_ = rp_;
    } else {
      res_.setZero();
    }
    res_.noalias() -= md_.a * dx_;
    const double norm = res_.lpNorm<Eigen::Infinity>();
    if (!(norm > res_target) || !(norm < 0.5 * res_norm)) break;
    res_norm = norm;
    kkt_->solve(res_);
    dy_ += res_;
    tmp2_n_.noalias() = md_.a.transpose() * res_;
    applyInverseD(tmp2_n_, tmp_n_);
    dx_ += tmp_n_;
  }
  for (Index k = 0; k < md_.num_vars; ++k) {
    dzl_[k] = hl_[k] != 0.0 ? (rcl[k] - zl_[k] * dx_[k]) / tl_[k] : 0.0;
    dzu_[k] = hu_[k] != 0.0 ? (rcu[k] + zu_[k] * dx_[k]) / tu_[k] : 0.0;
  }
}

void Ipm::stepLengths(double& ap, double& ad) const {
  ap = 1.0;
  ad = 1.0;
  for (Index k = 0; k < md_.num_vars; ++k) {
    if (hl_[k] != 0.0) {
      if (dx_[k] < 0.0) ap = std::min(ap, -tl_[k] / dx_[k]);
      if (dzl_[k] < 0.0) ad = std::min(ad, -zl_[k] / dzl_[k]);
    }
    if (hu_[k] != 0.0) {
      if (dx_[k] > 0.0) ap = std::min(ap, tu_[k] / dx_[k]);
      if (dzu_[k] < 0.0) ad = std::min(ad, -zu_[k] / dzu_[k]);
    }
  }
  if (log_det_ != nullptr) ap = std::min(ap, maxDefiniteStep());
}

// Starting point. Cold: the minimum-norm solution of A v = b and the least-squares duals of
// c (Mehrotra 1992, §7), both with the first factorisation (theta = 1), pushed into the
// interior of the bounds. Warm: the caller's point, pushed into the interior by
// warm_start_shift, with multipliers that make every complementarity product about the same.
void Ipm::start() {
  const Index nv = md_.num_vars;
  const bool warm = o_.initial_point.size() > 0;
  theta_.setOnes();
  if (log_det_ != nullptr) group_d_.setIdentity();
  // y~ = (A A^T)^-1 A c,  v~ = A^T (A A^T)^-1 b (0 if even the regularised A A^T failed).
  Vector v = Vector::Zero(nv);
  if (md_.num_rows > 0 && factor()) {
    rhs_ = md_.b;
    kkt_->solve(rhs_);
    v.noalias() = md_.a.transpose() * rhs_;
    rhs_.noalias() = md_.a * md_.c;
    kkt_->solve(rhs_);
    y_ = rhs_;
  }
  double shift_rel = 0.0;
  if (warm) {
    shift_rel = o_.warm_start_shift;
    for (Index k = 0; k < md_.num_struct; ++k) {
      v[k] = o_.initial_point[md_.var_col[static_cast<std::size_t>(k)]] / md_.col_scale[k];
    }
    // Slacks from the row activity of the given point without the fixed columns (they are
    // part of the internal row bounds).
    Vector xs = o_.initial_point;
    for (Index j = 0; j < lp_.numVariables(); ++j) {
      const auto k = static_cast<std::size_t>(j);
      if (md_.col_lower[k] == lp_.colUpper()[k]) xs[j] = 0.0;
    }
    const Vector act = a_orig_ * xs;
    for (std::size_t s = 0; s < md_.slack_row.size(); ++s) {
      const Index r = md_.slack_row[s];
      v[md_.num_struct + static_cast<Index>(s)] = md_.row_scale[r] * act[md_.row_orig[static_cast<std::size_t>(r)]];
    }
    if (o_.initial_row_duals.size() > 0) {
      for (Index i = 0; i < md_.num_rows; ++i) {
        y_[i] = sigma_ * o_.initial_row_duals[md_.row_orig[static_cast<std::size_t>(i)]] / md_.row_scale[i];
      }
    }
  }
  for (Index k = 0; k < nv; ++k) {
    const double l = md_.lo[k], u = md_.up[k];
    // Interior margin: 1 (scaled units) cold, warm_start_shift (1 + |v|) warm, at most half the box.
    double margin = warm ? shift_rel * (1.0 + std::abs(v[k])) : 1.0;
    if (hl_[k] != 0.0 && hu_[k] != 0.0) margin = std::min(margin, 0.5 * (u - l));
    if (hl_[k] != 0.0) v[k] = std::max(v[k], l + margin);
    if (hu_[k] != 0.0) v[k] = std::min(v[k], u - margin);
  }
  x_ = v;
  if (log_det_ != nullptr) {
    // B must start positive definite: cold, lambda_min(B) >= 1 (B = I from a zero point, as
    // the Ipopt form starts); warm, lambda_min >= warm_start_shift (1 + |lambda_max|).
    const Matrix b = groupMatrix(x_, false);
    const Eigen::SelfAdjointEigenSolver<Matrix> eig(b, Eigen::EigenvaluesOnly);
    const double margin = warm ? shift_rel * (1.0 + eig.eigenvalues().cwiseAbs().maxCoeff()) : 1.0;
    pushDefinite(margin);
  }
  boundSlacks();
  // Reduced costs of the estimated duals split onto the bounds.
  Vector d = md_.c;
  d.noalias() -= md_.a.transpose() * y_;
  for (const Index k : log_vars_) d[k] -= md_.logw[k] / x_[k];
  if (log_det_ != nullptr) {
    residuals();  // the log det gradient, in rd_ = c + grad phi - A^T y - z_l + z_u (z = 0 here)
    for (const Index g : group_) d[g] = rd_[g] + zl_[g] - zu_[g];
  }
  double dnorm = 0.0;
  for (Index k = 0; k < nv; ++k) dnorm = std::max(dnorm, std::abs(d[k]));
  const double mu0 = warm ? shift_rel * std::max(1.0, dnorm) : 1.0;
  for (Index k = 0; k < nv; ++k) {
    zl_[k] = 0.0;
    zu_[k] = 0.0;
    if (hl_[k] != 0.0) zl_[k] = std::max(d[k], 0.0) + mu0 / (warm ? tl_[k] : 1.0);
    if (hu_[k] != 0.0) zu_[k] = std::max(-d[k], 0.0) + mu0 / (warm ? tu_[k] : 1.0);
    if (!warm && hl_[k] != 0.0 && hu_[k] != 0.0) {
      zl_[k] = std::max(zl_[k], 1.0);
      zu_[k] = std::max(zu_[k], 1.0);
    }
  }
  delta_ = kDualReg;
}

Vector Ipm::originalX(const Vector& v) const {
  Vector x(lp_.numVariables());
  for (Index j = 0; j < lp_.numVariables(); ++j) x[j] = md_.col_lower[static_cast<std::size_t>(j)];
  for (Index k = 0; k < md_.num_struct; ++k) x[md_.var_col[static_cast<std::size_t>(k)]] = md_.col_scale[k] * v[k];
  return x;
}

bool Ipm::tryFarkas(const Vector& y_int) {
  Vector y = Vector::Zero(lp_.numRows());
  for (Index i = 0; i < md_.num_rows; ++i) y[md_.row_orig[static_cast<std::size_t>(i)]] = md_.row_scale[i] * y_int[i];
  const double s = y.lpNorm<Eigen::Infinity>();
  if (!(s > 0.0) || !std::isfinite(s)) return false;
  y /= s;
  if (!checkFarkas(lp_, a_orig_, y, o_.residual_tolerance)) return false;
  sol_.farkas = std::move(y);
  return true;
}

bool Ipm::tryRay(const Vector& d_int) {
  // With a log det term the ray test would need dB positive semidefinite as well; such
  // programs are bounded by the callers' construction (a set inside X), so no ray is claimed.
  if (log_det_ != nullptr) return false;
  Vector d = Vector::Zero(lp_.numVariables());
  for (Index k = 0; k < md_.num_struct; ++k) d[md_.var_col[static_cast<std::size_t>(k)]] = md_.col_scale[k] * d_int[k];
  const double s = d.lpNorm<Eigen::Infinity>();
  if (!(s > 0.0) || !std::isfinite(s)) return false;
  d /= s;
  if (!checkRay(lp_, a_orig_, d, o_.maximize, logs_, o_.residual_tolerance)) return false;
  sol_.ray = std::move(d);
  return true;
}

InteriorPointSolution Ipm::finish(SolveStatus status, std::string message) {
  SolveInfo& info = sol_.info;
  info.status = status;
  info.message = std::move(message);
  info.solve_seconds = clock_.seconds() - info.build_seconds;
  if (status == SolveStatus::Infeasible || status == SolveStatus::Unbounded) {
    sol_.x.resize(0);
    sol_.row_activity.resize(0);
    sol_.row_duals.resize(0);
    sol_.reduced_costs.resize(0);
  }
  if (kkt_) {
    sol_.structure = kkt_->stats();
    // Where the time went, for the result files and reports (one line, no newline).
    const InteriorPointStructure& st = sol_.structure;
    char where[256];
    std::snprintf(where, sizeof where,
                  " [%s Newton system, %lld blocks, %lld linking rows; analysis %.2f s, factorisations %.2f s, "
                  "solves %.2f s]",
                  st.newton == InteriorPointNewton::Supernodal ? "supernodal"
                  : st.newton == InteriorPointNewton::Reduced  ? "reduced"
                                                               : "block",
                  static_cast<long long>(st.num_blocks),
                  static_cast<long long>(st.num_linking_rows), st.analysis_seconds,
                  st.block_seconds + st.schur_seconds + st.factor_seconds, st.solve_seconds);
    info.message += where;
    if (st.newton == InteriorPointNewton::Reduced) {
      info.message.pop_back();
      info.message += "; " + std::to_string(st.reduced_refinements) + " refinements, " +
                      std::to_string(st.shifted_factorizations) + " shifted block factorisations, " +
                      std::to_string(st.fallback_factorizations) + " iterations by the fallback]";
    }
  }
  return std::move(sol_);
}

// ---- The log det term ------------------------------------------------------------------------

void Ipm::setupLogDet() {
  const Index n = lp_.numVariables();
  std::vector<Index> internal(static_cast<std::size_t>(n), -1);
  for (Index k = 0; k < md_.num_struct; ++k) internal[static_cast<std::size_t>(md_.var_col[static_cast<std::size_t>(k)])] = k;
  const VariableBlock& blk = log_det_->sym_matrix;
  for (Index a = 0; a < blk.size; ++a) {
    const Index k = internal[static_cast<std::size_t>(blk.start + a)];
    if (k < 0) continue;  // fixed by the bounds: a constant entry of B
    group_.push_back(k);
    group_entry_.push_back(a);
  }
  // Rows the group touches; they become linking rows of the normal solvers (the blocks method
  // then sees the group's columns in linking rows alone and adds U U^T to its Schur complement).
  std::vector<char> touched(static_cast<std::size_t>(md_.num_rows), 0);
  std::vector<char> in_group(static_cast<std::size_t>(md_.num_vars), 0);
  for (const Index g : group_) {
    in_group[static_cast<std::size_t>(g)] = 1;
    for (SparseMatrix::InnerIterator it(md_.a, g); it; ++it) touched[static_cast<std::size_t>(it.row())] = 1;
  }
  for (Index i = 0; i < md_.num_rows; ++i) {
    if (touched[static_cast<std::size_t>(i)] != 0) group_rows_.push_back(i);
  }
  const auto p = static_cast<Index>(group_.size());
  const auto r = static_cast<Index>(group_rows_.size());
  std::vector<Index> row_pos(static_cast<std::size_t>(md_.num_rows), -1);
  for (Index q = 0; q < r; ++q) row_pos[static_cast<std::size_t>(group_rows_[static_cast<std::size_t>(q)])] = q;
  group_a_ = Matrix::Zero(p, r);
  for (Index g = 0; g < p; ++g) {
    for (SparseMatrix::InnerIterator it(md_.a, group_[static_cast<std::size_t>(g)]); it; ++it) {
      group_a_(g, row_pos[static_cast<std::size_t>(it.row())]) = it.value();
    }
  }
  kkt_linking_ = md_.linking;
  for (const Index i : group_rows_) kkt_linking_[static_cast<std::size_t>(i)] = 1;
  // kkt_a_: md_.a with every group column dense over group_rows_ (explicit zeros kept).
  const Index nv = md_.num_vars;
  Index nnz = 0;
  for (Index k = 0; k < nv; ++k) nnz += in_group[static_cast<std::size_t>(k)] != 0 ? r : md_.a.outerIndexPtr()[k + 1] - md_.a.outerIndexPtr()[k];
  kkt_a_.resize(md_.num_rows, nv);
  kkt_a_.resizeNonZeros(nnz);
  int* outer = kkt_a_.outerIndexPtr();
  int* inner = kkt_a_.innerIndexPtr();
  double* value = kkt_a_.valuePtr();
  Index q = 0;
  for (Index k = 0; k < nv; ++k) {
    outer[k] = static_cast<int>(q);
    if (in_group[static_cast<std::size_t>(k)] != 0) {
      for (const Index i : group_rows_) {
        inner[q] = static_cast<int>(i);
        value[q++] = 0.0;
      }
    } else {
      for (SparseMatrix::InnerIterator it(md_.a, k); it; ++it) {
        inner[q] = static_cast<int>(it.row());
        value[q++] = it.value();
      }
    }
  }
  outer[nv] = static_cast<int>(q);
  group_d_ = Matrix::Identity(p, p);
  group_in_.setZero(p);
}

// B (original units) at the internal point v; with `direction`, the change of B along v
// (fixed entries contribute 0).
Matrix Ipm::groupMatrix(const Vector& v, bool direction) const {
  const Index n = log_det_->n;
  Matrix b = Matrix::Zero(n, n);
  if (!direction) {
    for (Index a = 0; a < log_det_->sym_matrix.size; ++a) {
      const auto [i, j] = symmetricPosition(a);
      b(i, j) = b(j, i) = md_.col_lower[static_cast<std::size_t>(log_det_->sym_matrix.start + a)];
    }
  }
  for (std::size_t g = 0; g < group_.size(); ++g) {
    const auto [i, j] = symmetricPosition(group_entry_[g]);
    b(i, j) = b(j, i) = md_.col_scale[group_[g]] * v[group_[g]];
  }
  return b;
}

// Factors D_GG and writes U = A_G L^-T into the group's columns of kkt_a_.
bool Ipm::groupFactor() {
  group_llt_.compute(group_d_);
  if (group_llt_.info() != Eigen::Success) return false;
  group_u_ = group_a_;
  group_llt_.matrixL().solveInPlace(group_u_);  // U^T = L^-1 A_G^T
  const auto r = static_cast<Index>(group_rows_.size());
  for (std::size_t g = 0; g < group_.size(); ++g) {
    double* col = kkt_a_.valuePtr() + kkt_a_.outerIndexPtr()[group_[g]];
    for (Index q = 0; q < r; ++q) col[q] = group_u_(static_cast<Index>(g), q);
  }
  kkt_->refreshColumns(group_);
  return true;
}

// Largest step along dx_ that keeps B positive definite: 1 / -lambda_min(L^-1 dB L^-T) with
// B = L L^T at the current iterate (kInf if dB does not decrease B in any direction).
double Ipm::maxDefiniteStep() const {
  if (b_llt_.info() != Eigen::Success) return 0.0;
  Matrix m = groupMatrix(dx_, true);
  b_llt_.matrixL().solveInPlace(m);
  Matrix mt = m.transpose();
  b_llt_.matrixL().solveInPlace(mt);
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(0.5 * (mt + mt.transpose()), Eigen::EigenvaluesOnly);
  const double lmin = eig.eigenvalues().minCoeff();
  return lmin < 0.0 ? -1.0 / lmin : kInf;
}

// Shifts B's free diagonal entries so that lambda_min(B) >= margin.
void Ipm::pushDefinite(double margin) {
  const Matrix b = groupMatrix(x_, false);
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(b, Eigen::EigenvaluesOnly);
  const double lmin = eig.eigenvalues().minCoeff();
  if (lmin >= margin) return;
  for (std::size_t g = 0; g < group_.size(); ++g) {
    const auto [i, j] = symmetricPosition(group_entry_[g]);
    if (i == j) x_[group_[g]] += (margin - lmin) / md_.col_scale[group_[g]];
  }
}

// w log det B at the original point x (-inf if B is not positive definite); with `gradient`,
// its gradient with respect to the program's variables.
double Ipm::logDetAt(const Vector& x, Vector* gradient) const {
  const Index n = log_det_->n;
  const VariableBlock& blk = log_det_->sym_matrix;
  Matrix b(n, n);
  for (Index a = 0; a < blk.size; ++a) {
    const auto [i, j] = symmetricPosition(a);
    b(i, j) = b(j, i) = x[blk.start + a];
  }
  const Eigen::LLT<Matrix> llt(b);
  if (llt.info() != Eigen::Success) return -kInf;
  const double w = log_det_->weight;
  if (gradient != nullptr) {
    const Matrix c = llt.solve(Matrix::Identity(n, n));
    gradient->setZero(lp_.numVariables());
    for (Index a = 0; a < blk.size; ++a) {
      const auto [i, j] = symmetricPosition(a);
      (*gradient)[blk.start + a] = w * (i == j ? c(i, i) : 2.0 * c(i, j));
    }
  }
  return 2.0 * w * llt.matrixLLT().diagonal().array().log().sum();
}

// The objective in the caller's sense at the original point x; with `log_det_gradient`, the
// gradient of w log det B (empty without a log det term).
double Ipm::objectiveAt(const Vector& x, Vector* log_det_gradient) const {
  const double sign = o_.maximize ? 1.0 : -1.0;
  double objective = lp_.objectiveOffset();
  for (Index j = 0; j < lp_.numVariables(); ++j) {
    const auto k = static_cast<std::size_t>(j);
    objective += lp_.cost()[k] * x[j];
    if (md_.weights[k] > 0.0) objective += sign * md_.weights[k] * std::log(x[j]);
  }
  if (log_det_ != nullptr) objective += sign * logDetAt(x, log_det_gradient);
  return objective;
}

InteriorPointSolution Ipm::run() {
  SolveInfo& info = sol_.info;
  info.solver = "structured-ipm";
  info.num_variables = lp_.numVariables();
  info.num_constraints = lp_.numRows();
  info.num_nonzeros = lp_.numNonzeros();
  a_orig_ = lp_.constraintMatrix();
  md_ = presolve(lp_, a_orig_, logs_, sigma_, o_);
  if (md_.infeasible_row >= 0) {
    Vector y = Vector::Zero(lp_.numRows());
    y[md_.infeasible_row] = md_.infeasible_sign;
    info.build_seconds = clock_.seconds();
    if (checkFarkas(lp_, a_orig_, y, o_.residual_tolerance)) {
      sol_.farkas = std::move(y);
      return finish(SolveStatus::Infeasible, "row " + std::to_string(md_.infeasible_row) +
                                                 " has no free variable and excludes its fixed value");
    }
  }
  const Index nv = md_.num_vars;
  for (Index k = 0; k < nv; ++k) {
    if (md_.logw[k] > 0.0) log_vars_.push_back(k);
  }
  has_logs_ = !log_vars_.empty() || log_det_ != nullptr;
  const Index m = md_.num_rows;
  hl_.resize(nv);
  hu_.resize(nv);
  for (Index k = 0; k < nv; ++k) {
    hl_[k] = md_.lo[k] > -kInf ? 1.0 : 0.0;
    hu_[k] = md_.up[k] < kInf ? 1.0 : 0.0;
    num_bounds_ += static_cast<Index>(hl_[k] + hu_[k]);
    if (hl_[k] == 0.0 && hu_[k] == 0.0 && md_.logw[k] == 0.0) has_free_ = true;
  }
  std::vector<char> free_columns;
  for (Index k = 0; k < nv; ++k) free_columns.push_back(hl_[k] == 0.0 && hu_[k] == 0.0 && md_.logw[k] == 0.0 ? 1 : 0);
  if (log_det_ != nullptr) {
    setupLogDet();
    kkt_ = makeNormalSolver(kkt_a_, kkt_linking_, free_columns, o_);
  } else {
    kkt_ = makeNormalSolver(md_.a, md_.linking, free_columns, o_);
  }
  for (Vector* v : {&x_, &zl_, &zu_, &tl_, &tu_, &rd_, &theta_, &f_, &dx_, &dzl_, &dzu_, &rcl_, &rcu_, &tmp_n_, &tmp2_n_, &sx_, &szl_, &szu_}) v->setZero(nv);
  for (Vector* v : {&y_, &rp_, &rhs_, &res_, &dy_, &sy_}) v->setZero(m);
  b_norm_ = md_.b.size() > 0 ? md_.b.lpNorm<Eigen::Infinity>() : 0.0;
  c_norm_ = md_.c.size() > 0 ? md_.c.lpNorm<Eigen::Infinity>() : 0.0;
  for (Index k = 0; k < nv; ++k) {  // finite bounds enter the primal scale like b
    if (hl_[k] != 0.0) b_norm_ = std::max(b_norm_, std::abs(md_.lo[k]));
    if (hu_[k] != 0.0) b_norm_ = std::max(b_norm_, std::abs(md_.up[k]));
  }
  info.build_seconds = clock_.seconds();

  start();
  x_start_norm_ = x_.size() > 0 ? x_.lpNorm<Eigen::Infinity>() : 0.0;
  double tol = o_.tolerance;
  int rejections = 0;
  double best_merit = kInf;
  int best_iter = 0;
  int improved_iter = 0;  // the last iteration that halved the merit
  int floor_iterations = 0;  // consecutive iterations at the proximal floor (kPrimalRegCut)
  std::string last;
  for (int iter = 0;; ++iter) {
    info.iterations = iter;
    residuals();
    const double pres = rp_.size() > 0 ? rp_.lpNorm<Eigen::Infinity>() / (1.0 + b_norm_) : 0.0;
    const double dres = rd_.size() > 0 ? rd_.lpNorm<Eigen::Infinity>() / (1.0 + c_norm_) : 0.0;
    double pobj = md_.c.dot(x_);
    const double gap = mu_ * static_cast<double>(num_bounds_) / (1.0 + std::abs(pobj));
    if (!x_.allFinite() || !y_.allFinite() || !std::isfinite(gap) || !std::isfinite(dres)) {
      return finish(SolveStatus::NumericalFailure, "non-finite iterate at iteration " + std::to_string(iter));
    }
    // The checks on the original data; on acceptance (or `keep`) the point becomes the answer.
    bool primal_ok = false, dual_ok = false;
    auto checkPoint = [&](bool keep) {
      const Vector x = originalX(x_);
      Vector activity;
      const detail::ResidualCheck primal = checkResidual(lp_, a_orig_, x, o_.residual_tolerance, activity);
      Vector y = Vector::Zero(lp_.numRows());
      for (Index i = 0; i < m; ++i) y[md_.row_orig[static_cast<std::size_t>(i)]] = md_.row_scale[i] * y_[i];
      Vector log_det_gradient;
      const double objective = objectiveAt(x, &log_det_gradient);
      const double log_det_value = log_det_ != nullptr ? logDetAt(x, nullptr) : 0.0;
      const DualCheck dual = checkDual(lp_, md_, a_orig_, x, activity, y, sigma_, has_logs_, log_det_gradient,
                                       log_det_value, o_);
      info.max_primal_residual = primal.max_abs;
      info.max_dual_residual = dual.max_abs;
      info.relative_gap = dual.relative_gap;
      primal_ok = primal.accepted;
      dual_ok = dual.accepted;
      if (!(primal_ok && dual_ok) && !keep) return false;
      info.objective = objective;
      sol_.x = x;
      sol_.row_activity = std::move(activity);
      sol_.row_duals = sigma_ * y;
      sol_.reduced_costs = sigma_ * dual.reduced;
      return primal_ok && dual_ok;
    };
    // Convergence: accept only after the checks on the original data.
    if (pres <= tol && dres <= tol && gap <= tol) {
      if (checkPoint(rejections >= 3)) return finish(SolveStatus::Optimal, "converged in " + std::to_string(iter) + " iterations");
      if (rejections >= 3) {
        std::string msg = "converged on the scaled program but rejected: primal residual ";
        msg += formatNumber(info.max_primal_residual);
        msg += ", dual ";
        msg += formatNumber(info.max_dual_residual);
        msg += ", gap ";
        msg += formatNumber(info.relative_gap);
        return finish(SolveStatus::NumericalFailure, msg);
      }
      ++rejections;
      tol *= 0.1;  // tighten and go on
    }
    // Stalls: the residuals can reach a rounding floor above the tolerance (the dual residual
    // of (3.15) with 100 generators, N = 6, stayed at 3e-9 relative for 150 iterations). A
    // point whose merit has not halved for kStallIterations iterations is checked on the
    // original data with the acceptance tolerances, like every other answer, and accepted if
    // it passes (the check runs at most once per stall period).
    const double merit = std::max({pres, dres, gap});
    if (merit < 0.5 * best_merit) {
      best_merit = merit;
      best_iter = iter;
      improved_iter = iter;
    } else if ((iter - best_iter >= kStallIterations && merit <= kStallMerit) ||
               (pres <= tol && gap <= tol && merit <= kStallMerit && iter - best_iter >= kConvergedStallIterations) ||
               iter >= o_.max_iterations) {
      best_iter = iter;
      if (merit <= kStallMerit && checkPoint(false)) {
        return finish(SolveStatus::Optimal, "accepted at iteration " + std::to_string(iter) +
                                                " (residuals stalled at " + formatNumber(pres) + " / " +
                                                formatNumber(dres) + ", gap " + formatNumber(gap) + ")");
      }
      if (merit <= kStallMerit &&
                 iter - improved_iter >= (rho_ < kPrimalReg ? kGiveUpAfterCutIterations : kGiveUpStallIterations) &&
                 iter < o_.max_iterations) {
        sol_.x = originalX(x_);
        info.max_primal_residual = maxPrimalResidual(lp_, sol_.x, &sol_.row_activity);
        info.objective = objectiveAt(sol_.x, nullptr);
        return finish(SolveStatus::NumericalFailure,
                      "stalled from iteration " + std::to_string(improved_iter) + " to " + std::to_string(iter) +
                          " at residuals " + formatNumber(pres) + " / " + formatNumber(dres) + ", gap " +
                          formatNumber(gap) + ", and the point fails the acceptance checks");
      }
    }
    auto lastPoint = [&] {
      sol_.x = originalX(x_);
      info.max_primal_residual = maxPrimalResidual(lp_, sol_.x, &sol_.row_activity);
      info.objective = objectiveAt(sol_.x, nullptr);
    };
    // Certificates: diverging duals while the rows stay violated suggest infeasibility,
    // diverging primal steps at a feasible point unboundedness; only checked candidates count.
    // The checks cost a product with the original matrix each, so they run only once the
    // iterates have grown by kDivergence (and on the last iteration).
    const double ynorm = y_.size() > 0 ? y_.lpNorm<Eigen::Infinity>() : 0.0;
    const double xnorm = x_.size() > 0 ? x_.lpNorm<Eigen::Infinity>() : 0.0;
    if (iter >= 3 && pres > tol && ynorm > kDivergence * (1.0 + c_norm_) && tryFarkas(y_)) {
      return finish(SolveStatus::Infeasible, "Farkas certificate from the dual iterate");
    }
    if (iter >= 3 && dres > tol && pres <= 1e-6 && xnorm > kDivergence * (1.0 + x_start_norm_) &&
        (tryRay(dx_) || tryRay(x_))) {
      return finish(SolveStatus::Unbounded, "recession direction from the primal iterate");
    }
    if (iter >= o_.max_iterations) {
      lastPoint();
      if (pres > tol && (tryFarkas(y_) || tryFarkas(dy_))) {
        return finish(SolveStatus::Infeasible, "Farkas certificate from the last iterate");
      }
      if (dres > tol && (tryRay(dx_) || tryRay(x_))) {
        if (checkResidual(lp_, a_orig_, sol_.x, o_.residual_tolerance, sol_.row_activity).accepted) {
          return finish(SolveStatus::Unbounded, "recession direction from the last iterate");
        }
        sol_.ray.resize(0);
      }
      return finish(SolveStatus::IterationLimit, "iteration limit, relative residuals " + formatNumber(pres) + " / " +
                                                     formatNumber(dres) + ", gap " + formatNumber(gap));
    }
    if (clock_.seconds() >= o_.time_limit_seconds) {
      lastPoint();
      return finish(SolveStatus::TimeLimit, "time limit after " + std::to_string(iter) + " iterations");
    }
    computeTheta();
    if (!factor()) {
      lastPoint();
      return finish(SolveStatus::NumericalFailure, "normal matrix not positive definite at iteration " + std::to_string(iter));
    }
    // Predictor (affine scaling).
    rcl_ = -tl_.cwiseProduct(zl_);
    rcu_ = -tu_.cwiseProduct(zu_);
    direction(rcl_, rcu_);
    double ap = 1.0, ad = 1.0;
    stepLengths(ap, ad);
    if (has_logs_) ap = ad = std::min(ap, ad);
    double sigma_c = 0.0;
    if (num_bounds_ > 0 && mu_ > 0.0) {
      double mu_aff = 0.0;
      for (Index k = 0; k < nv; ++k) {
        if (hl_[k] != 0.0) mu_aff += (tl_[k] + ap * dx_[k]) * (zl_[k] + ad * dzl_[k]);
        if (hu_[k] != 0.0) mu_aff += (tu_[k] - ap * dx_[k]) * (zu_[k] + ad * dzu_[k]);
      }
      mu_aff /= static_cast<double>(num_bounds_);
      sigma_c = std::clamp(std::pow(mu_aff / mu_, 3.0), 0.0, 1.0);
    }
    // Corrector: centring sigma mu and the second-order term of the predictor.
    const double target = sigma_c * mu_;
    for (Index k = 0; k < nv; ++k) {
      rcl_[k] = hl_[k] != 0.0 ? target - tl_[k] * zl_[k] - dx_[k] * dzl_[k] : 0.0;
      rcu_[k] = hu_[k] != 0.0 ? target - tu_[k] * zu_[k] + dx_[k] * dzu_[k] : 0.0;
    }
    direction(rcl_, rcu_);
    stepLengths(ap, ad);
    if (has_logs_) ap = ad = std::min(ap, ad);
    // Gondzio's multiple centrality correctors (Gondzio 1996, "Multiple centrality corrections
    // in a primal-dual method for linear programming"; Colombo & Gondzio 2008): aim at a longer
    // trial step and push the complementarity products of that trial point back into
    // [0.1, 10] sigma mu. A corrector costs one solve with the existing factorisation (cheap
    // next to the block factorisations) and is kept only if it lengthens the step.
    for (int corr = 0; corr < kMaxCorrectors && num_bounds_ > 0 && std::min(ap, ad) < 1.0; ++corr) {
      const double tp = std::min(1.0, ap + kTrialStep), td = std::min(1.0, ad + kTrialStep);
      const double lo = 0.1 * target, hi = 10.0 * target;
      for (Index k = 0; k < nv; ++k) {
        rcl_[k] = 0.0;
        rcu_[k] = 0.0;
        if (hl_[k] != 0.0) {
          const double v = (tl_[k] + tp * dx_[k]) * (zl_[k] + td * dzl_[k]);
          rcl_[k] = v < lo ? lo - v : (v > hi ? std::max(hi - v, -hi) : 0.0);
        }
        if (hu_[k] != 0.0) {
          const double v = (tu_[k] - tp * dx_[k]) * (zu_[k] + td * dzu_[k]);
          rcu_[k] = v < lo ? lo - v : (v > hi ? std::max(hi - v, -hi) : 0.0);
        }
      }
      sx_ = dx_;
      sy_ = dy_;
      szl_ = dzl_;
      szu_ = dzu_;
      direction(rcl_, rcu_, false);
      dx_ += sx_;
      dy_ += sy_;
      dzl_ += szl_;
      dzu_ += szu_;
      double ap2 = 1.0, ad2 = 1.0;
      stepLengths(ap2, ad2);
      if (has_logs_) ap2 = ad2 = std::min(ap2, ad2);
      if (ap2 + ad2 < 1.01 * (ap + ad)) {  // no gain: keep the previous direction
        dx_.swap(sx_);
        dy_.swap(sy_);
        dzl_.swap(szl_);
        dzu_.swap(szu_);
        break;
      }
      ap = ap2;
      ad = ad2;
    }
    ap = std::min(1.0, kStepFraction * ap);
    ad = std::min(1.0, kStepFraction * ad);
    // The proximal floor (kPrimalRegCut): with the rows satisfied, the largest dual residual
    // sits on a variable whose residual is rho dx, i.e. the step is limited by rho alone.
    if (pres <= tol && dres > tol && rho_ > kMinPrimalReg && rd_.size() > 0) {
      Index k = 0;
      const double r = rd_.cwiseAbs().maxCoeff(&k);
      const double floor = rho_ * std::abs(dx_[k]);
      floor_iterations = r <= 2.0 * floor && r >= 0.5 * floor ? floor_iterations + 1 : 0;
      if (floor_iterations >= kFloorIterations) {
        rho_ = std::max(kMinPrimalReg, rho_ / kPrimalRegCut);
        floor_iterations = 0;
        improved_iter = iter;  // the give-up count starts again at the cut
      }
    } else {
      floor_iterations = 0;
    }
    x_.noalias() += ap * dx_;
    y_.noalias() += ad * dy_;
    zl_.noalias() += ad * dzl_;
    zu_.noalias() += ad * dzu_;
  }
}

}  // namespace

InteriorPointSolution solveInteriorPoint(const LinearProgram& lp, std::span<const Term> log_terms,
                                         const InteriorPointOptions& options) {
  validate(lp, log_terms, nullptr, options);
  Ipm ipm(lp, log_terms, nullptr, options);
  return ipm.run();
}

InteriorPointSolution solveInteriorPoint(const LinearProgram& lp, std::span<const Term> log_terms,
                                         const LogDetTerm& log_det, const InteriorPointOptions& options) {
  validate(lp, log_terms, &log_det, options);
  Ipm ipm(lp, log_terms, &log_det, options);
  return ipm.run();
}

// ---- Certificates ----------------------------------------------------------------------------

bool isFarkasCertificate(const LinearProgram& lp, const Eigen::Ref<const Vector>& y_in, double tol) {
  require(y_in.size() == lp.numRows(), "isFarkasCertificate: y has " + std::to_string(y_in.size()) +
                                           " entries, the program " + std::to_string(lp.numRows()) + " rows");
  return checkFarkas(lp, lp.constraintMatrix(), y_in, tol);
}

bool isUnboundedRay(const LinearProgram& lp, const Eigen::Ref<const Vector>& d_in, bool maximize,
                    std::span<const Term> log_terms, double tol) {
  require(d_in.size() == lp.numVariables(), "isUnboundedRay: d has " + std::to_string(d_in.size()) +
                                                " entries, the program " + std::to_string(lp.numVariables()) +
                                                " variables");
  return checkRay(lp, lp.constraintMatrix(), d_in, maximize, log_terms, tol);
}

namespace {

bool checkFarkas(const LinearProgram& lp, const SparseMatrix& a, const Eigen::Ref<const Vector>& y_in, double tol) {
  if (!y_in.allFinite() || !(tol >= 0.0)) return false;
  const double s = y_in.size() > 0 ? y_in.lpNorm<Eigen::Infinity>() : 0.0;
  if (!(s > 0.0)) return false;
  Vector y = y_in / s;
  // Lower bound of y^T A x from the rows; drop tiny multipliers on infinite row bounds.
  double row_bound = 0.0, row_mag = 0.0;
  for (Index i = 0; i < lp.numRows(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (y[i] > 0.0) {
      if (lp.rowLower()[k] == -kInf) {
        if (y[i] > tol) return false;
        y[i] = 0.0;
      } else {
        row_bound += y[i] * lp.rowLower()[k];
        row_mag += std::abs(y[i] * lp.rowLower()[k]);
      }
    } else if (y[i] < 0.0) {
      if (lp.rowUpper()[k] == kInf) {
        if (-y[i] > tol) return false;
        y[i] = 0.0;
      } else {
        row_bound += y[i] * lp.rowUpper()[k];
        row_mag += std::abs(y[i] * lp.rowUpper()[k]);
      }
    }
  }
  // Upper bound of g^T x over the bounds, g = A^T y.
  double col_bound = 0.0, col_mag = 0.0;
  for (Index j = 0; j < lp.numVariables(); ++j) {
    const auto k = static_cast<std::size_t>(j);
    double g = 0.0, scale = 0.0;
    for (SparseMatrix::InnerIterator it(a, j); it; ++it) {
      g += it.value() * y[it.row()];
      scale += std::abs(it.value() * y[it.row()]);
    }
    if (g > 0.0) {
      if (lp.colUpper()[k] == kInf) {
        if (g > tol * (1.0 + scale)) return false;
      } else {
        col_bound += g * lp.colUpper()[k];
        col_mag += std::abs(g * lp.colUpper()[k]);
      }
    } else if (g < 0.0) {
      if (lp.colLower()[k] == -kInf) {
        if (-g > tol * (1.0 + scale)) return false;
      } else {
        col_bound += g * lp.colLower()[k];
        col_mag += std::abs(g * lp.colLower()[k]);
      }
    }
  }
  return row_bound - col_bound > tol * (1.0 + row_mag + col_mag);
}

bool checkRay(const LinearProgram& lp, const SparseMatrix& a, const Eigen::Ref<const Vector>& d_in, bool maximize,
              std::span<const Term> log_terms, double tol) {
  if (!d_in.allFinite() || !(tol >= 0.0)) return false;
  const double s = d_in.size() > 0 ? d_in.lpNorm<Eigen::Infinity>() : 0.0;
  if (!(s > 0.0)) return false;
  const Vector d = d_in / s;
  std::vector<double> lower = lp.colLower();
  for (const Term& t : log_terms) {
    if (t.variable < 0 || t.variable >= lp.numVariables()) return false;
    lower[static_cast<std::size_t>(t.variable)] = std::max(lower[static_cast<std::size_t>(t.variable)], 0.0);
  }
  for (Index j = 0; j < lp.numVariables(); ++j) {
    const auto k = static_cast<std::size_t>(j);
    if (lower[k] > -kInf && d[j] < -tol) return false;
    if (lp.colUpper()[k] < kInf && d[j] > tol) return false;
  }
  Vector ad = Vector::Zero(lp.numRows()), mag = Vector::Ones(lp.numRows());
  for (Index j = 0; j < lp.numVariables(); ++j) {
    for (SparseMatrix::InnerIterator it(a, j); it; ++it) {
      ad[it.row()] += it.value() * d[j];
      mag[it.row()] += std::abs(it.value() * d[j]);
    }
  }
  for (Index i = 0; i < lp.numRows(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (lp.rowLower()[k] > -kInf && ad[i] < -tol * mag[i]) return false;
    if (lp.rowUpper()[k] < kInf && ad[i] > tol * mag[i]) return false;
  }
  const double sign = maximize ? -1.0 : 1.0;
  double slope = 0.0, slope_mag = 1.0;
  for (Index j = 0; j < lp.numVariables(); ++j) {
    slope += sign * lp.cost()[static_cast<std::size_t>(j)] * d[j];
    slope_mag += std::abs(lp.cost()[static_cast<std::size_t>(j)] * d[j]);
  }
  if (slope < -tol * slope_mag) return true;
  if (slope > tol * slope_mag) return false;
  for (const Term& t : log_terms) {
    if (t.coefficient > 0.0 && d[t.variable] > tol) return true;  // log x_v -> inf at no linear cost
  }
  return false;
}

}  // namespace

}  // namespace safeset
