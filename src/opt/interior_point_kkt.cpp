// Structured normal equations of the interior point method (see interior_point_kkt.hpp).
#include "interior_point_kkt.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <numeric>
#include <thread>

#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"

namespace safeset::detail {

namespace {

// Entry of a block variable in a linking row (local variable, local linking position).
struct LinkEntry {
  Index var;
  Index pos;
  double value;
};

using SparseLlt = Eigen::SimplicialLLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>>;

}  // namespace

struct StructuredNormalSolver::Block {
  std::vector<Index> rows;   // internal rows, ascending
  std::vector<Index> vars;   // internal variables, ascending
  std::vector<Index> links;  // linking positions touched, ascending
  std::vector<LinkEntry> link_entries;
  bool dense = true;
  Index nonzeros = 0;
  Matrix ad;        // dense A_b (rows x vars)
  SparseMatrix as;  // sparse A_b
  Matrix f;         // dense: lower triangle holds L_b
  SparseLlt llt;    // sparse: P M_b P^T = L L^T
  bool analyzed = false;
  Vector theta_local;  // sparse: theta of the block's variables
  Matrix w;            // W_b = L_b^{-1} P_b M_bL (rows x links)
  Vector z;            // solve workspace (rows)
  Vector yl;           // solve workspace (links)
  double work = 0.0;   // flop estimate of one factorisation (for the chunk split)
};

struct StructuredNormalSolver::Chunk {
  std::size_t first = 0, last = 0;  // blocks [first, last)
  Matrix s;                         // this chunk's sum of W_b^T W_b (lower triangle)
  std::vector<double> work_buffer, mlb_buffer, tmp_buffer;
  bool ok = true;
};

StructuredNormalSolver::~StructuredNormalSolver() = default;

StructuredNormalSolver::StructuredNormalSolver(const SparseMatrix& a, const std::vector<char>& linking,
                                               const InteriorPointOptions& options)
    : a_(a), m_(a.rows()), threads_(std::max(1, options.threads)) {
  const Index n = a.cols();
  // Union-find over variables and rows (node n + i for row i), joined by the entries of the
  // non-linking rows: no row-major copy of A is needed.
  DisjointSets sets(n + m_);
  for (Index j = 0; j < n; ++j) {
    for (SparseMatrix::InnerIterator it(a, j); it; ++it) {
      if (linking[static_cast<std::size_t>(it.row())] == 0) sets.unite(j, n + it.row());
    }
  }
  // Blocks in the order of their first row; a row without entries (none after the solver's
  // presolve) forms a block of its own.
  std::vector<Index> block_of_root(static_cast<std::size_t>(n + m_), -1);
  local_row_.assign(static_cast<std::size_t>(m_), -1);
  std::vector<Index> link_pos(static_cast<std::size_t>(m_), -1);
  for (Index i = 0; i < m_; ++i) {
    if (linking[static_cast<std::size_t>(i)] != 0) {
      link_pos[static_cast<std::size_t>(i)] = static_cast<Index>(linking_rows_.size());
      linking_rows_.push_back(i);
      continue;
    }
    const auto root = static_cast<std::size_t>(sets.find(n + i));
    if (block_of_root[root] < 0) {
      block_of_root[root] = static_cast<Index>(blocks_.size());
      blocks_.push_back(std::make_unique<Block>());
    }
    Block& blk = *blocks_[static_cast<std::size_t>(block_of_root[root])];
    local_row_[static_cast<std::size_t>(i)] = static_cast<Index>(blk.rows.size());
    blk.rows.push_back(i);
  }
  const auto num_links = static_cast<Index>(linking_rows_.size());
  std::vector<Index> block_of_var(static_cast<std::size_t>(n), -1);
  std::vector<Index> local_var(static_cast<std::size_t>(n), -1);
  link_ptr_.assign(static_cast<std::size_t>(n) + 1, 0);
  for (Index j = 0; j < n; ++j) {
    const Index b = block_of_root[static_cast<std::size_t>(sets.find(j))];
    if (b >= 0) {
      Block& blk = *blocks_[static_cast<std::size_t>(b)];
      block_of_var[static_cast<std::size_t>(j)] = b;
      local_var[static_cast<std::size_t>(j)] = static_cast<Index>(blk.vars.size());
      blk.vars.push_back(j);
    } else {
      ++stats_.num_rowless_variables;
    }
    for (SparseMatrix::InnerIterator it(a, j); it; ++it) {
      const Index p = link_pos[static_cast<std::size_t>(it.row())];
      if (p < 0) continue;
      link_pos_.push_back(p);
      link_val_.push_back(it.value());
    }
    link_ptr_[static_cast<std::size_t>(j) + 1] = static_cast<Index>(link_pos_.size());
  }
  // Per block: the linking rows it touches and its matrix, dense or sparse.
  std::vector<Index> local_link(static_cast<std::size_t>(num_links), -1);
  for (auto& bp : blocks_) {
    Block& blk = *bp;
    const auto rows = static_cast<Index>(blk.rows.size());
    const auto vars = static_cast<Index>(blk.vars.size());
    for (Index k = 0; k < vars; ++k) {
      const auto j = static_cast<std::size_t>(blk.vars[static_cast<std::size_t>(k)]);
      for (Index q = link_ptr_[j]; q < link_ptr_[j + 1]; ++q) blk.links.push_back(link_pos_[static_cast<std::size_t>(q)]);
      for (SparseMatrix::InnerIterator it(a, static_cast<Index>(j)); it; ++it) {
        if (link_pos[static_cast<std::size_t>(it.row())] < 0) ++blk.nonzeros;
      }
    }
    std::sort(blk.links.begin(), blk.links.end());
    blk.links.erase(std::unique(blk.links.begin(), blk.links.end()), blk.links.end());
    for (std::size_t p = 0; p < blk.links.size(); ++p) local_link[static_cast<std::size_t>(blk.links[p])] = static_cast<Index>(p);
    for (Index k = 0; k < vars; ++k) {
      const auto j = static_cast<std::size_t>(blk.vars[static_cast<std::size_t>(k)]);
      for (Index q = link_ptr_[j]; q < link_ptr_[j + 1]; ++q) {
        blk.link_entries.push_back({k, local_link[static_cast<std::size_t>(link_pos_[static_cast<std::size_t>(q)])],
                                    link_val_[static_cast<std::size_t>(q)]});
      }
    }
    // Dense when small, unless the block is a sparse chain (banded in time), where the sparse
    // factorisation does far fewer flops than a dense syrk.
    blk.dense = rows <= options.dense_block_max_rows &&
                (rows <= 64 || 10 * blk.nonzeros >= rows * vars);
    const auto nl = static_cast<Index>(blk.links.size());
    const auto drows = static_cast<double>(rows), dnl = static_cast<double>(nl);
    if (blk.dense) {
      blk.work = drows * drows * static_cast<double>(vars + nl) + drows * dnl * dnl;
      stats_.block_flops += blk.work + drows * drows * drows / 3.0;
    } else {
      ++stats_.num_sparse_blocks;
      blk.work = 50.0 * static_cast<double>(blk.nonzeros) * static_cast<double>(std::max<Index>(nl, 1)) +
                 drows * dnl * dnl;
      stats_.block_flops += blk.work;
      stats_.sparse_block_flops += blk.work;
    }
    for (const Index p : blk.links) local_link[static_cast<std::size_t>(p)] = -1;
    stats_.largest_block_rows = std::max(stats_.largest_block_rows, rows);
    stats_.largest_block_variables = std::max(stats_.largest_block_variables, vars);
  }
  stats_.block_flops += static_cast<double>(num_links) * static_cast<double>(num_links) *
                        static_cast<double>(num_links) / 3.0;
  stats_.num_blocks = static_cast<Index>(blocks_.size());
  stats_.num_linking_rows = num_links;
  stats_.schur_size = num_links;
  stats_.poor_structure = stats_.largest_block_rows > options.large_block_rows;

  // A fixed split of the blocks into chunks of similar work, independent of the thread count
  // (each chunk sums its Schur contributions in block order, the chunks are added in order:
  // the same answer for every thread count). The chunk sums take num_links^2 doubles each.
  const double s_bytes = 8.0 * static_cast<double>(num_links) * static_cast<double>(num_links);
  const auto max_chunks = static_cast<std::size_t>(std::clamp(2.0e8 / std::max(s_bytes, 1.0), 1.0, 8.0));
  const std::size_t num_chunks = std::max<std::size_t>(1, std::min(max_chunks, blocks_.size()));
  double total = 0.0;
  for (const auto& bp : blocks_) total += bp->work;
  chunks_.resize(num_chunks);
  std::size_t next = 0;
  double done = 0.0;
  for (std::size_t c = 0; c < num_chunks; ++c) {
    Chunk& ch = chunks_[c];
    ch.first = next;
    const double target = total * static_cast<double>(c + 1) / static_cast<double>(num_chunks);
    while (next < blocks_.size() && (c + 1 == num_chunks || done + 0.5 * blocks_[next]->work <= target)) {
      done += blocks_[next]->work;
      ++next;
    }
    ch.last = next;
  }
}

void StructuredNormalSolver::allocate() {
  const auto num_links = static_cast<Index>(linking_rows_.size());
  for (auto& bp : blocks_) {
    Block& blk = *bp;
    const auto rows = static_cast<Index>(blk.rows.size());
    const auto vars = static_cast<Index>(blk.vars.size());
    const auto nl = static_cast<Index>(blk.links.size());
    if (blk.dense) {
      blk.ad.setZero(rows, vars);
      for (Index k = 0; k < vars; ++k) {
        for (SparseMatrix::InnerIterator it(a_, blk.vars[static_cast<std::size_t>(k)]); it; ++it) {
          const Index r = local_row_[static_cast<std::size_t>(it.row())];
          if (r >= 0) blk.ad(r, k) = it.value();
        }
      }
      blk.f.resize(rows, rows);
    } else {
      std::vector<Triplet> triplets;
      triplets.reserve(static_cast<std::size_t>(blk.nonzeros));
      for (Index k = 0; k < vars; ++k) {
        for (SparseMatrix::InnerIterator it(a_, blk.vars[static_cast<std::size_t>(k)]); it; ++it) {
          const Index r = local_row_[static_cast<std::size_t>(it.row())];
          if (r >= 0) triplets.emplace_back(static_cast<int>(r), static_cast<int>(k), it.value());
        }
      }
      blk.as.resize(rows, vars);
      blk.as.setFromTriplets(triplets.begin(), triplets.end());
      blk.theta_local.resize(vars);
    }
    blk.w.resize(rows, nl);
    blk.z.resize(rows);
    blk.yl.resize(nl);
  }
  for (Chunk& ch : chunks_) {
    std::size_t work_size = 0, mlb_size = 0, tmp_size = 0;
    for (std::size_t b = ch.first; b < ch.last; ++b) {
      const Block& blk = *blocks_[b];
      const std::size_t rows = blk.rows.size(), nl = blk.links.size();
      if (blk.dense) work_size = std::max(work_size, rows * blk.vars.size());
      mlb_size = std::max(mlb_size, rows * nl);
      if (nl != static_cast<std::size_t>(num_links)) tmp_size = std::max(tmp_size, nl * nl);
    }
    ch.work_buffer.resize(work_size);
    ch.mlb_buffer.resize(mlb_size);
    ch.tmp_buffer.resize(tmp_size);
    ch.s.resize(num_links, num_links);
  }
  schur_.resize(num_links, num_links);
  rl_.resize(num_links);
  allocated_ = true;
}

void StructuredNormalSolver::factorChunk(Chunk& ch, const Vector& theta, double delta) {
  const auto num_links = static_cast<Index>(linking_rows_.size());
  ch.ok = true;
  ch.s.setZero();
  for (std::size_t bi = ch.first; bi < ch.last; ++bi) {
    Block& b = *blocks_[bi];
    const auto rows = static_cast<Index>(b.rows.size());
    const auto vars = static_cast<Index>(b.vars.size());
    const auto nl = static_cast<Index>(b.links.size());
    Eigen::Map<Matrix> mlb(ch.mlb_buffer.data(), nl, rows);  // M_Lb
    mlb.setZero();
    if (b.dense) {
      // M_b = (A_b Theta^1/2)(A_b Theta^1/2)^T by a symmetric rank update (BLAS-3 like syrk).
      Eigen::Map<Matrix> scaled(ch.work_buffer.data(), rows, vars);
      for (Index k = 0; k < vars; ++k) {
        scaled.col(k) = std::sqrt(theta[b.vars[static_cast<std::size_t>(k)]]) * b.ad.col(k);
      }
      b.f.setZero();
      b.f.selfadjointView<Eigen::Lower>().rankUpdate(scaled);
      b.f.diagonal().array() += delta;
      Eigen::LLT<Eigen::Ref<Matrix>, Eigen::Lower> llt(b.f);
      if (llt.info() != Eigen::Success) {
        ch.ok = false;
        return;
      }
      for (const LinkEntry& e : b.link_entries) {
        mlb.row(e.pos) += (theta[b.vars[static_cast<std::size_t>(e.var)]] * e.value) * b.ad.col(e.var).transpose();
      }
      b.w = mlb.transpose();
      b.f.triangularView<Eigen::Lower>().solveInPlace(b.w);
    } else {
      for (Index k = 0; k < vars; ++k) b.theta_local[k] = theta[b.vars[static_cast<std::size_t>(k)]];
      SparseMatrix scaled = b.as * b.theta_local.asDiagonal();
      SparseMatrix mb = scaled * b.as.transpose();
      SparseMatrix identity(rows, rows);
      identity.setIdentity();
      mb += delta * identity;
      if (!b.analyzed) {
        b.llt.analyzePattern(mb);
        b.analyzed = true;
      }
      b.llt.factorize(mb);
      if (b.llt.info() != Eigen::Success) {
        ch.ok = false;
        return;
      }
      for (const LinkEntry& e : b.link_entries) {
        const double s = b.theta_local[e.var] * e.value;
        for (SparseMatrix::InnerIterator it(b.as, e.var); it; ++it) mlb(e.pos, it.row()) += s * it.value();
      }
      if (nl > 0) {
        b.w = b.llt.permutationP() * mlb.transpose();
        b.llt.matrixL().solveInPlace(b.w);
      }
    }
    if (nl == 0) continue;
    if (nl == num_links) {
      ch.s.selfadjointView<Eigen::Lower>().rankUpdate(b.w.transpose(), 1.0);
    } else {
      Eigen::Map<Matrix> tmp(ch.tmp_buffer.data(), nl, nl);
      tmp.setZero();
      tmp.selfadjointView<Eigen::Lower>().rankUpdate(b.w.transpose(), 1.0);
      for (Index q = 0; q < nl; ++q) {
        const Index cq = b.links[static_cast<std::size_t>(q)];
        for (Index p = q; p < nl; ++p) ch.s(b.links[static_cast<std::size_t>(p)], cq) += tmp(p, q);
      }
    }
  }
}

void StructuredNormalSolver::refreshColumns(std::span<const Index> cols) {
  for (const Index j : cols) {
    const auto lo = link_ptr_[static_cast<std::size_t>(j)], hi = link_ptr_[static_cast<std::size_t>(j) + 1];
    require(a_.outerIndexPtr()[j + 1] - a_.outerIndexPtr()[j] == hi - lo,
            "StructuredNormalSolver::refreshColumns: only columns in linking rows alone can be refreshed");
    std::memcpy(link_val_.data() + lo, a_.valuePtr() + a_.outerIndexPtr()[j], sizeof(double) * static_cast<std::size_t>(hi - lo));
  }
}

bool StructuredNormalSolver::factor(const Vector& theta, double delta) {
  const Stopwatch block_clock;
  if (!allocated_) allocate();
  if (threads_ <= 1 || chunks_.size() <= 1) {
    for (Chunk& ch : chunks_) factorChunk(ch, theta, delta);
  } else {
    // Dynamic assignment of the fixed chunks: which thread runs a chunk does not change it.
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
      for (std::size_t c = next++; c < chunks_.size(); c = next++) factorChunk(chunks_[c], theta, delta);
    };
    std::vector<std::thread> pool;
    const auto extra = static_cast<std::size_t>(std::min<int>(threads_, static_cast<int>(chunks_.size())) - 1);
    pool.reserve(extra);
    for (std::size_t t = 0; t < extra; ++t) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();
  }
  stats_.block_seconds += block_clock.seconds();
  for (const Chunk& ch : chunks_) {
    if (!ch.ok) return false;
  }
  const Stopwatch schur_clock;
  const auto num_links = static_cast<Index>(linking_rows_.size());
  bool ok = true;
  if (num_links > 0) {
    // S = M_LL - sum_b W_b^T W_b with M_LL = sum_j theta_j a_Lj a_Lj^T + delta I (lower triangle).
    schur_.setZero();
    for (const Chunk& ch : chunks_) schur_.triangularView<Eigen::Lower>() -= ch.s;
    const Index n = a_.cols();
    for (Index j = 0; j < n; ++j) {
      const auto lo = link_ptr_[static_cast<std::size_t>(j)], hi = link_ptr_[static_cast<std::size_t>(j) + 1];
      for (Index q = lo; q < hi; ++q) {
        const double vq = theta[j] * link_val_[static_cast<std::size_t>(q)];
        const Index cq = link_pos_[static_cast<std::size_t>(q)];
        for (Index p = q; p < hi; ++p) schur_(link_pos_[static_cast<std::size_t>(p)], cq) += vq * link_val_[static_cast<std::size_t>(p)];
      }
    }
    schur_.diagonal().array() += delta;
    Eigen::LLT<Eigen::Ref<Matrix>, Eigen::Lower> llt(schur_);
    ok = llt.info() == Eigen::Success;
  }
  stats_.schur_seconds += schur_clock.seconds();
  return ok;
}

