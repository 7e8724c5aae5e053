// Goldfarb–Idnani dual active-set method for strictly convex QPs (docs/numerics.md §5.5;
// D. Goldfarb, A. Idnani, "A numerically stable dual method for solving strictly convex
// quadratic programs", Math. Programming 27, 1983).
//
// Every constraint is held as n^T x >= b (an equality as n^T x = b) with a unit normal: a row
// a^T x >= l has n = a / |a|, b = l / |a|, its upper side n = -a / |a|, b = -u / |a|, a bound
// x_i >= lo_i n = e_i, x_i <= hi_i n = -e_i. Unit normals make "most violated" a distance and
// the tolerance scale-free. With H = L L^T, J = L^-T and the active normals N (n × q), the
// method keeps the QR factorisation
//   J^T N = Q [R; 0],   Jhat = J Q = [J1 J2]   (R upper triangular q × q),
// which gives the two operators of the paper without forming either:
//   H^-1 (I - N N*) = J2 J2^T   (the primal step direction for a new constraint),
//   N* = (N^T H^-1 N)^-1 N^T H^-1 = R^-1 J1^T   (the change of the active multipliers).
// Adding a constraint with d = Jhat^T n_p maps d(q:) onto d(q) by an orthogonal transformation
// of Jhat's columns q.. (Givens rotations for sparse d, else one Householder reflection; the
// sign of R's new diagonal entry is immaterial) and appends d(0:q+1) to R as its new column; dropping one deletes its
// column of R and restores the triangle by rotations of R's rows (and Jhat's columns).
//
// An iteration for the chosen violated constraint p (s_p = n_p^T x - b_p < 0), d = Jhat^T n_p:
//   z = J2 d2 (primal direction), r = R^-1 d1 (active multipliers move by -t r, u_p by +t),
//   t1 = min over active inequalities with r_i > 0 of u_i / r_i (the first multiplier to reach 0),
//   t2 = -s_p / z^T n_p = -s_p / |d2|^2 (p becomes active; infinite if n_p depends on N).
// Both infinite: n_p is a nonnegative combination of the negated active inequality normals and
// of equality normals, and p is violated: the QP is infeasible. t = t2: p joins the active set.
// t = t1: the blocking constraint leaves it and the iteration repeats with the same p.
#include "safeset/opt/dense_qp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"

namespace safeset {

namespace {

using Clock = std::chrono::steady_clock;
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// setup(): |H_ij - H_ji| above this times max |H| is not symmetric.
constexpr double kSymmetryTolerance = 1e-10;
/// setup(): a Cholesky pivot L_ii^2 at most this times max H_ii is not positive definite.
constexpr double kDefinitenessTolerance = 1e-14;
/// A normal depends linearly on the active ones if the part of J^T n outside their span,
/// |d2|, is at most this times |J^T n| (the sine of the angle in the metric of H^-1). Rounding
/// of exactly dependent normals stays near n · 1e-16; between that and 1e-10 the new diagonal
/// entry of R would make the multipliers of the next steps unreliable.
constexpr double kDependenceTolerance = 1e-10;
/// add(): Givens rotations (one pass over two columns of Ĵ per nonzero) when at most one in
/// this many trailing entries of Ĵ^T n is nonzero, else a Householder reflection (two passes
/// over all trailing columns).
constexpr Index kGivensShare = 3;

/// Applies the rotation [c s; -s c] to columns i and j of m:
///   col_i <- c col_i + s col_j,   col_j <- c col_j - s col_i.
void rotateColumns(Matrix& m, Index i, Index j, double c, double s) {
  double* a = m.col(i).data();
  double* b = m.col(j).data();
  const Index rows = m.rows();
  for (Index k = 0; k < rows; ++k) {
    const double ak = a[k];
    const double bk = b[k];
    a[k] = c * ak + s * bk;
    b[k] = c * bk - s * ak;
  }
}

/// c, s with [c s; -s c] [a; b] = [h; 0], h = |(a, b)|; returns h. Requires (a, b) != 0. No
/// std::hypot (several times slower): the entries rotated are those of J^T n for unit normals
/// n and of R, bounded by |J| = 1 / sqrt(lambda_min(H)), far from overflow.
double givens(double a, double b, double& c, double& s) {
  const double h = std::sqrt(a * a + b * b);
  const double inverse = 1.0 / h;
  c = a * inverse;
  s = b * inverse;
  return h;
}

/// No NaN or infinite entry: x * 0 is 0 exactly for finite x and NaN otherwise, and the sum
/// vectorises (Eigen's allFinite is an early-exit loop, measured a quarter of a small solve).
template <typename Derived>
bool isFinite(const Eigen::DenseBase<Derived>& m) {
  return (m.derived().array() * 0.0).sum() == 0.0;
}

/// Euclidean row norms, column by column (contiguous in the column-major matrices).
void rowNorms(const Matrix& m, Vector& norms) {
  norms.setZero(m.rows());
  for (Index j = 0; j < m.cols(); ++j) norms += m.col(j).cwiseAbs2();
  norms = norms.cwiseSqrt();
}

/// Rows of ineq_matrix are grouped into blocks over the union of their nonzero columns while
/// the block's area stays within this factor of the rows' own nonzero ranges (plus
/// kBlockSlack entries): a block costs one matrix-vector product, a zero entry in it one
/// wasted multiplication.
constexpr double kBlockWaste = 1.25;
constexpr double kBlockSlack = 64.0;

std::string sizeText(Index rows, Index cols) {
  return std::to_string(rows) + " × " + std::to_string(cols);
}

}  // namespace

struct DenseQpSolver::Workspace {
  /// One active constraint: its id (see below), side (+1: lower side or equality, -1: upper
  /// side) and whether it is an equality (never dropped, multiplier of any sign).
  struct Entry {
    Index id = 0;
    double sign = 1.0;
    bool equality = false;
  };
  /// Per constraint id: not active (a candidate), active at a side, or never a candidate
  /// (a linearly dependent equality, or a zero row).
  static constexpr signed char kInactive = 0;
  static constexpr signed char kExcluded = 2;

  /// Consecutive rows of ineq_matrix whose nonzeros lie in the columns [col, col + cols): their
  /// activity is that block times x.segment(col, cols) (rows outside every block are zero).
  struct RowBlock {
    Index row = 0;
    Index rows = 0;
    Index col = 0;
    Index cols = 0;
  };

  // Set by setup().
  Index n = 0;
  Matrix hessian;   // as the caller gave it, to recognise it in solve()
  Matrix j_factor;  // J = L^-T (upper triangular)

