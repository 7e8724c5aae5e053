// The reduced Newton method of the interior point method (interior_point_kkt.hpp,
// docs/numerics.md §5.6).
//
// M y = r with M = A Theta A^T + delta I. With u = Theta A^T y:
//   (A u)_i + delta y_i = r_i for every row,  u_j / theta_j = (A^T y)_j for every column.
// A private column j of row i (its only entry) gives u_j = theta_j a_ij y_i, so a row with
// private columns reads (A_np u)_i + d_i y_i = r_i with d_i = delta + sum theta_j a_ij^2 over
// them (A_np: the other columns), i.e. y_i = (r_i - (A_np u)_i) / d_i ("Q rows"). A block row
// without one (an equality, "E row") is kept exactly: A_E u = r_E. Per block, with the linking
// rows' y_L as a given h = A_L^T y_L:
//   leaf t (in no E row, the only leaf of each of its one or two Q rows, coefficient alpha):
//     D_t u_t = sum alpha_i y_i + h_t,
//   core c:  D_c u_c - A_Qc^T y_Q - A_E^T y_E = h_c,   A_E u_c = r_E,
// with D = 1/theta. Eliminating the leaves row group by row group (the rows of one leaf, or one
// Q row alone) gives G_t = (diag(d) + theta_t alpha alpha^T)^-1 (no cancellation: factored in
// closed form below) and
//   K~ u_c - A_E^T y_E = g~,  K~ = D_c + A_Qc^T G A_Qc,  g~ = h_c + A_Qc^T G (r_Q - theta alpha h_t),
//   u_t = theta_t alpha^T G (r_Q - A_Qc u_c) + h_t / D_t,  y_Q = G (r_Q - A_Qc u_c - theta alpha h_t),
// D_t = 1/theta_t + sum alpha^2 / d. With A_E^T Pi = Q1 R (QR once) and Z the rest of Q,
// u_c = u_p + Z z, u_p = Q1 R^-T Pi^T r_E, H z = Z^T (g~ - K~ u_p), H = Z^T K~ Z = Y^T Y
// (Y: sqrt(D_c) Z over the group-transformed rows of P = A_Qc Z), and
// A_E^T y_E = D_c u_c - A_Qc^T y_Q - h_c. The linking rows then see
//   S = delta I + A_Lo Theta A_Lo^T + sum_b [B_t D_t^-1 B_t^T + V_b V_b^T],
//   V_b = (B_c - B_t theta alpha^T G A_Qc) Z C^-T  (B: the block's entries in linking rows,
//   A_Lo: the columns in linking rows alone, H = C C^T),
// and S y_L = r_L - sum_b A_Lb u_b(h = 0). A solve is two block passes around S.
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "dense_blas.hpp"
#include "interior_point_kkt.hpp"
#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"

namespace safeset::detail {

namespace {

using RowSparse = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

constexpr int kMaxShifts = 4;
constexpr double kRowRegularization = 1e-8;
// Rank threshold of the QR of a block's equalities (relative to the largest pivot).
constexpr double kRankThreshold = 1e-11;
constexpr double kShiftFraction = 1e-13;

}  // namespace

struct ReducedNormalSolver::Block {
  std::vector<Index> core, leaves;  // internal columns
  std::vector<Index> q_rows;        // in group order
  std::vector<Index> e_rows;
  std::vector<Index> links;         // linking positions, ascending
  std::vector<Index> group_ptr;     // group g: Q rows [group_ptr[g], group_ptr[g+1])
  std::vector<Index> group_leaf;    // local leaf of group g, -1 for a Q row without a leaf
  Vector alpha;                     // per Q row: its leaf's coefficient (0 without)
  RowSparse aq;                     // Q rows x core
  RowSparse bc;                     // touched linking rows x core
  std::vector<Index> leaf_link_ptr, leaf_link_pos;  // per leaf: (local linking position, beta)
  std::vector<double> leaf_link_val;
  Matrix ae;                        // E rows x core (dense, until prepare())
  // prepare()
  std::vector<Index> free_cols;     // local core columns without bounds (F), ascending
  Matrix q1, r;                     // A_F^T Pi = Q1 R
  Eigen::ColPivHouseholderQR<Matrix>::PermutationType perm;
  Matrix z;                         // null-space basis (see prepare())
  Matrix p, bcz;                    // A_Q Z, B_c Z
  // factor()
  Vector dc, dq, leaf_theta, leaf_inv_dt, l11, l21, l22;
  Matrix y, h, v;
  // solve()
  Vector uc, ut, yq, ye, hc, ht, tq, tc, up;

  [[nodiscard]] Index dof() const { return static_cast<Index>(core.size() - e_rows.size()); }

