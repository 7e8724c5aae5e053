#include "safeset/reach/affine_reach.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "safeset/core/error.hpp"

namespace safeset {
namespace {

/// Relative size below which a box coefficient of a (2.14) row is dropped (see there).
constexpr double kNegligibleCoefficient = 1e-13;

void requireInProgram(const LinearProgram& lp, const VariableMatrix& v, const char* what) {
  require(v.rows >= 0 && v.cols >= 0 && v.start >= 0 && (v.cols <= 1 || v.stride >= v.rows),
          std::string(what) + ": malformed variable matrix");
  if (v.rows > 0 && v.cols > 0)
    require(v(v.rows - 1, v.cols - 1) < lp.numVariables(),
            std::string(what) + ": variable matrix exceeds the program's variables");
}

void requireShape(const VariableMatrix& v, Index rows, Index cols, const char* what) {
  require(v.rows == rows && v.cols == cols,
          std::string(what) + ": expected a " + std::to_string(rows) + "x" + std::to_string(cols) +
              " variable matrix, got " + std::to_string(v.rows) + "x" + std::to_string(v.cols));
}

/// Rows  out(:, j) - Σ_t maps[t] · in[t](:, j) = offset  for every column j (offset: one value
/// per row of out, the same for every column; empty for zero).
void addLinearRows(LinearProgram& lp, const VariableMatrix& out,
                   const std::vector<std::pair<const Matrix*, VariableMatrix>>& terms,
                   const Vector& offset = {}) {
  std::vector<Term> row;
  for (Index j = 0; j < out.cols; ++j) {
    for (Index i = 0; i < out.rows; ++i) {
      row.clear();
      row.push_back({out(i, j), 1.0});
      for (const auto& [map, in] : terms)
        for (Index l = 0; l < in.rows; ++l)
          if ((*map)(i, l) != 0.0) row.push_back({in(l, j), -(*map)(i, l)});
      const double value = offset.size() > 0 ? offset(i) : 0.0;
      lp.addRow(row, value, value);
    }
  }
}

}  // namespace

VariableMatrix VariableMatrix::middleRows(Index first, Index count) const {
  require(first >= 0 && count >= 0 && first + count <= rows, "VariableMatrix::middleRows: out of range");
  return {start + first, count, cols, stride};
}

VariableMatrix VariableMatrix::middleCols(Index first, Index count) const {
  require(first >= 0 && count >= 0 && first + count <= cols, "VariableMatrix::middleCols: out of range");
  return {start + first * stride, rows, count, stride};
}

Matrix VariableMatrix::valueIn(const Eigen::Ref<const Vector>& x) const {
  Matrix m(rows, cols);
  for (Index j = 0; j < cols; ++j)
    for (Index i = 0; i < rows; ++i) {
      const Index v = (*this)(i, j);
      require(v < x.size(), "VariableMatrix::valueIn: primal point too short");
      m(i, j) = x(v);
    }
  return m;
}

VariableMatrix addVariableMatrix(LinearProgram& lp, Index rows, Index cols, double lower, double upper) {
  require(rows >= 0 && cols >= 0, "addVariableMatrix: negative size");
  const VariableBlock b = lp.addVariables(rows * cols, lower, upper);
  return {b.start, rows, cols, rows};
}

Zonotope AffineZonotope::evaluate(const Eigen::Ref<const Vector>& x) const {
  Vector c = center_offset;
  for (const MappedVariables& b : center) c += b.map * b.vars.valueIn(x);
  Index gens = constant_generators.cols() + (box_weights.cols() > 0 ? dim : 0);
  for (const MappedVariables& b : generators) gens += b.vars.cols;
  Matrix g = Matrix::Zero(dim, gens);
  Index col = 0;
  for (const MappedVariables& b : generators) {
    g.middleCols(col, b.vars.cols) = b.map * b.vars.valueIn(x);
    col += b.vars.cols;
  }
  g.middleCols(col, constant_generators.cols()) = constant_generators;
  col += constant_generators.cols();
  if (box_weights.cols() > 0) g.middleCols(col, dim) = (box_weights * box_vars.valueIn(x)).asDiagonal();
  return Zonotope(std::move(c), std::move(g));
}

AffineZonotope AffineZonotope::project(Index first, Index count) const {
  require(first >= 0 && count >= 0 && first + count <= dim, "AffineZonotope::project: rows out of range");
  AffineZonotope z;
  z.dim = count;
  z.center_offset = center_offset.segment(first, count);
  for (const MappedVariables& b : center) z.center.push_back({b.map.middleRows(first, count), b.vars});
  for (const MappedVariables& b : generators) z.generators.push_back({b.map.middleRows(first, count), b.vars});
  z.constant_generators = constant_generators.middleRows(first, count);
  // Rows of diag(W s) outside the range are dropped with their (then zero) columns.
  z.box_weights = box_weights.middleRows(first, count);
  z.box_vars = box_vars;
  return z;
}

AffineZonotope AffineZonotope::operator+(const Zonotope& constant) const {
  require(constant.dim() == dim, "AffineZonotope + Zonotope: dimensions differ");
  AffineZonotope z = *this;
  z.center_offset += constant.center();
  z.constant_generators.conservativeResize(dim, constant_generators.cols() + constant.numGenerators());
  z.constant_generators.rightCols(constant.numGenerators()) = constant.generators();
  return z;
}

AffineZonotope affineZonotope(const VariableMatrix& center, const VariableMatrix& generators) {
  require(center.cols == 1 && generators.rows == center.rows,
          "affineZonotope: centre must be n x 1 and generators n x m");
  AffineZonotope z;
  z.dim = center.rows;
  z.center_offset = Vector::Zero(z.dim);
  const Matrix identity = Matrix::Identity(z.dim, z.dim);
  z.center.push_back({identity, center});
  z.generators.push_back({identity, generators});
  z.constant_generators = Matrix(z.dim, 0);
  z.box_weights = Matrix(z.dim, 0);
  return z;
}

void addTimePointRows(LinearProgram& lp, const SampledModel& model, const VariableMatrix& center,
                      const VariableMatrix& generators, const VariableMatrix& next_center,
                      const VariableMatrix& next_generators, const Vector& next_center_offset) {
  const Index n = model.naug(), nx = model.nx();
  requireShape(center, n, 1, "addTimePointRows: center");
  requireShape(generators, n, generators.cols, "addTimePointRows: generators");
  requireShape(next_center, nx, 1, "addTimePointRows: next_center");
  requireShape(next_generators, nx, generators.cols, "addTimePointRows: next_generators");
  for (const VariableMatrix* v : {&center, &generators, &next_center, &next_generators})
    requireInProgram(lp, *v, "addTimePointRows");
  require(next_center_offset.size() == 0 || next_center_offset.size() == nx,
          "addTimePointRows: next_center_offset must be empty or have n_x entries");
  requireFinite(next_center_offset, "addTimePointRows: next_center_offset");
  const Matrix step = model.exp_A_aug.topRows(nx);  // Π_x e^{Ã dt} = [A_D B_D], (3.5b)
  addLinearRows(lp, next_center, {{&step, center}}, next_center_offset);
  addLinearRows(lp, next_generators, {{&step, generators}});
}

void addFeedbackRows(LinearProgram& lp, const Matrix& K, const VariableMatrix& state,
                     const VariableMatrix& input, const VariableMatrix* correction) {
  require(K.rows() == input.rows && K.cols() == state.rows,
          "addFeedbackRows: K must be " + std::to_string(input.rows) + "x" + std::to_string(state.rows));
  requireFinite(K, "addFeedbackRows: K");
  require(input.cols == state.cols, "addFeedbackRows: state and input column counts differ");
  requireInProgram(lp, state, "addFeedbackRows");
  requireInProgram(lp, input, "addFeedbackRows");
  std::vector<std::pair<const Matrix*, VariableMatrix>> terms{{&K, state}};
  const Matrix identity = Matrix::Identity(input.rows, input.rows);
  if (correction != nullptr) {
    requireShape(*correction, input.rows, input.cols, "addFeedbackRows: correction");
    requireInProgram(lp, *correction, "addFeedbackRows");
    terms.emplace_back(&identity, *correction);
  }
  addLinearRows(lp, input, terms);  // (3.5a): u = K x + c_u, G_u~ = K G_x + [G_u 0]
}

VariableMatrix addAbsRowSumBound(LinearProgram& lp, const VariableMatrix& center,
                                 const VariableMatrix& generators) {
  require(center.cols == 1 && generators.rows == center.rows,
          "addAbsRowSumBound: centre must be n x 1 and generators n x m");
  requireInProgram(lp, center, "addAbsRowSumBound");
  requireInProgram(lp, generators, "addAbsRowSumBound");
  const Index n = center.rows;
  const VariableMatrix s = addVariableMatrix(lp, n, 1, 0.0, kInf);
  std::vector<Term> row;
  for (Index i = 0; i < n; ++i) {
    row.clear();
    row.push_back({s(i, 0), 1.0});
    const Term c{center(i, 0), 1.0};
    row.push_back({lp.addAbsEpigraph(std::span<const Term>(&c, 1)), -1.0});
    for (Index j = 0; j < generators.cols; ++j) {
      const Term g{generators(i, j), 1.0};
      row.push_back({lp.addAbsEpigraph(std::span<const Term>(&g, 1)), -1.0});
    }
    // s_i >= |a_i| + Σ_j |H_ij|: a sum over all columns, so it couples them (a linking row).
    lp.markLinking(lp.addRow(row, 0.0, kInf));
  }
  return s;
}

AffineZonotope timeIntervalHomogeneous(const SampledModel& model, const VariableMatrix& center,
                                       const VariableMatrix& generators,
                                       const VariableMatrix& abs_row_sum) {
  const Index n = model.naug();
  requireShape(center, n, 1, "timeIntervalHomogeneous: center");
  requireShape(generators, n, generators.cols, "timeIntervalHomogeneous: generators");
  requireShape(abs_row_sum, n, 1, "timeIntervalHomogeneous: abs_row_sum");
  AffineZonotope z = affineZonotope(center, generators);
  if (!model.continuous()) return z;
  const Matrix identity = Matrix::Identity(n, n);
  const Matrix& e = model.exp_A_aug;
  const Matrix plus = 0.5 * (identity + e), minus = 0.5 * (identity - e);
  const Matrix c_f = model.F.center();
  // (2.12) then (2.13), generator order as in convexHullOver followed by multiplyOver.
  z.center = {{plus + c_f, center}};
  z.generators = {{plus, generators}, {minus, center}, {minus, generators}, {c_f, generators}};
  z.box_weights = model.F.radius();
  z.box_vars = abs_row_sum;
  return z;
}

Index addContainmentRows(LinearProgram& lp, const AffineZonotope& z, const HPolytope& polytope) {
  require(polytope.dim() == z.dim, "addContainmentRows: polytope dimension " +
                                       std::to_string(polytope.dim()) + " differs from zonotope " +
                                       std::to_string(z.dim));
  require(z.center_offset.size() == z.dim && z.constant_generators.rows() == z.dim &&
              z.box_weights.rows() == z.dim && z.box_weights.cols() == z.box_vars.rows,
          "addContainmentRows: inconsistent affine zonotope");
  require((z.box_weights.array() >= 0.0).all(), "addContainmentRows: box weights must be >= 0");
  const Matrix& H = polytope.H();
  const Vector& h = polytope.h();
  // Per face i: h_i^T c + Σ_j t_ij + |h_i^T G_const| 1 + |h_i|^T W s <= h_i.
  const Vector constant_part = (H * z.constant_generators).cwiseAbs().rowwise().sum();
  const Matrix box_part = H.cwiseAbs() * z.box_weights;  // |H| W, coefficient of s
  std::vector<Matrix> mapped_centers, mapped_generators;
  for (const MappedVariables& b : z.center) mapped_centers.push_back(H * b.map);
  for (const MappedVariables& b : z.generators) mapped_generators.push_back(H * b.map);

  const Index first = lp.numRows();
  std::vector<Index> face_rows(static_cast<size_t>(H.rows()));
  std::vector<Term> row;
  for (Index i = 0; i < H.rows(); ++i) {
    row.clear();
    for (size_t b = 0; b < z.center.size(); ++b)
      for (Index l = 0; l < z.center[b].vars.rows; ++l)
        if (mapped_centers[b](i, l) != 0.0) row.push_back({z.center[b].vars(l, 0), mapped_centers[b](i, l)});
    // Box weights below the row's floating-point resolution (the remainder part of F is
    // ~1e-16) are dropped: they change the row by less than its rounding error but upset the
    // solver's scaling (Clp's barrier failed on them, docs/numerics.md §3.7 "Conditioning").
    double largest = H.row(i).cwiseAbs().maxCoeff();
    for (const Term& t : row) largest = std::max(largest, std::abs(t.coefficient));
    if (box_part.cols() > 0) largest = std::max(largest, box_part.row(i).maxCoeff());
    const double negligible = kNegligibleCoefficient * largest;
    for (Index l = 0; l < z.box_vars.rows; ++l)
      if (box_part(i, l) > negligible) row.push_back({z.box_vars(l, 0), box_part(i, l)});
    const double rhs = h(i) - H.row(i).dot(z.center_offset) - constant_part(i);
    face_rows[static_cast<size_t>(i)] = lp.addRow(row, -kInf, rhs);
  }
  // The face rows sum over every generator column: the linking rows of the block-angular
  // layout; the epigraph rows below belong to one column each.
  lp.markLinking(first, H.rows());
  // Epigraphs t_ij >= |h_i^T g_j| for the variable generator columns, appended to the faces.
  // Opposite faces (h_p = -h_i, e.g. the two faces of a box per axis) share one epigraph,
  // since |h_p^T g| = |h_i^T g|: half the epigraph rows for interval constraint sets.
  std::vector<Index> opposite(static_cast<size_t>(H.rows()), -1);
  for (Index i = 0; i < H.rows(); ++i)
    for (Index p = 0; p < i; ++p)
      if (opposite[static_cast<size_t>(p)] < 0 && (H.row(p) + H.row(i)).isZero(0.0) && !H.row(i).isZero(0.0)) {
        opposite[static_cast<size_t>(i)] = p;
        break;
      }
  std::vector<Index> epigraph(static_cast<size_t>(H.rows()));
  for (size_t b = 0; b < z.generators.size(); ++b) {
    const VariableMatrix& vars = z.generators[b].vars;
    for (Index j = 0; j < vars.cols; ++j) {
      for (Index i = 0; i < H.rows(); ++i) {
        const size_t ii = static_cast<size_t>(i);
        epigraph[ii] = -1;
        if (opposite[ii] >= 0) {
          epigraph[ii] = epigraph[static_cast<size_t>(opposite[ii])];
        } else {
          row.clear();
          for (Index l = 0; l < vars.rows; ++l)
            if (mapped_generators[b](i, l) != 0.0) row.push_back({vars(l, j), mapped_generators[b](i, l)});
          if (!row.empty()) epigraph[ii] = lp.addAbsEpigraph(row);
        }
        if (epigraph[ii] >= 0) lp.addToRow(face_rows[ii], epigraph[ii], 1.0);
      }
    }
  }
  return first;
}

HPolytope tightenByDisturbance(const HPolytope& polytope, const Zonotope& disturbance_part) {
  require(polytope.dim() == disturbance_part.dim(),
          "tightenByDisturbance: polytope and disturbance set dimensions differ");
  const Matrix& H = polytope.H();
  const Vector support = H * disturbance_part.center() +
                         (H * disturbance_part.generators()).cwiseAbs().rowwise().sum();
  return HPolytope(H, polytope.h() - support);
}

}  // namespace safeset