  // Set by setupMatrices(): the fixed constraint matrices and everything that depends on them
  // alone (norms, column ranges, the factorisation after the rows of eq_matrix, which always
  // enter first and in order, so a solve starts from a copy of it).
  bool fixed = false;
  Matrix fixed_eq, fixed_ineq;
  Vector fixed_eq_norm, fixed_ineq_norm, fixed_ineq_inverse_norm;
  std::vector<Index> fixed_row_first, fixed_row_end;  // nonzero columns [first, end) per row
  std::vector<RowBlock> fixed_blocks;
  RowMajorMatrix fixed_ineq_rows;  // fixed_ineq by rows, for the candidates' dot products
  // setup(matrices, left, right): A_in = left · right; the activities are left (right x), with
  // right's rows in blocks over their nonzero columns and left in compressed rows.
  bool row_factors = false;
  Matrix factor_left, factor_right;
  std::vector<RowBlock> left_blocks, right_blocks;
  Vector factor_image;  // right x
  Matrix eq_j_hat, eq_r;
  std::vector<Entry> eq_active;
  std::vector<Index> eq_dependent;

  // The problem being solved (valid during run()). Constraint ids: [0, me) rows of eq_matrix,
  // [me, me + mi) rows of ineq_matrix, [me + mi, me + mi + n) variable bounds.
  const DenseQp* qp = nullptr;
  const Matrix* eq_m = nullptr;    // qp->eq_matrix or fixed_eq
  const Matrix* ineq_m = nullptr;  // qp->ineq_matrix or fixed_ineq
  const std::vector<RowBlock>* blocks = nullptr;  // fixed_blocks or all_rows
  std::vector<RowBlock> all_rows;                 // one block: every row, every column
  bool ranged = false;                            // fixed_row_first / fixed_row_end apply
  Index me = 0;
  Index mi = 0;
  bool has_lower = false;
  bool has_upper = false;
  Vector eq_norm, ineq_norm;  // Euclidean norms of the rows
  Vector ineq_inverse_norm;   // 1 / ineq_norm (the violation scan multiplies)

  // Iteration state.
  Matrix j_hat;               // J Q
  Matrix r;                   // R in the leading q × q upper triangle
  std::vector<Entry> active;  // the q active constraints, in the column order of R
  Index q = 0;
  Vector u;  // multipliers of the active constraints (leading q), for the unit normals
  Vector x, x0, d, z, step, work;
  Vector reflector, reflected;  // add(): v of the Householder reflection and Ĵ v
  Vector activity;  // ineq_matrix * x, valid while activity_current
  bool activity_current = false;
  std::vector<Entry> candidates;  // violated at the last full scan (mostViolated)
  std::vector<signed char> side;  // per constraint id: kInactive, +1 / -1 (active), kExcluded
  std::vector<Index> dependent_equalities;

  void setup(const Eigen::Ref<const Matrix>& h);
  void setupMatrices(const Matrix& eq, const Matrix& ineq);
  /// Nonzero column range [first, end) of every row of m and the blocks of consecutive rows
  /// over the union of their ranges (a zero row: range [0, 0), in no block).
  static void rowBlocks(const Matrix& m, std::vector<Index>& first_of, std::vector<Index>& end_of,
                        std::vector<RowBlock>& blocks);
  void setupFactors(const Matrix& left, const Matrix& right);
  void run(const DenseQp& problem, const DenseQpOptions& options, Clock::time_point deadline,
           DenseQpSolution& solution);

  [[nodiscard]] Index numConstraints() const { return me + mi + n; }
  [[nodiscard]] bool isEqRow(Index id) const { return id < me; }
  [[nodiscard]] bool isIneqRow(Index id) const { return id >= me && id < me + mi; }

  /// n^T v for the unit normal of constraint id at side sign.
  [[nodiscard]] double normalDot(Index id, double sign, const Vector& v) const {
    if (isEqRow(id)) return sign * eq_m->row(id).dot(v) / eq_norm[id];
    if (isIneqRow(id)) {
      const Index j = id - me;
      const Index first = rowFirst(j);
      const Index width = rowEnd(j) - first;
      return sign * ineq_m->row(j).segment(first, width).dot(v.segment(first, width)) / ineq_norm[j];
    }
    return sign * v[id - me - mi];
  }
  /// The nonzero columns [rowFirst(j), rowEnd(j)) of inequality row j (all without fixed matrices).
  [[nodiscard]] Index rowFirst(Index j) const { return ranged ? fixed_row_first[static_cast<std::size_t>(j)] : 0; }
  [[nodiscard]] Index rowEnd(Index j) const { return ranged ? fixed_row_end[static_cast<std::size_t>(j)] : n; }
  /// activity = ineq_matrix * x, by blocks of rows and their nonzero columns.
  void computeActivity() {
    if (row_factors && ranged) {
      for (const RowBlock& b : right_blocks) {
        factor_image.segment(b.row, b.rows).noalias() =
            factor_right.block(b.row, b.col, b.rows, b.cols) * x.segment(b.col, b.cols);
      }
      for (const RowBlock& b : left_blocks) {
        activity.segment(b.row, b.rows).noalias() =
            factor_left.block(b.row, b.col, b.rows, b.cols) * factor_image.segment(b.col, b.cols);
      }
      activity_current = true;
      return;
    }
    for (const RowBlock& b : *blocks) {
      activity.segment(b.row, b.rows).noalias() =
          ineq_m->block(b.row, b.col, b.rows, b.cols) * x.segment(b.col, b.cols);
    }
    activity_current = true;
  }
  /// b of constraint id at side sign (the equalities, fixed rows and variables take sign +1).
  [[nodiscard]] double rhs(Index id, double sign) const {
    if (isEqRow(id)) return qp->eq_rhs[id] / eq_norm[id];
    if (isIneqRow(id)) {
      const Index j = id - me;
      return sign > 0 ? qp->ineq_lower[j] / ineq_norm[j] : -qp->ineq_upper[j] / ineq_norm[j];
    }
    const Index k = id - me - mi;
    return sign > 0 ? qp->lower[k] : -qp->upper[k];
  }
  /// Whether constraint id has a (finite) side sign.
  [[nodiscard]] bool hasSide(Index id, double sign) const {
    if (isEqRow(id)) return true;
    if (isIneqRow(id)) {
      const Index j = id - me;
      return sign > 0 ? qp->ineq_lower[j] > -kInf : qp->ineq_upper[j] < kInf;
    }
    const Index k = id - me - mi;
    return sign > 0 ? has_lower && qp->lower[k] > -kInf : has_upper && qp->upper[k] < kInf;
  }

  /// d = Jhat^T n for constraint id at side sign.
  void computeD(Index id, double sign) {
    if (isEqRow(id)) {
      work = eq_m->row(id).transpose() * (sign / eq_norm[id]);
      d.noalias() = j_hat.transpose() * work;
    } else if (isIneqRow(id)) {
      const Index j = id - me;
      const Index first = rowFirst(j);
      const Index width = rowEnd(j) - first;
      work.head(width) = ineq_m->row(j).segment(first, width).transpose() * (sign / ineq_norm[j]);
      d.noalias() = j_hat.middleRows(first, width).transpose() * work.head(width);
    } else {
      d = sign * j_hat.row(id - me - mi).transpose();
    }
  }
  /// Whether the normal of the last computeD lies in the span of the active normals.
  [[nodiscard]] bool dependsOnActive() const {
    if (q == n) return true;
    return d.tail(n - q).norm() <= kDependenceTolerance * d.norm();
  }