void StructuredNormalSolver::solve(Vector& rhs) {
  const Stopwatch clock;
  const auto num_links = static_cast<Index>(linking_rows_.size());
  for (Index p = 0; p < num_links; ++p) rl_[p] = rhs[linking_rows_[static_cast<std::size_t>(p)]];
  // Forward: z_b = L_b^{-1} P_b r_b, r_L -= W_b^T z_b.
  for (auto& bp : blocks_) {
    Block& b = *bp;
    const auto rows = static_cast<Index>(b.rows.size());
    for (Index r = 0; r < rows; ++r) b.z[r] = rhs[b.rows[static_cast<std::size_t>(r)]];
    if (b.dense) {
      b.f.triangularView<Eigen::Lower>().solveInPlace(b.z);
    } else {
      b.z = b.llt.permutationP() * b.z;
      b.llt.matrixL().solveInPlace(b.z);
    }
    if (b.links.empty()) continue;
    b.yl.noalias() = b.w.transpose() * b.z;
    for (std::size_t p = 0; p < b.links.size(); ++p) rl_[b.links[p]] -= b.yl[static_cast<Index>(p)];
  }
  if (num_links > 0) {
    schur_.triangularView<Eigen::Lower>().solveInPlace(rl_);
    schur_.triangularView<Eigen::Lower>().adjoint().solveInPlace(rl_);
    for (Index p = 0; p < num_links; ++p) rhs[linking_rows_[static_cast<std::size_t>(p)]] = rl_[p];
  }
  // Backward: y_b = P_b^T L_b^{-T} (z_b - W_b y_L).
  for (auto& bp : blocks_) {
    Block& b = *bp;
    const auto rows = static_cast<Index>(b.rows.size());
    if (!b.links.empty()) {
      for (std::size_t p = 0; p < b.links.size(); ++p) b.yl[static_cast<Index>(p)] = rl_[b.links[p]];
      b.z.noalias() -= b.w * b.yl;
    }
    if (b.dense) {
      b.f.triangularView<Eigen::Lower>().adjoint().solveInPlace(b.z);
    } else {
      b.llt.matrixU().solveInPlace(b.z);
      b.z = b.llt.permutationPinv() * b.z;
    }
    for (Index r = 0; r < rows; ++r) rhs[b.rows[static_cast<std::size_t>(r)]] = b.z[r];
  }
  stats_.solve_seconds += clock.seconds();
}

}  // namespace safeset::detail