  // x <- M_g^-1 x for every row group (M_g = diag(d) + theta alpha alpha^T = L L^T; the
  // factor is stored as 1/l11, l21, 1/l22).
  void applyGroupInverse(Vector& x) const {
    const auto groups = static_cast<Index>(group_leaf.size());
    for (Index g = 0; g < groups; ++g) {
      const Index q = group_ptr[static_cast<std::size_t>(g)];
      if (group_ptr[static_cast<std::size_t>(g) + 1] - q == 1) {
        x[q] *= l11[g] * l11[g];
      } else {
        const double x1 = x[q] * l11[g];
        const double x2 = (x[q + 1] - l21[g] * x1) * l22[g] * l22[g];
        x[q] = (x1 - l21[g] * x2) * l11[g];
        x[q + 1] = x2;
      }
    }
  }
};

ReducedNormalSolver::~ReducedNormalSolver() = default;

ReducedNormalSolver::ReducedNormalSolver(const SparseMatrix& a, const std::vector<char>& linking,
                                         std::vector<char> free_columns)
    : a_(a), free_(std::move(free_columns)) {
  const Stopwatch clock;
  const Index n = a.cols(), m = a.rows();
  const auto sz = [](Index v) { return static_cast<std::size_t>(v); };
  std::vector<Index> block_count(sz(n), 0), total_count(sz(n), 0);
  for (Index j = 0; j < n; ++j) {
    for (SparseMatrix::InnerIterator it(a, j); it; ++it) {
      ++total_count[sz(j)];
      if (linking[sz(it.row())] == 0) ++block_count[sz(j)];
    }
  }
  // kind: 0 unused, 1 private, 2 linking only, 3 block variable
  std::vector<char> kind(sz(n), 0);
  for (Index j = 0; j < n; ++j) {
    if (total_count[sz(j)] == 0) continue;
    if (block_count[sz(j)] == 0) {
      kind[sz(j)] = 2;
      linking_only_.push_back(j);
    } else {
      kind[sz(j)] = total_count[sz(j)] == 1 ? 1 : 3;
    }
  }
  const SparseMatrix at = a.transpose();  // column i = row i of A
  link_pos_of_row_.assign(sz(m), -1);
  priv_ptr_.assign(sz(m) + 1, 0);
  DisjointSets sets(n);
  std::vector<char> is_q(sz(m), 0), in_eq(sz(n), 0);
  for (Index i = 0; i < m; ++i) {
    if (linking[sz(i)] != 0) {
      link_pos_of_row_[sz(i)] = static_cast<Index>(linking_rows_.size());
      linking_rows_.push_back(i);
      priv_ptr_[sz(i) + 1] = static_cast<Index>(priv_col_.size());
      continue;
    }
    Index first = -1;
    for (SparseMatrix::InnerIterator it(at, i); it; ++it) {
      const Index j = it.row();
      if (kind[sz(j)] == 1) {
        priv_col_.push_back(j);
        priv_val_.push_back(it.value() * it.value());
        is_q[sz(i)] = 1;
      } else if (first < 0) {
        first = j;
      } else {
        sets.unite(j, first);
      }
    }
    priv_ptr_[sz(i) + 1] = static_cast<Index>(priv_col_.size());
    if (is_q[sz(i)] == 0) {
      for (SparseMatrix::InnerIterator it(at, i); it; ++it) in_eq[sz(it.row())] = 1;
    }
  }
  // Leaves: block variables in no E row, at most one per Q row (greedy), in at most two Q rows.
  std::vector<char> leaf(sz(n), 0);
  for (Index j = 0; j < n; ++j) leaf[sz(j)] = kind[sz(j)] == 3 && in_eq[sz(j)] == 0;
  std::vector<Index> leaf_rows(sz(n), 0);
  for (Index i = 0; i < m; ++i) {
    if (linking[sz(i)] != 0 || is_q[sz(i)] == 0) continue;
    bool seen = false;
    for (SparseMatrix::InnerIterator it(at, i); it; ++it) {
      if (leaf[sz(it.row())] == 0) continue;
      if (seen) leaf[sz(it.row())] = 0;
      seen = true;
    }
  }
  for (Index i = 0; i < m; ++i) {
    if (linking[sz(i)] != 0 || is_q[sz(i)] == 0) continue;
    for (SparseMatrix::InnerIterator it(at, i); it; ++it)
      if (leaf[sz(it.row())] != 0) ++leaf_rows[sz(it.row())];
  }
  for (Index j = 0; j < n; ++j)
    if (leaf[sz(j)] != 0 && leaf_rows[sz(j)] > 2) leaf[sz(j)] = 0;

  // Blocks in the order of their first row; rows with private columns only are "lonely".
  std::vector<Index> block_of_root(sz(n), -1);
  std::vector<Index> row_block(sz(m), -1);
  for (Index i = 0; i < m; ++i) {
    if (linking[sz(i)] != 0) continue;
    Index var = -1;
    for (SparseMatrix::InnerIterator it(at, i); it; ++it)
      if (kind[sz(it.row())] == 3) {
        var = it.row();
        break;
      }
    if (var < 0) {
      lonely_rows_.push_back(i);
      continue;
    }
    const auto root = sz(sets.find(var));
    if (block_of_root[root] < 0) {
      block_of_root[root] = static_cast<Index>(blocks_.size());
      blocks_.push_back(std::make_unique<Block>());
    }
    row_block[sz(i)] = block_of_root[root];
  }
  std::vector<Index> local(sz(n), -1);
  for (Index j = 0; j < n; ++j) {
    if (kind[sz(j)] != 3) continue;
    Block& b = *blocks_[sz(block_of_root[sz(sets.find(j))])];
    std::vector<Index>& list = leaf[sz(j)] != 0 ? b.leaves : b.core;
    local[sz(j)] = static_cast<Index>(list.size());
    list.push_back(j);
  }
  // Q rows grouped per leaf (its one or two rows), then the Q rows without a leaf.
  std::vector<Index> leaf_of_row(sz(m), -1);
  for (Index i = 0; i < m; ++i) {
    if (row_block[sz(i)] < 0 || is_q[sz(i)] == 0) continue;
    for (SparseMatrix::InnerIterator it(at, i); it; ++it)
      if (leaf[sz(it.row())] != 0) leaf_of_row[sz(i)] = it.row();
  }
  const auto num_links = static_cast<Index>(linking_rows_.size());
  std::vector<Index> local_link(sz(num_links), -1);
  double largest_rows = 0, largest_vars = 0;
  for (Index bi = 0; bi < static_cast<Index>(blocks_.size()); ++bi) {
    Block& b = *blocks_[sz(bi)];
    const auto nl = static_cast<Index>(b.leaves.size());
    std::vector<std::vector<Index>> group_rows(sz(nl));
    std::vector<Index> lone;
    b.group_ptr.assign(1, 0);
    for (Index i = 0; i < m; ++i) {
      if (row_block[sz(i)] != bi) continue;
      if (is_q[sz(i)] == 0) {
        b.e_rows.push_back(i);
      } else if (leaf_of_row[sz(i)] >= 0) {
        group_rows[sz(local[sz(leaf_of_row[sz(i)])])].push_back(i);
      } else {
        lone.push_back(i);
      }
    }
    for (Index t = 0; t < nl; ++t) {
      for (const Index i : group_rows[sz(t)]) b.q_rows.push_back(i);
      b.group_ptr.push_back(static_cast<Index>(b.q_rows.size()));
      b.group_leaf.push_back(t);
    }
    for (const Index i : lone) {
      b.q_rows.push_back(i);
      b.group_ptr.push_back(static_cast<Index>(b.q_rows.size()));
      b.group_leaf.push_back(-1);
    }
    const auto nq = static_cast<Index>(b.q_rows.size()), nc = static_cast<Index>(b.core.size()),
               ne = static_cast<Index>(b.e_rows.size());
    b.alpha = Vector::Zero(nq);
    std::vector<Triplet> trip;
    for (Index q = 0; q < nq; ++q) {
      for (SparseMatrix::InnerIterator it(at, b.q_rows[sz(q)]); it; ++it) {
        const Index j = it.row();
        if (kind[sz(j)] != 3) continue;
        if (leaf[sz(j)] != 0) {
          b.alpha[q] = it.value();
        } else {
          trip.emplace_back(q, local[sz(j)], it.value());
        }
      }
    }
    b.aq.resize(nq, nc);
    b.aq.setFromTriplets(trip.begin(), trip.end());
    b.ae = Matrix::Zero(ne, nc);
    for (Index e = 0; e < ne; ++e) {
      for (SparseMatrix::InnerIterator it(at, b.e_rows[sz(e)]); it; ++it) b.ae(e, local[sz(it.row())]) += it.value();
    }
    // Linking entries of the block's variables.
    for (const Index j : b.core)
      for (SparseMatrix::InnerIterator it(a, j); it; ++it)
        if (linking[sz(it.row())] != 0) b.links.push_back(link_pos_of_row_[sz(it.row())]);
    for (const Index j : b.leaves)
      for (SparseMatrix::InnerIterator it(a, j); it; ++it)
        if (linking[sz(it.row())] != 0) b.links.push_back(link_pos_of_row_[sz(it.row())]);
    std::sort(b.links.begin(), b.links.end());
    b.links.erase(std::unique(b.links.begin(), b.links.end()), b.links.end());
    for (std::size_t p = 0; p < b.links.size(); ++p) local_link[sz(b.links[p])] = static_cast<Index>(p);
    const auto nlb = static_cast<Index>(b.links.size());
    trip.clear();
    for (Index c = 0; c < nc; ++c)
      for (SparseMatrix::InnerIterator it(a, b.core[sz(c)]); it; ++it)
        if (linking[sz(it.row())] != 0) trip.emplace_back(local_link[sz(link_pos_of_row_[sz(it.row())])], c, it.value());
    b.bc.resize(nlb, nc);
    b.bc.setFromTriplets(trip.begin(), trip.end());
    b.leaf_link_ptr.assign(1, 0);
    for (const Index j : b.leaves) {
      for (SparseMatrix::InnerIterator it(a, j); it; ++it) {
        if (linking[sz(it.row())] == 0) continue;
        b.leaf_link_pos.push_back(local_link[sz(link_pos_of_row_[sz(it.row())])]);
        b.leaf_link_val.push_back(it.value());
      }
      b.leaf_link_ptr.push_back(static_cast<Index>(b.leaf_link_pos.size()));
    }
    if (ne > nc) applicable_ = false;
    const double dof = static_cast<double>(std::max<Index>(0, nc - ne));
    const double nlbd = static_cast<double>(nlb);
    flops_ += nlbd * nlbd * dof + static_cast<double>(nc + nq) * dof * dof + dof * dof * dof / 3.0 + nlbd * dof * dof;
    largest_rows = std::max(largest_rows, static_cast<double>(nq + ne));
    largest_vars = std::max(largest_vars, static_cast<double>(nc + nl));
  }
  const auto nld = static_cast<double>(num_links);
  flops_ += nld * nld * nld / 3.0;
  lonely_d_ = Vector::Zero(static_cast<Index>(lonely_rows_.size()));
  stats_.num_blocks = static_cast<Index>(blocks_.size());
  stats_.num_rowless_variables = static_cast<Index>(linking_only_.size());
  stats_.largest_block_rows = static_cast<Index>(largest_rows);
  stats_.largest_block_variables = static_cast<Index>(largest_vars);
  stats_.num_linking_rows = num_links;
  stats_.schur_size = num_links;
  stats_.reduced_flops = flops_;
  stats_.newton = InteriorPointNewton::Reduced;
  stats_.analysis_seconds = clock.seconds();
}

bool ReducedNormalSolver::prepare() {
  if (prepared_ != 0) return prepared_ > 0;  // once: a failed setup has consumed the blocks' A_E
  prepared_ = prepareBlocks() ? 1 : -1;
  return prepared_ > 0;
}

bool ReducedNormalSolver::prepareBlocks() {
  const Stopwatch clock;
  for (auto& bp : blocks_) {
    Block& b = *bp;
    const auto nc = static_cast<Index>(b.core.size()), ne = static_cast<Index>(b.e_rows.size());
    if (ne > nc) return false;
    // Null space of A_E = [A_F A_D] (free and bounded core columns, A_F of full row rank):
    // Z = [Z_F  -A_F^+ A_D; 0  I] with Z_F orthonormal. The bounded columns stay coordinates
    // of z, so the weight 1/theta of a bound, which grows without limit at the bound, lands on
    // the diagonal of H alone. (An orthonormal Z of all of A_E spread it over H, whose
    // rounding then swamped the proximal rho of the free directions: the Cholesky failed on
    // (3.20) minimising sum s with s at 0. A variable-reduction Z = [-A_B^-1 A_N; I] of the
    // free columns too lost the accuracy of the solves on (3.20) N = 10 after 30 iterations.)
    b.free_cols.clear();
    std::vector<Index> bounded;
    for (Index c = 0; c < nc; ++c)
      (free_[static_cast<std::size_t>(b.core[static_cast<std::size_t>(c)])] != 0 ? b.free_cols : bounded).push_back(c);
    const auto nf = static_cast<Index>(b.free_cols.size()), nd = static_cast<Index>(bounded.size());
    if (ne > nf) return false;
    b.z = Matrix::Zero(nc, nc - ne);
    if (ne == 0) {
      b.q1.resize(nf, 0);
      b.r.resize(0, 0);
      b.perm.setIdentity(0);
      for (Index k = 0; k < nf; ++k) b.z(b.free_cols[static_cast<std::size_t>(k)], k) = 1.0;
    } else {
      const Matrix aft = b.ae(Eigen::all, b.free_cols).transpose();
      Eigen::ColPivHouseholderQR<Matrix> qr(aft);
      qr.setThreshold(kRankThreshold);
      if (qr.rank() < ne) return false;
      const Matrix q = qr.householderQ() * Matrix::Identity(nf, nf);
      b.q1 = q.leftCols(ne);
      b.r = qr.matrixR().topLeftCorner(ne, ne).triangularView<Eigen::Upper>();
      b.perm = qr.colsPermutation();
      for (Index k = 0; k < nf; ++k) b.z.row(b.free_cols[static_cast<std::size_t>(k)]).head(nf - ne) = q.row(k).tail(nf - ne);
      if (nd > 0) {
        // -A_F^+ A_D = -Q1 R^-T Pi^T A_D
        Matrix t = b.perm.transpose() * b.ae(Eigen::all, bounded);
        b.r.triangularView<Eigen::Upper>().transpose().solveInPlace(t);
        const Matrix fd = -(b.q1 * t);
        for (Index k = 0; k < nf; ++k) b.z.row(b.free_cols[static_cast<std::size_t>(k)]).tail(nd) = fd.row(k);
      }
    }
    for (Index k = 0; k < nd; ++k) b.z(bounded[static_cast<std::size_t>(k)], nf - ne + k) = 1.0;
    b.ae.resize(0, 0);
    b.p = b.aq * b.z;
    b.bcz = b.bc * b.z;
    const Index dof = b.dof();
    const auto nq = static_cast<Index>(b.q_rows.size()), nl = static_cast<Index>(b.leaves.size());
    const auto groups = static_cast<Index>(b.group_leaf.size());
    b.dc.resize(nc);
    b.dq.resize(nq);
    b.leaf_theta.resize(nl);
    b.leaf_inv_dt.resize(nl);
    b.l11.resize(groups);
    b.l21.resize(groups);
    b.l22.resize(groups);
    b.y.resize(nc + nq, dof);
    b.h.resize(dof, dof);
    b.v.resize(static_cast<Index>(b.links.size()), dof);
    for (Vector* w : {&b.uc, &b.hc, &b.tc, &b.up}) w->resize(nc);
    for (Vector* w : {&b.yq, &b.tq}) w->resize(nq);
    b.ut.resize(nl);
    b.ht.resize(nl);
    b.ye.resize(static_cast<Index>(b.e_rows.size()));
  }
  const auto num_links = static_cast<Index>(linking_rows_.size());
  schur_.resize(num_links, num_links);
  rl_.resize(num_links);
  yl_.resize(num_links);
  stats_.analysis_seconds += clock.seconds();
  return true;
}

void ReducedNormalSolver::refreshColumns(std::span<const Index> cols) {
  for (const Index j : cols) {
    require(std::binary_search(linking_only_.begin(), linking_only_.end(), j),
            "ReducedNormalSolver::refreshColumns: only columns in linking rows alone can be refreshed");
  }
}

// H = Y^T Y and its Cholesky factor in place. H = Z^T K~ Z mixes weights 1/theta of active
// bounds (1e14 and more) with the proximal rho of free variables (1e-6): the rounding of Y^T Y
// can then swamp the smallest eigenvalues (MSD (3.20) minimising sum s, s at its bound). A
// failed factorisation is repeated with H + tau I, tau from 1e-13 max diag(H) up by 100 per
// try: a primal regularisation of the null-space directions of the order of that rounding (as
// rho; Friedlander & Orban 2012), whose effect the caller's iterative refinement removes.
bool ReducedNormalSolver::factorNullSpaceMatrix(Block& b) {
  syrkLowerTransposed(b.h, b.y, 1.0, 0.0);
  if (choleskyLower(b.h)) return true;
  double tau = 0.0;
  for (int attempt = 0; attempt < kMaxShifts; ++attempt) {
    syrkLowerTransposed(b.h, b.y, 1.0, 0.0);
    tau = attempt == 0 ? kShiftFraction * std::max(1.0, b.h.diagonal().maxCoeff()) : 100.0 * tau;
    b.h.diagonal().array() += tau;
    ++stats_.shifted_factorizations;
    if (choleskyLower(b.h)) return true;
  }
  return false;
}

bool ReducedNormalSolver::factor(const Vector& theta, double delta) {
  const Stopwatch block_clock;
  // Rows folded into the variables carry at least kRowRegularization (a dual regularisation as
  // delta, Friedlander & Orban 2012): their y is a residual divided by d_i, and d_i = 1e-10 of
  // an active row cost ten digits of it (the probe error of (3.20) MSD N = 10 fell from 3e-3 to
  // 1e-4 with the same iterates).
  const double row_delta = std::max(delta, kRowRegularization);
  const auto privateDiagonal = [&](Index row) {
    double d = row_delta;
    for (Index k = priv_ptr_[static_cast<std::size_t>(row)]; k < priv_ptr_[static_cast<std::size_t>(row) + 1]; ++k)
      d += theta[priv_col_[static_cast<std::size_t>(k)]] * priv_val_[static_cast<std::size_t>(k)];
    return d;
  };
  for (std::size_t k = 0; k < lonely_rows_.size(); ++k) lonely_d_[static_cast<Index>(k)] = privateDiagonal(lonely_rows_[k]);
  schur_.setZero();
  const auto num_links = static_cast<Index>(linking_rows_.size());
  for (auto& bp : blocks_) {
    Block& b = *bp;
    const auto nc = static_cast<Index>(b.core.size()), nq = static_cast<Index>(b.q_rows.size());
    const auto nl = static_cast<Index>(b.leaves.size()), groups = static_cast<Index>(b.group_leaf.size());
    for (Index c = 0; c < nc; ++c) b.dc[c] = 1.0 / theta[b.core[static_cast<std::size_t>(c)]];
    for (Index q = 0; q < nq; ++q) b.dq[q] = privateDiagonal(b.q_rows[static_cast<std::size_t>(q)]);
    for (Index t = 0; t < nl; ++t) b.leaf_theta[t] = theta[b.leaves[static_cast<std::size_t>(t)]];
    b.y.topRows(nc).noalias() = b.dc.cwiseSqrt().asDiagonal() * b.z;
    for (Index g = 0; g < groups; ++g) {
      const Index q = b.group_ptr[static_cast<std::size_t>(g)];
      const Index t = b.group_leaf[static_cast<std::size_t>(g)];
      const double th = t >= 0 ? b.leaf_theta[t] : 0.0;
      const double d1 = b.dq[q], a1 = b.alpha[q];
      // L L^T = diag(d) + theta alpha alpha^T in closed form: l22^2 = d2 + theta a2^2 d1 / (d1 +
      // theta a1^2) has no cancellation (the generic Cholesky would subtract l21^2).
      const double l11 = std::sqrt(d1 + th * a1 * a1);
      b.l11[g] = 1.0 / l11;
      double sum_dt = a1 * a1 / d1;  // D_t - 1/theta_t
      b.y.row(nc + q) = b.p.row(q) * b.l11[g];
      if (b.group_ptr[static_cast<std::size_t>(g) + 1] - q == 2) {
        const double d2 = b.dq[q + 1], a2 = b.alpha[q + 1];
        b.l21[g] = th * a1 * a2 / l11;
        b.l22[g] = 1.0 / std::sqrt(d2 + th * a2 * a2 * d1 / (d1 + th * a1 * a1));
        b.y.row(nc + q + 1) = (b.p.row(q + 1) - b.l21[g] * b.y.row(nc + q)) * b.l22[g];
        sum_dt += a2 * a2 / d2;
      }
      if (t >= 0) b.leaf_inv_dt[t] = th / (1.0 + th * sum_dt);  // 1 / D_t
    }
    if (!b.y.allFinite() || !factorNullSpaceMatrix(b)) return false;
    if (b.links.empty()) continue;
    b.v = b.bcz;
    for (Index g = 0; g < groups; ++g) {
      const Index t = b.group_leaf[static_cast<std::size_t>(g)];
      if (t < 0) continue;
      const Index lo = b.leaf_link_ptr[static_cast<std::size_t>(t)], hi = b.leaf_link_ptr[static_cast<std::size_t>(t) + 1];
      if (lo == hi) continue;
      const Index q = b.group_ptr[static_cast<std::size_t>(g)];
      Eigen::RowVectorXd kz = (b.alpha[q] / b.dq[q]) * b.p.row(q);
      if (b.group_ptr[static_cast<std::size_t>(g) + 1] - q == 2) kz += (b.alpha[q + 1] / b.dq[q + 1]) * b.p.row(q + 1);
      kz *= b.leaf_inv_dt[t];
      for (Index k = lo; k < hi; ++k) {
        const Index pos = b.leaf_link_pos[static_cast<std::size_t>(k)];
        const double beta = b.leaf_link_val[static_cast<std::size_t>(k)];
        b.v.row(pos) -= beta * kz;
        for (Index k2 = lo; k2 < hi; ++k2) {
          const Index pos2 = b.leaf_link_pos[static_cast<std::size_t>(k2)];
          const Index gi = b.links[static_cast<std::size_t>(pos)], gj = b.links[static_cast<std::size_t>(pos2)];
          if (gi >= gj) schur_(gi, gj) += beta * b.leaf_link_val[static_cast<std::size_t>(k2)] * b.leaf_inv_dt[t];
        }
      }
    }
    solveRightLowerTransposed(b.h, b.v);
    const auto nlb = static_cast<Index>(b.links.size());
    if (nlb == num_links) {  // links ascending and complete: the identity map
      syrkLowerAdd(schur_.data(), schur_.outerStride(), b.v, 1.0);
    } else if (2 * nlb >= num_links) {
      // Most linking rows: V with zero rows for the others, one dsyrk into S (a scalar
      // scatter of V V^T took a third of the factorisation time on (3.20), N = 10).
      spread_.setZero(num_links, b.v.cols());
      for (Index r = 0; r < nlb; ++r) spread_.row(b.links[static_cast<std::size_t>(r)]) = b.v.row(r);
      syrkLowerAdd(schur_.data(), schur_.outerStride(), spread_, 1.0);
    } else if (b.v.cols() > 0) {
      Matrix local = Matrix::Zero(nlb, nlb);
      syrkLowerAdd(local.data(), local.outerStride(), b.v, 1.0);
      for (Index c = 0; c < nlb; ++c)
        for (Index r = c; r < nlb; ++r) schur_(b.links[static_cast<std::size_t>(r)], b.links[static_cast<std::size_t>(c)]) += local(r, c);
    }
  }
  stats_.block_seconds += block_clock.seconds();
  const Stopwatch schur_clock;
  for (const Index j : linking_only_) {
    const Index lo = a_.outerIndexPtr()[j], hi = a_.outerIndexPtr()[j + 1];
    const double* val = a_.valuePtr();
    const auto* row = a_.innerIndexPtr();
    for (Index q = lo; q < hi; ++q) {
      const double vq = theta[j] * val[q];
      const Index pq = link_pos_of_row_[static_cast<std::size_t>(row[q])];
      for (Index p = lo; p < hi; ++p) {
        const Index pp = link_pos_of_row_[static_cast<std::size_t>(row[p])];
        if (pp >= pq) schur_(pp, pq) += vq * val[p];
      }
    }
  }
  schur_.diagonal().array() += delta;
  const bool ok = schur_.allFinite() && choleskyLower(schur_);
  stats_.schur_seconds += schur_clock.seconds();
  return ok;
}

void ReducedNormalSolver::blockSolve(Block& b, const Vector& rhs, bool with_links) {
  const auto nq = static_cast<Index>(b.q_rows.size()), ne = static_cast<Index>(b.e_rows.size());
  const auto nl = static_cast<Index>(b.leaves.size()), groups = static_cast<Index>(b.group_leaf.size());
  // h = A_L^T y_L on the block's variables.
  b.hc.setZero();
  b.ht.setZero();
  if (with_links && !b.links.empty()) {
    Vector ylb(static_cast<Index>(b.links.size()));
    for (std::size_t p = 0; p < b.links.size(); ++p) ylb[static_cast<Index>(p)] = yl_[b.links[p]];
    b.hc.noalias() = b.bc.transpose() * ylb;
    for (Index t = 0; t < nl; ++t)
      for (Index k = b.leaf_link_ptr[static_cast<std::size_t>(t)]; k < b.leaf_link_ptr[static_cast<std::size_t>(t) + 1]; ++k)
        b.ht[t] += b.leaf_link_val[static_cast<std::size_t>(k)] * ylb[b.leaf_link_pos[static_cast<std::size_t>(k)]];
  }
  // theta alpha h_t per Q row.
  Vector& shift = b.yq;
  for (Index g = 0; g < groups; ++g) {
    const Index t = b.group_leaf[static_cast<std::size_t>(g)];
    for (Index q = b.group_ptr[static_cast<std::size_t>(g)]; q < b.group_ptr[static_cast<std::size_t>(g) + 1]; ++q)
      shift[q] = t >= 0 ? b.leaf_theta[t] * b.alpha[q] * b.ht[t] : 0.0;
  }
  // u_p = A_F^+ r_E on the free columns, 0 on the bounded ones (once per solve: the second
  // pass has the same r_E).
  Vector& up = b.up;
  if (!with_links || b.links.empty()) {
    up.setZero();
    if (ne > 0) {
      Vector re(ne);
      for (Index e = 0; e < ne; ++e) re[e] = rhs[b.e_rows[static_cast<std::size_t>(e)]];
      Vector s = b.perm.transpose() * re;
      b.r.triangularView<Eigen::Upper>().transpose().solveInPlace(s);
      const Vector uf = b.q1 * s;
      for (std::size_t k = 0; k < b.free_cols.size(); ++k) up[b.free_cols[k]] = uf[static_cast<Index>(k)];
    }
  }
  // g~ - K~ u_p = h_c + A_Qc^T G (r_Q - theta alpha h_t - A_Qc u_p) - D_c u_p.
  for (Index q = 0; q < nq; ++q) b.tq[q] = rhs[b.q_rows[static_cast<std::size_t>(q)]] - shift[q];
  b.tq.noalias() -= b.aq * up;
  b.applyGroupInverse(b.tq);
  b.tc = b.hc;
  b.tc.noalias() += b.aq.transpose() * b.tq;
  b.tc -= b.dc.cwiseProduct(up);
  Vector z = b.z.transpose() * b.tc;
  b.h.triangularView<Eigen::Lower>().solveInPlace(z);
  b.h.triangularView<Eigen::Lower>().adjoint().solveInPlace(z);
  b.uc = up;
  b.uc.noalias() += b.z * z;
  // rho = r_Q - A_Qc u_c; u_t = theta alpha^T G rho + h_t / D_t; y_Q = G (rho - theta alpha h_t).
  for (Index q = 0; q < nq; ++q) b.tq[q] = rhs[b.q_rows[static_cast<std::size_t>(q)]];
  b.tq.noalias() -= b.aq * b.uc;
  if (with_links) {
    b.yq = b.tq - shift;
    b.applyGroupInverse(b.yq);
  }
  b.applyGroupInverse(b.tq);
  for (Index g = 0; g < groups; ++g) {
    const Index t = b.group_leaf[static_cast<std::size_t>(g)];
    if (t < 0) continue;
    double s = 0.0;
    for (Index q = b.group_ptr[static_cast<std::size_t>(g)]; q < b.group_ptr[static_cast<std::size_t>(g) + 1]; ++q)
      s += b.alpha[q] * b.tq[q];
    b.ut[t] = b.leaf_theta[t] * s + b.ht[t] * b.leaf_inv_dt[t];
  }
  if (!with_links || ne == 0) return;
  // A_E^T y_E = xi = D_c u_c - A_Qc^T y_Q - h_c (consistent): its free rows A_F^T y_E = xi_F,
  // y_E = Pi R^-1 Q1^T xi_F.
  b.tc = b.dc.cwiseProduct(b.uc) - b.hc;
  b.tc.noalias() -= b.aq.transpose() * b.yq;
  Vector s = b.q1.transpose() * b.tc(b.free_cols);
  b.r.triangularView<Eigen::Upper>().solveInPlace(s);
  b.ye = b.perm * s;
}

void ReducedNormalSolver::solve(Vector& rhs) {
  const Stopwatch clock;
  const auto num_links = static_cast<Index>(linking_rows_.size());
  for (Index p = 0; p < num_links; ++p) rl_[p] = rhs[linking_rows_[static_cast<std::size_t>(p)]];
  for (auto& bp : blocks_) {
    Block& b = *bp;
    if (b.links.empty()) continue;
    blockSolve(b, rhs, false);
    Vector act = b.bc * b.uc;
    for (Index t = 0; t < static_cast<Index>(b.leaves.size()); ++t)
      for (Index k = b.leaf_link_ptr[static_cast<std::size_t>(t)]; k < b.leaf_link_ptr[static_cast<std::size_t>(t) + 1]; ++k)
        act[b.leaf_link_pos[static_cast<std::size_t>(k)]] += b.leaf_link_val[static_cast<std::size_t>(k)] * b.ut[t];
    for (std::size_t p = 0; p < b.links.size(); ++p) rl_[b.links[p]] -= act[static_cast<Index>(p)];
  }
  yl_ = rl_;
  if (num_links > 0) {
    schur_.triangularView<Eigen::Lower>().solveInPlace(yl_);
    schur_.triangularView<Eigen::Lower>().adjoint().solveInPlace(yl_);
  }
  for (auto& bp : blocks_) {
    Block& b = *bp;
    blockSolve(b, rhs, true);
    for (std::size_t q = 0; q < b.q_rows.size(); ++q) rhs[b.q_rows[q]] = b.yq[static_cast<Index>(q)];
    for (std::size_t e = 0; e < b.e_rows.size(); ++e) rhs[b.e_rows[e]] = b.ye[static_cast<Index>(e)];
  }
  for (std::size_t k = 0; k < lonely_rows_.size(); ++k) rhs[lonely_rows_[k]] /= lonely_d_[static_cast<Index>(k)];
  for (Index p = 0; p < num_links; ++p) rhs[linking_rows_[static_cast<std::size_t>(p)]] = yl_[p];
  stats_.solve_seconds += clock.seconds();
}

}  // namespace safeset::detail