  /// Appends constraint `entry` (its d from computeD) to the factorisation with multiplier
  /// `multiplier`.
  void add(const Entry& entry, double multiplier) {
    // d(q:) is rotated onto d(q): by Givens rotations where few of its trailing entries are
    // nonzero (sparse normals such as bounds), else by one Householder reflection, which
    // touches each of Ĵ's columns q.. twice in vectorised products instead of once per rotation.
    const Index m = n - q;
    Index nonzeros = 0;
    for (Index i = q + 1; i < n; ++i) nonzeros += d[i] != 0.0 ? 1 : 0;
    if (nonzeros > 0 && nonzeros * kGivensShare <= m) {
      double c = 0.0;
      double s = 0.0;
      for (Index i = n - 1; i > q; --i) {
        if (d[i] == 0.0) continue;
        d[i - 1] = givens(d[i - 1], d[i], c, s);
        d[i] = 0.0;
        rotateColumns(j_hat, i - 1, i, c, s);
      }
    } else if (nonzeros > 0) {
      // P = I - tau v v^T with v(0) = 1 maps t = d(q:) to beta e_0, beta = -sign(t_0) |t| (no
      // cancellation in t_0 - beta); Ĵ(:, q:) <- Ĵ(:, q:) P.
      auto trailing = d.segment(q, m);
      const double lead = trailing[0];
      const double norm = std::sqrt(lead * lead + trailing.tail(m - 1).squaredNorm());
      const double beta = lead >= 0.0 ? -norm : norm;
      auto v = reflector.head(m);
      v[0] = 1.0;
      v.tail(m - 1) = trailing.tail(m - 1) * (1.0 / (lead - beta));
      const double tau = (beta - lead) / beta;
      auto columns = j_hat.rightCols(m);
      reflected.noalias() = columns * v;
      reflected *= tau;
      columns.noalias() -= reflected * v.transpose();
      trailing[0] = beta;
      trailing.tail(m - 1).setZero();
    }
    r.col(q).head(q + 1) = d.head(q + 1);
    active[static_cast<std::size_t>(q)] = entry;
    u[q] = multiplier;
    side[static_cast<std::size_t>(entry.id)] = static_cast<signed char>(entry.sign);
    ++q;
  }

  /// Removes the active constraint at position k.
  void drop(Index k) {
    side[static_cast<std::size_t>(active[static_cast<std::size_t>(k)].id)] = kInactive;
    for (Index j = k; j + 1 < q; ++j) {
      r.col(j).head(j + 2) = r.col(j + 1).head(j + 2);
      active[static_cast<std::size_t>(j)] = active[static_cast<std::size_t>(j + 1)];
      u[j] = u[j + 1];
    }
    --q;
    // Columns k..q-1 now have one entry below the diagonal (R is upper Hessenberg there).
    double c = 0.0;
    double s = 0.0;
    for (Index j = k; j < q; ++j) {
      const double below = r(j + 1, j);
      if (below == 0.0) continue;
      r(j, j) = givens(r(j, j), below, c, s);
      r(j + 1, j) = 0.0;
      for (Index col = j + 1; col < q; ++col) {
        const double a = r(j, col);
        const double b = r(j + 1, col);
        r(j, col) = c * a + s * b;
        r(j + 1, col) = c * b - s * a;
      }
      rotateColumns(j_hat, j, j + 1, c, s);
    }
  }

  /// x and u from scratch for the active set: the minimum of the objective with the active
  /// constraints as equalities, x = x0 + J1 w, u = R^-1 w with w = R^-T (b - N^T x0). Used for
  /// the start point. (Recomputing the final answer this way was measured no more accurate
  /// than the iterate: residuals 1e-14 to 4e-13 either way on random programs up to n = 200.)
  void solveOnActiveSet() {
    x = x0;
    activity_current = false;
    candidates.clear();
    if (q == 0) return;
    auto w = work.head(q);
    for (Index i = 0; i < q; ++i) {
      const Entry& e = active[static_cast<std::size_t>(i)];
      w[i] = rhs(e.id, e.sign) - normalDot(e.id, e.sign, x0);
    }
    const auto rq = r.topLeftCorner(q, q).triangularView<Eigen::Upper>();
    rq.transpose().solveInPlace(w);
    x.noalias() += j_hat.leftCols(q) * w;
    auto uq = u.head(q);
    uq = w;
    rq.solveInPlace(uq);
  }

  /// A violated inactive inequality beyond the tolerance: the most violated (by its distance,
  /// the normals being unit vectors) of the candidates — those violated at the last full scan —
  /// that still are, else of a full scan; false if the full scan finds none.
  bool mostViolated(double tolerance, Entry& violated) {
    double worst = 0.0;
    bool found = false;
    auto consider = [&](Index id, double sign, double distance, double bound) {
      if (distance > tolerance * (1.0 + std::abs(bound)) && distance > worst) {
        worst = distance;
        violated = {id, sign, false};
        found = true;
      }
    };
    // 1. The constraints violated at the last full scan, re-evaluated at x (each a dot product
    // over its row's range): the dual method may add any violated constraint, so the most
    // violated of these is taken while there is one.
    if (!candidates.empty()) {
      std::size_t kept = 0;
      for (const Entry& c : candidates) {
        if (side[static_cast<std::size_t>(c.id)] != kInactive) continue;
        const double b = rhs(c.id, c.sign);
        const double distance = b - candidateDot(c.id, c.sign);
        if (!(distance > tolerance * (1.0 + std::abs(b)))) continue;
        candidates[kept++] = c;
        consider(c.id, c.sign, distance, b);
      }
      candidates.resize(kept);
      if (found) return true;
    }
    // 2. A full scan; its violated constraints are the next candidates. The answer is Optimal
    // only after a full scan found nothing.
    auto collect = [&](Index id, double sign, double distance, double bound) {
      if (distance > tolerance * (1.0 + std::abs(bound))) candidates.push_back({id, sign, false});
      consider(id, sign, distance, bound);
    };
    computeActivity();
    for (Index j = 0; j < mi; ++j) {
      const Index id = me + j;
      if (side[static_cast<std::size_t>(id)] != kInactive) continue;
      const double inverse_norm = ineq_inverse_norm[j];
      const double lo = qp->ineq_lower[j];
      const double hi = qp->ineq_upper[j];
      if (lo > -kInf) collect(id, 1.0, (lo - activity[j]) * inverse_norm, lo * inverse_norm);
      if (hi < kInf) collect(id, -1.0, (activity[j] - hi) * inverse_norm, hi * inverse_norm);
    }
    if (has_lower || has_upper) {
      for (Index k = 0; k < n; ++k) {
        const Index id = me + mi + k;
        if (side[static_cast<std::size_t>(id)] != kInactive) continue;
        if (has_lower && qp->lower[k] > -kInf) collect(id, 1.0, qp->lower[k] - x[k], qp->lower[k]);
        if (has_upper && qp->upper[k] < kInf) collect(id, -1.0, x[k] - qp->upper[k], qp->upper[k]);
      }
    }
    return found;
  }

  /// n^T x for a candidate: rows of fixed matrices from the row-major copy (contiguous).
  [[nodiscard]] double candidateDot(Index id, double sign) const {
    if (ranged && isIneqRow(id)) {
      const Index j = id - me;
      const Index first = rowFirst(j);
      const Index width = rowEnd(j) - first;
      return sign * fixed_ineq_rows.row(j).segment(first, width).dot(x.segment(first, width)) * ineq_inverse_norm[j];
    }
    return normalDot(id, sign, x);
  }

  [[nodiscard]] std::string describe(const Entry& e) const {
    if (isEqRow(e.id)) return "equality row " + std::to_string(e.id);
    const std::string which = e.sign > 0 ? "lower" : "upper";
    if (isIneqRow(e.id)) return "row " + std::to_string(e.id - me) + " (" + which + " side)";
    return "variable " + std::to_string(e.id - me - mi) + " (" + which + " bound)";
  }

  /// Adds equality `id` unless it is excluded or already active; one whose normal depends on
  /// the active ones is excluded and listed in dependent_equalities (checked after the start).
  void addEquality(Index id) {
    if (side[static_cast<std::size_t>(id)] != kInactive) return;
    computeD(id, 1.0);
    if (dependsOnActive()) {
      side[static_cast<std::size_t>(id)] = kExcluded;
      dependent_equalities.push_back(id);
    } else {
      add({id, 1.0, true}, 0.0);
    }
  }

  /// The state after addEquality of every row of the fixed eq_matrix (setupMatrices).
  void restoreEqualities() {
    j_hat = eq_j_hat;
    q = static_cast<Index>(eq_active.size());
    if (q > 0) r.topLeftCorner(q, q) = eq_r;
    for (Index i = 0; i < q; ++i) {
      const Entry& e = eq_active[static_cast<std::size_t>(i)];
      active[static_cast<std::size_t>(i)] = e;
      side[static_cast<std::size_t>(e.id)] = static_cast<signed char>(e.sign);
    }
    u.head(q).setZero();
    dependent_equalities = eq_dependent;
    for (const Index id : eq_dependent) side[static_cast<std::size_t>(id)] = kExcluded;
  }

  /// Whether a solve of `problem` uses the fixed matrices of setupMatrices: it brings none.
  [[nodiscard]] bool usesFixedMatrices(const DenseQp& problem) const {
    return fixed && problem.hessian.size() == 0 && problem.eq_matrix.size() == 0 &&
           problem.ineq_matrix.size() == 0;
  }

  void writeSolution(SolveStatus status, const Entry* pending, double pending_multiplier,
                     DenseQpSolution& solution);
  /// The caller's term of constraint e with internal weight lambda (of the unit normal).
  [[nodiscard]] QpCertificateTerm certificateTerm(const Entry& e, double lambda) const {
    QpCertificateTerm t;
    if (isEqRow(e.id)) {
      t.equality_row = true;
      t.index = e.id;
      t.weight = lambda / eq_norm[e.id];
    } else if (isIneqRow(e.id)) {
      t.kind = QpConstraintKind::Row;
      t.index = e.id - me;
      t.upper = e.sign < 0;
      t.weight = lambda / ineq_norm[e.id - me];
    } else {
      t.kind = QpConstraintKind::Bound;
      t.index = e.id - me - mi;
      t.upper = e.sign < 0;
      t.weight = lambda;
    }
    return t;
  }
  /// The Farkas certificate of an infeasible pending constraint p whose normal is N r for the
  /// active normals N with r = step.head(q) <= 0 on the inequalities: n_p − N r = 0, and
  /// b_p − r^T b > 0 since x meets the active constraints with equality and violates p.
  void writeCertificate(const Entry& p, DenseQpSolution& solution);
};

void DenseQpSolver::Workspace::setup(const Eigen::Ref<const Matrix>& h) {
  require(h.rows() > 0 && h.rows() == h.cols(),
          "DenseQp: the Hessian must be square and non-empty, got " + sizeText(h.rows(), h.cols()));
  require(h.allFinite(), "DenseQp: the Hessian has NaN or infinite entries");
  const double scale = h.cwiseAbs().maxCoeff();
  const double asymmetry = (h - h.transpose()).cwiseAbs().maxCoeff();
  require(asymmetry <= kSymmetryTolerance * scale,
          "DenseQp: the Hessian is not symmetric (max |H_ij - H_ji| = " +
              std::to_string(asymmetry) + ")");
  const Matrix symmetric = 0.5 * (h + h.transpose());
  const Eigen::LLT<Matrix> llt(symmetric);
  const bool factored = llt.info() == Eigen::Success;
  require(factored && llt.matrixLLT().diagonal().array().square().minCoeff() >
                          kDefinitenessTolerance * symmetric.diagonal().maxCoeff(),
          "DenseQp: the Hessian is not positive definite (Cholesky factorisation failed)");
  const Index size = h.rows();
  Matrix j_inverse_factor = Matrix::Identity(size, size);
  llt.matrixU().solveInPlace(j_inverse_factor);  // L^T J = I

  n = size;
  hessian = h;
  j_factor = std::move(j_inverse_factor);
  j_hat.resize(n, n);
  r.setZero(n, n);
  active.assign(static_cast<std::size_t>(n), Entry{});
  u.setZero(n);
  x.setZero(n);
  x0.setZero(n);
  d.setZero(n);
  z.setZero(n);
  step.setZero(n);
  work.setZero(n);
  reflector.setZero(n);
  reflected.setZero(n);
}

void DenseQpSolver::Workspace::rowBlocks(const Matrix& m, std::vector<Index>& first_of, std::vector<Index>& end_of,
                                          std::vector<RowBlock>& blocks) {
  const Index rows = m.rows();
  const Index cols = m.cols();
  first_of.assign(static_cast<std::size_t>(rows), cols);
  end_of.assign(static_cast<std::size_t>(rows), 0);
  for (Index c = 0; c < cols; ++c) {
    for (Index j = 0; j < rows; ++j) {
      if (m(j, c) == 0.0) continue;
      const auto row = static_cast<std::size_t>(j);
      first_of[row] = std::min(first_of[row], c);
      end_of[row] = c + 1;
    }
  }
  blocks.clear();
  RowBlock block;
  double covered = 0.0;  // sum of the block's rows' own widths
  for (Index j = 0; j < rows; ++j) {
    const auto row = static_cast<std::size_t>(j);
    if (end_of[row] == 0) {  // a zero row: in no block (its activity stays 0)
      first_of[row] = 0;
      if (block.rows > 0) blocks.push_back(block);
      block = RowBlock{};
      continue;
    }
    const Index first = first_of[row];
    const Index end = end_of[row];
    if (block.rows > 0) {
      const Index union_first = std::min(block.col, first);
      const Index union_end = std::max(block.col + block.cols, end);
      const double area = static_cast<double>((union_end - union_first) * (block.rows + 1));
      if (area <= kBlockWaste * (covered + static_cast<double>(end - first)) + kBlockSlack) {
        block.col = union_first;
        block.cols = union_end - union_first;
        ++block.rows;
        covered += static_cast<double>(end - first);
        continue;
      }
      blocks.push_back(block);
    }
    block = RowBlock{j, 1, first, end - first};
    covered = static_cast<double>(end - first);
  }
  if (block.rows > 0) blocks.push_back(block);
}

void DenseQpSolver::Workspace::setupMatrices(const Matrix& eq, const Matrix& ineq) {
  fixed_eq = eq;
  fixed_ineq = ineq;
  rowNorms(fixed_eq, fixed_eq_norm);
  rowNorms(fixed_ineq, fixed_ineq_norm);
  fixed_ineq_inverse_norm = fixed_ineq_norm.cwiseInverse();
  fixed_ineq_rows = fixed_ineq;

  // Nonzero column range of every row, and the blocks of the activity products.
  rowBlocks(fixed_ineq, fixed_row_first, fixed_row_end, fixed_blocks);
  const Index rows = fixed_ineq.rows();

  // The rows of eq_matrix as every solve adds them first (zero rows excluded, dependent rows
  // listed), from J.
  eq_m = &fixed_eq;
  ineq_m = &fixed_ineq;
  ranged = true;
  me = fixed_eq.rows();
  mi = rows;
  eq_norm = fixed_eq_norm;
  side.assign(static_cast<std::size_t>(numConstraints()), kInactive);
  dependent_equalities.clear();
  for (Index i = 0; i < me; ++i) {
    if (!(eq_norm[i] > 0.0)) side[static_cast<std::size_t>(i)] = kExcluded;
  }
  j_hat = j_factor;
  q = 0;
  for (Index i = 0; i < me; ++i) addEquality(i);
  eq_j_hat = j_hat;
  eq_r = r.topLeftCorner(q, q);
  eq_active.assign(active.begin(), active.begin() + static_cast<std::ptrdiff_t>(q));
  eq_dependent = dependent_equalities;
  q = 0;
  eq_m = nullptr;
  ineq_m = nullptr;
  fixed = true;
}

void DenseQpSolver::Workspace::setupFactors(const Matrix& left, const Matrix& right) {
  const Index mi_rows = fixed_ineq.rows();
  require(left.rows() == mi_rows && right.cols() == n && left.cols() == right.rows(),
          "DenseQp: the factors of ineq_matrix must be " + std::to_string(mi_rows) + " × r and r × " +
              std::to_string(n) + ", got " + sizeText(left.rows(), left.cols()) + " and " +
              sizeText(right.rows(), right.cols()));
  require(isFinite(left) && isFinite(right), "DenseQp: the factors of ineq_matrix have NaN or infinite entries");
  const Matrix product = left * right;
  const Matrix magnitude = left.cwiseAbs() * right.cwiseAbs();
  require(((product - fixed_ineq).cwiseAbs() - 1e-12 * magnitude).maxCoeff() <= 0.0,
          "DenseQp: left · right differs from ineq_matrix");
  factor_left = left;
  factor_right = right;
  std::vector<Index> first_of, end_of;
  rowBlocks(factor_right, first_of, end_of, right_blocks);
  rowBlocks(factor_left, first_of, end_of, left_blocks);
  factor_image.setZero(right.rows());
  row_factors = true;
}

namespace {

// The checks run on every solve: the messages are built only when a check fails, so that a
// valid call allocates nothing.
[[noreturn]] void invalid(const std::string& message) {
  throw Error(ErrorCode::InvalidInput, message);
}

void requireSize(Index actual, Index expected, const char* what) {
  if (actual != expected) {
    invalid(std::string("DenseQp: ") + what + " has " + std::to_string(actual) +
            " entries, expected " + std::to_string(expected));
  }
}

void requireColumns(const Matrix& m, Index n, const char* what) {
  if (m.rows() > 0 && m.cols() != n) {
    invalid(std::string("DenseQp: ") + what + " is " + sizeText(m.rows(), m.cols()) +
            ", expected " + std::to_string(n) + " columns");
  }
}

/// lo <= hi, no NaN, no lower side +inf or upper side -inf, for row or variable i.
void requireSides(double lo, double hi, const char* what, Index i) {
  if (std::isnan(lo) || std::isnan(hi)) {
    invalid(std::string("DenseQp: ") + what + " " + std::to_string(i) + " has a NaN bound");
  }
  if (lo == kInf || hi == -kInf) {
    invalid(std::string("DenseQp: ") + what + " " + std::to_string(i) +
            " has a lower side of +inf or an upper side of -inf");
  }
  if (lo > hi) {
    invalid(std::string("DenseQp: ") + what + " " + std::to_string(i) + " has lower " +
            std::to_string(lo) + " > upper " + std::to_string(hi));
  }
}

void validateMatrices(const Matrix& eq, const Matrix& ineq, Index n) {
  requireColumns(eq, n, "eq_matrix");
  if (!isFinite(eq)) invalid("DenseQp: eq_matrix has NaN or infinite entries");
  requireColumns(ineq, n, "ineq_matrix");
  if (!isFinite(ineq)) invalid("DenseQp: ineq_matrix has NaN or infinite entries");
}

/// The program's vectors and options for the matrices eq and ineq (checked already when
/// `matrices_checked`, i.e. the fixed ones of setup(const DenseQp&)).
void validate(const DenseQp& qp, const Matrix& eq, const Matrix& ineq, bool matrices_checked, Index n,
              const DenseQpOptions& options) {
  requireSize(qp.gradient.size(), n, "gradient");
  if (!isFinite(qp.gradient)) invalid("DenseQp: the gradient has NaN or infinite entries");
  if (!matrices_checked) validateMatrices(eq, ineq, n);
  requireSize(qp.eq_rhs.size(), eq.rows(), "eq_rhs");
  if (!isFinite(qp.eq_rhs)) invalid("DenseQp: eq_rhs has NaN or infinite entries");

  const Index mi = ineq.rows();
  requireSize(qp.ineq_lower.size(), mi, "ineq_lower");
  requireSize(qp.ineq_upper.size(), mi, "ineq_upper");
  for (Index j = 0; j < mi; ++j) {
    requireSides(qp.ineq_lower[j], qp.ineq_upper[j], "inequality row", j);
  }

  const bool has_lower = qp.lower.size() > 0;
  const bool has_upper = qp.upper.size() > 0;
  if (has_lower) requireSize(qp.lower.size(), n, "lower");
  if (has_upper) requireSize(qp.upper.size(), n, "upper");
  if (has_lower || has_upper) {
    for (Index k = 0; k < n; ++k) {
      requireSides(has_lower ? qp.lower[k] : -kInf, has_upper ? qp.upper[k] : kInf, "variable", k);
    }
  }

  if (!(options.tolerance > 0.0 && std::isfinite(options.tolerance))) {
    invalid("DenseQpOptions::tolerance must be positive and finite, got " +
            std::to_string(options.tolerance));
  }
  if (options.max_iterations < 0) invalid("DenseQpOptions::max_iterations must be >= 0");
  if (!(options.time_limit_seconds >= 0.0)) {
    invalid("DenseQpOptions::time_limit_seconds must be >= 0 (kInf: none)");
  }
  for (const QpActiveConstraint& c : options.warm_start) {
    const bool row = c.kind == QpConstraintKind::Row;
    const Index count = row ? mi : n;
    if (c.index < 0 || c.index >= count) {
      invalid(std::string("DenseQpOptions::warm_start: ") + (row ? "row " : "variable ") +
              std::to_string(c.index) + " does not exist (there are " + std::to_string(count) +
              ")");
    }
  }
}

Clock::time_point effectiveDeadline(const DenseQpOptions& options, Clock::time_point start) {
  // Beyond a year the budget is "none" (and would overflow the clock's duration type).
  constexpr double kNoLimitSeconds = 3.2e7;
  if (!(options.time_limit_seconds < kNoLimitSeconds)) return options.deadline;
  const auto budget = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(options.time_limit_seconds));
  return std::min(options.deadline, start + budget);
}

}  // namespace

void DenseQpSolver::Workspace::run(const DenseQp& problem, const DenseQpOptions& options,
                                   Clock::time_point deadline, DenseQpSolution& solution) {
  qp = &problem;
  const bool use_fixed = usesFixedMatrices(problem);
  eq_m = use_fixed ? &fixed_eq : &problem.eq_matrix;
  ineq_m = use_fixed ? &fixed_ineq : &problem.ineq_matrix;
  ranged = use_fixed;
  me = eq_m->rows();
  mi = ineq_m->rows();
  if (use_fixed) {
    blocks = &fixed_blocks;
  } else {
    all_rows.assign(mi > 0 ? 1 : 0, RowBlock{0, mi, 0, n});
    blocks = &all_rows;
  }
  has_lower = problem.lower.size() > 0;
  has_upper = problem.upper.size() > 0;
  const double tolerance = options.tolerance;
  side.assign(static_cast<std::size_t>(numConstraints()), kInactive);
  dependent_equalities.clear();
  q = 0;
  solution.warm_start_kept = 0;
  candidates.clear();
  candidates.reserve(static_cast<std::size_t>(mi + n));  // at most one side of each is violated

  auto infeasible = [&](const std::string& message) {
    writeSolution(SolveStatus::Infeasible, nullptr, 0.0, solution);
    solution.info.message = message;
  };

  // Zero rows are no constraints at all, or unsatisfiable.
  if (use_fixed) {
    eq_norm = fixed_eq_norm;
    ineq_norm = fixed_ineq_norm;
  } else {
    rowNorms(problem.eq_matrix, eq_norm);
    rowNorms(problem.ineq_matrix, ineq_norm);
  }
  for (Index i = 0; i < me; ++i) {
    if (eq_norm[i] > 0.0) continue;
    side[static_cast<std::size_t>(i)] = kExcluded;
    if (std::abs(problem.eq_rhs[i]) > tolerance) {
      return infeasible("equality row " + std::to_string(i) + " is 0 = b with b != 0");
    }
  }
  if (use_fixed) {
    ineq_inverse_norm = fixed_ineq_inverse_norm;
  } else {
    ineq_inverse_norm = ineq_norm.cwiseInverse();
  }
  for (Index j = 0; j < mi; ++j) {
    if (ineq_norm[j] > 0.0) continue;
    side[static_cast<std::size_t>(me + j)] = kExcluded;
    if (problem.ineq_lower[j] > tolerance || problem.ineq_upper[j] < -tolerance) {
      infeasible("row " + std::to_string(j) + " is zero and excludes 0");
      QpCertificateTerm term;  // 0 >= l > 0 or 0 <= u < 0: the row alone, ρ = 0
      term.index = j;
      term.upper = !(problem.ineq_lower[j] > tolerance);
      term.weight = 1.0;
      solution.certificate.push_back(term);
      return;
    }
  }
  activity.setZero(mi);  // rows outside every block (zero rows) keep activity 0
  activity_current = false;

  // Unconstrained minimum x0 = -H^-1 g = -J J^T g (negated in place: a negated product would
  // be evaluated into a temporary).
  work.noalias() = j_factor.triangularView<Eigen::Upper>().transpose() * problem.gradient;
  x0.noalias() = j_factor.triangularView<Eigen::Upper>() * work;
  x0 = -x0;

  // Equalities first; they stay active. One that depends on earlier ones is checked below.
  // With fixed matrices the rows of eq_matrix were added once by setupMatrices (the same
  // operations on the same data): their factorisation is copied.
  if (use_fixed) {
    restoreEqualities();
  } else {
    j_hat = j_factor;
    for (Index i = 0; i < me; ++i) addEquality(i);
  }
  for (Index j = 0; j < mi; ++j) {
    if (problem.ineq_lower[j] == problem.ineq_upper[j]) addEquality(me + j);
  }
  if (has_lower && has_upper) {
    for (Index k = 0; k < n; ++k) {
      if (problem.lower[k] == problem.upper[k]) addEquality(me + mi + k);
    }
  }
  const Index num_equalities = q;

  // Warm start: the given constraints as equalities, then drop the most negative multiplier
  // until all are >= 0 (each drop re-solves on the smaller set).
  for (const QpActiveConstraint& c : options.warm_start) {
    const Index id = c.kind == QpConstraintKind::Row ? me + c.index : me + mi + c.index;
    const double sign = c.upper ? -1.0 : 1.0;
    if (side[static_cast<std::size_t>(id)] != kInactive || !hasSide(id, sign)) continue;
    computeD(id, sign);
    if (dependsOnActive()) continue;
    add({id, sign, false}, 0.0);
  }
  solveOnActiveSet();
  while (q > num_equalities) {
    Index most_negative = -1;
    double lowest = 0.0;
    for (Index i = num_equalities; i < q; ++i) {
      if (u[i] < lowest) {
        lowest = u[i];
        most_negative = i;
      }
    }
    if (most_negative < 0) break;
    drop(most_negative);
    solveOnActiveSet();
  }
  solution.warm_start_kept = q - num_equalities;

  for (const Index id : dependent_equalities) {
    const double b = rhs(id, 1.0);
    if (std::abs(normalDot(id, 1.0, x) - b) > tolerance * (1.0 + std::abs(b))) {
      return infeasible(describe({id, 1.0, true}) + " contradicts the equalities it depends on");
    }
  }

  // The dual iterations.
  int iterations = 0;
  Entry pending;
  bool have_pending = false;
  double pending_multiplier = 0.0;
  SolveStatus status = SolveStatus::NumericalFailure;
  std::string message;
  while (true) {
    if (Clock::now() >= deadline) {
      status = SolveStatus::TimeLimit;
      message = "deadline passed after " + std::to_string(iterations) + " iterations";
      break;
    }
    if (!have_pending) {
      if (!mostViolated(tolerance, pending)) {
        status = SolveStatus::Optimal;
        break;
      }
      have_pending = true;
      pending_multiplier = 0.0;
    }
    if (iterations >= options.max_iterations) {
      status = SolveStatus::IterationLimit;
      message = "iteration limit " + std::to_string(options.max_iterations) + " reached";
      break;
    }
    ++iterations;

    computeD(pending.id, pending.sign);
    const bool dependent = dependsOnActive();
    double full_step = kInf;  // t2
    if (!dependent) {
      const double slack = normalDot(pending.id, pending.sign, x) - rhs(pending.id, pending.sign);
      full_step = std::max(0.0, -slack / d.tail(n - q).squaredNorm());
      z.noalias() = j_hat.rightCols(n - q) * d.tail(n - q);
    }
    auto rq = step.head(q);
    rq = d.head(q);
    if (q > 0) r.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(rq);
    double partial_step = kInf;  // t1
    Index blocking = -1;
    for (Index i = 0; i < q; ++i) {
      if (active[static_cast<std::size_t>(i)].equality || !(rq[i] > 0.0)) continue;
      const double ratio = std::max(u[i], 0.0) / rq[i];
      if (ratio < partial_step) {
        partial_step = ratio;
        blocking = i;
      }
    }
    if (std::isnan(full_step) || !rq.allFinite()) {
      status = SolveStatus::NumericalFailure;
      message = "step for " + describe(pending) + " is not finite";
      break;
    }
    if (partial_step == kInf && full_step == kInf) {
      status = SolveStatus::Infeasible;
      message = describe(pending) + " cannot be satisfied together with the active constraints";
      break;
    }

    const double t = std::min(partial_step, full_step);
    u.head(q) -= t * rq;
    pending_multiplier += t;
    if (full_step < kInf) {
      x += t * z;
      activity_current = false;
    }
    if (full_step <= partial_step) {
      add(pending, pending_multiplier);
      have_pending = false;
    } else {
      u[blocking] = 0.0;
      drop(blocking);
    }
  }

  writeSolution(status, have_pending && status != SolveStatus::Infeasible ? &pending : nullptr,
                pending_multiplier, solution);
  if (status == SolveStatus::Infeasible) writeCertificate(pending, solution);
  solution.info.iterations = iterations;
  solution.info.message = std::move(message);
}

void DenseQpSolver::Workspace::writeSolution(SolveStatus status, const Entry* pending,
                                             double pending_multiplier, DenseQpSolution& solution) {
  const DenseQp& p = *qp;
  SolveInfo& info = solution.info;
  info.status = status;
  info.solver = "dense-qp-gi";
  info.message.clear();
  info.iterations = 0;
  info.num_variables = n;
  info.num_constraints = me + mi;
  info.num_nonzeros = (me + mi) * n;
  info.max_primal_residual = 0.0;
  info.max_dual_residual = 0.0;
  info.relative_gap = 0.0;
  solution.active_set.clear();
  solution.certificate.clear();
  solution.certificate_residual = 0.0;
  if (status == SolveStatus::Infeasible) {
    info.objective = 0.0;
    solution.x.resize(0);
    solution.eq_multipliers.resize(0);
    solution.ineq_multipliers.resize(0);
    solution.bound_multipliers.resize(0);
    return;
  }

  solution.x = x;
  solution.eq_multipliers.setZero(me);
  solution.ineq_multipliers.setZero(mi);
  solution.bound_multipliers.setZero(n);
  // Multipliers of the unit normals back to the caller's rows and sides.
  auto assign = [&](const Entry& e, double multiplier) {
    if (isEqRow(e.id)) {
      solution.eq_multipliers[e.id] = e.sign * multiplier / eq_norm[e.id];
    } else if (isIneqRow(e.id)) {
      solution.ineq_multipliers[e.id - me] = e.sign * multiplier / ineq_norm[e.id - me];
    } else {
      solution.bound_multipliers[e.id - me - mi] = e.sign * multiplier;
    }
  };
  for (Index i = 0; i < q; ++i) {
    const Entry& e = active[static_cast<std::size_t>(i)];
    assign(e, u[i]);
    if (e.equality) continue;
    const bool row = isIneqRow(e.id);
    solution.active_set.push_back({row ? QpConstraintKind::Row : QpConstraintKind::Bound,
                                   row ? e.id - me : e.id - me - mi, e.sign < 0});
  }
  if (pending != nullptr) assign(*pending, pending_multiplier);

  // Objective, residuals and the gap on the caller's data.
  work.noalias() = hessian * x;
  info.objective = 0.5 * x.dot(work) + p.gradient.dot(x);
  double primal = 0.0;
  double wrong_sign = 0.0;
  double complementarity = 0.0;
  for (Index i = 0; i < me; ++i) {
    primal = std::max(primal, std::abs(eq_m->row(i).dot(x) - p.eq_rhs[i]));
  }
  if (mi > 0 && !activity_current) computeActivity();
  auto twoSided = [&](double value, double lo, double hi, double multiplier) {
    primal = std::max({primal, lo - value, value - hi});
    if (multiplier > 0.0) {
      if (lo > -kInf) {
        complementarity += multiplier * (value - lo);
      } else {
        wrong_sign = std::max(wrong_sign, multiplier);
      }
    } else if (multiplier < 0.0) {
      if (hi < kInf) {
        complementarity += multiplier * (value - hi);
      } else {
        wrong_sign = std::max(wrong_sign, -multiplier);
      }
    }
  };
  for (Index j = 0; j < mi; ++j) {
    twoSided(activity[j], p.ineq_lower[j], p.ineq_upper[j], solution.ineq_multipliers[j]);
  }
  for (Index k = 0; k < n; ++k) {
    twoSided(x[k], has_lower ? p.lower[k] : -kInf, has_upper ? p.upper[k] : kInf,
             solution.bound_multipliers[k]);
  }
  // Stationarity H x + g - A_eq^T y_eq - A_in^T y_in - y_bound; y is zero outside the active
  // constraints (and the pending one), so only their rows are subtracted.
  work += p.gradient;
  auto subtract = [&](Index id) {
    if (isEqRow(id)) {
      work -= solution.eq_multipliers[id] * eq_m->row(id).transpose();
    } else if (isIneqRow(id)) {
      work -= solution.ineq_multipliers[id - me] * ineq_m->row(id - me).transpose();
    } else {
      work[id - me - mi] -= solution.bound_multipliers[id - me - mi];
    }
  };
  for (Index i = 0; i < q; ++i) subtract(active[static_cast<std::size_t>(i)].id);
  if (pending != nullptr) subtract(pending->id);
  info.max_primal_residual = primal;
  info.max_dual_residual = std::max(work.cwiseAbs().maxCoeff(), wrong_sign);
  info.relative_gap = std::abs(complementarity) / (1.0 + std::abs(info.objective));
}

void DenseQpSolver::Workspace::writeCertificate(const Entry& p, DenseQpSolution& solution) {
  std::vector<QpCertificateTerm>& c = solution.certificate;
  c.clear();
  c.push_back(certificateTerm(p, 1.0));
  for (Index i = 0; i < q; ++i) {
    const Entry& e = active[static_cast<std::size_t>(i)];
    const double lambda = -step[i];
    if (lambda == 0.0) continue;
    c.push_back(certificateTerm(e, e.equality ? lambda : std::max(lambda, 0.0)));
  }
  double largest = 0.0;
  for (const QpCertificateTerm& t : c) largest = std::max(largest, std::abs(t.weight));
  if (largest > 0.0) {
    for (QpCertificateTerm& t : c) t.weight /= largest;
  }
  // ρ = Σ w σ a on the data of this solve, and Σ |w| |a| for the rounding of its evaluation
  // (a sum of m products is within γ_m = m u / (1 − m u) of their magnitudes, Higham Lemma 3.1).
  work.setZero(n);
  z.setZero(n);
  for (const QpCertificateTerm& t : c) {
    const double w = t.upper ? -t.weight : t.weight;
    if (t.equality_row) {
      work += w * eq_m->row(t.index).transpose();
      z += std::abs(w) * eq_m->row(t.index).transpose().cwiseAbs();
    } else if (t.kind == QpConstraintKind::Row) {
      work += w * ineq_m->row(t.index).transpose();
      z += std::abs(w) * ineq_m->row(t.index).transpose().cwiseAbs();
    } else {
      work[t.index] += w;
      z[t.index] += std::abs(w);
    }
  }
  const double mu = static_cast<double>(c.size() + 1) * std::numeric_limits<double>::epsilon();
  solution.certificate_residual = work.cwiseAbs().sum() + mu / (1.0 - mu) * z.sum();
}

double certificateValue(const DenseQp& qp, const std::vector<QpCertificateTerm>& certificate, double* magnitude) {
  double value = 0.0;
  double scale = 0.0;
  for (const QpCertificateTerm& t : certificate) {
    double b = 0.0;
    if (t.equality_row) {
      require(t.index >= 0 && t.index < qp.eq_rhs.size(), "certificateValue: equality row out of range");
      b = qp.eq_rhs[t.index];
    } else if (t.kind == QpConstraintKind::Row) {
      require(t.index >= 0 && t.index < qp.ineq_lower.size() && t.index < qp.ineq_upper.size(),
              "certificateValue: row out of range");
      b = t.upper ? -qp.ineq_upper[t.index] : qp.ineq_lower[t.index];
    } else {
      const Vector& side = t.upper ? qp.upper : qp.lower;
      require(t.index >= 0 && t.index < side.size(), "certificateValue: variable bound out of range");
      b = t.upper ? -side[t.index] : side[t.index];
    }
    if (!std::isfinite(b)) {
      if (magnitude != nullptr) *magnitude = kInf;
      return -kInf;
    }
    value += t.weight * b;
    scale += std::abs(t.weight * b);
  }
  if (magnitude != nullptr) *magnitude = scale;
  return value;
}

DenseQpSolver::DenseQpSolver() = default;

DenseQpSolver::DenseQpSolver(const Eigen::Ref<const Matrix>& hessian) { setup(hessian); }

DenseQpSolver::DenseQpSolver(const DenseQpSolver& other)
    : workspace_(other.workspace_ ? std::make_unique<Workspace>(*other.workspace_) : nullptr) {}

DenseQpSolver& DenseQpSolver::operator=(const DenseQpSolver& other) {
  if (this != &other) {
    workspace_ = other.workspace_ ? std::make_unique<Workspace>(*other.workspace_) : nullptr;
  }
  return *this;
}

DenseQpSolver::DenseQpSolver(DenseQpSolver&&) noexcept = default;
DenseQpSolver& DenseQpSolver::operator=(DenseQpSolver&&) noexcept = default;
DenseQpSolver::~DenseQpSolver() = default;

void DenseQpSolver::setup(const Eigen::Ref<const Matrix>& hessian) {
  auto fresh = std::make_unique<Workspace>();
  fresh->setup(hessian);
  workspace_ = std::move(fresh);
}

void DenseQpSolver::setup(const DenseQp& matrices) {
  auto fresh = std::make_unique<Workspace>();
  fresh->setup(matrices.hessian);
  validateMatrices(matrices.eq_matrix, matrices.ineq_matrix, fresh->n);
  fresh->setupMatrices(matrices.eq_matrix, matrices.ineq_matrix);
  workspace_ = std::move(fresh);
}

void DenseQpSolver::setup(const DenseQp& matrices, const Matrix& left, const Matrix& right) {
  auto fresh = std::make_unique<Workspace>();
  fresh->setup(matrices.hessian);
  validateMatrices(matrices.eq_matrix, matrices.ineq_matrix, fresh->n);
  fresh->setupMatrices(matrices.eq_matrix, matrices.ineq_matrix);
  fresh->setupFactors(left, right);
  workspace_ = std::move(fresh);
}

bool DenseQpSolver::hasFixedMatrices() const { return workspace_ && workspace_->fixed; }

Index DenseQpSolver::numVariables() const { return workspace_ ? workspace_->n : 0; }

DenseQpSolution DenseQpSolver::solve(const DenseQp& qp, const DenseQpOptions& options) {
  DenseQpSolution solution;
  solve(qp, options, solution);
  return solution;
}

void DenseQpSolver::solve(const DenseQp& qp, const DenseQpOptions& options,
                          DenseQpSolution& solution) {
  const Clock::time_point start = Clock::now();
  const Stopwatch clock;
  double setup_seconds = 0.0;
  if (qp.hessian.size() > 0) {
    const Index order = numVariables();
    if (qp.hessian.rows() != order || qp.hessian.cols() != order ||
        qp.hessian != workspace_->hessian) {
      setup(qp.hessian);
      setup_seconds = clock.seconds();
    }
  } else if (numVariables() == 0) {
    invalid("DenseQpSolver::solve: no Hessian (DenseQp::hessian is empty, no setup())");
  }
  const bool use_fixed = workspace_->usesFixedMatrices(qp);
  validate(qp, use_fixed ? workspace_->fixed_eq : qp.eq_matrix,
           use_fixed ? workspace_->fixed_ineq : qp.ineq_matrix, use_fixed, numVariables(), options);
  workspace_->run(qp, options, effectiveDeadline(options, start), solution);
  workspace_->qp = nullptr;
  solution.info.build_seconds = setup_seconds;
  solution.info.solve_seconds = clock.seconds() - setup_seconds;
}

DenseQpSolution solveDenseQp(const DenseQp& qp, const DenseQpOptions& options) {
  return DenseQpSolver().solve(qp, options);
}

}  // namespace safeset
