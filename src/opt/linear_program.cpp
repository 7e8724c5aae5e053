#include "safeset/opt/linear_program.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "safeset/core/error.hpp"

namespace safeset {

namespace {

// Eigen's sparse matrices (and Clp) index with int; refuse programs that would overflow it.
constexpr Index kMaxIndex = std::numeric_limits<int>::max();

// The checks below run for every row and variable of programs with 10^4..10^6 of them: their
// messages are built only when a check fails (building them eagerly was a fifth of the
// modelling time of the safety filter's (3.20) update, docs/numerics.md §11.6).
void requireBounds(double lower, double upper, const char* where, Index index = -1) {
  if (!std::isnan(lower) && !std::isnan(upper) && lower <= upper && lower < kInf && upper > -kInf) return;
  const std::string what = index < 0 ? std::string(where) : std::string(where) + std::to_string(index) + ")";
  require(!std::isnan(lower) && !std::isnan(upper), what + ": bound is NaN");
  require(lower <= upper, what + ": lower bound " + std::to_string(lower) + " > upper bound " +
                              std::to_string(upper));
  require(lower < kInf, what + ": lower bound is +inf");
  require(upper > -kInf, what + ": upper bound is -inf");
}

void requireVariable(Index variable, Index count, const char* where) {
  if (variable >= 0 && variable < count) return;
  throw Error(ErrorCode::InvalidInput, std::string(where) + ": variable index " + std::to_string(variable) +
                                           " out of range [0, " + std::to_string(count) + ")");
}

void requireFiniteCoefficient(double coefficient, const char* where, Index variable) {
  if (std::isfinite(coefficient)) return;
  throw Error(ErrorCode::InvalidInput,
              std::string(where) + ": coefficient of variable " + std::to_string(variable) + " is not finite");
}

}  // namespace

VariableBlock LinearProgram::addVariables(Index count, double lower, double upper) {
  require(count >= 0, "LinearProgram::addVariables: count must be >= 0");
  require(numVariables() + count <= kMaxIndex, "LinearProgram::addVariables: too many variables");
  requireBounds(lower, upper, "LinearProgram::addVariables");
  const VariableBlock block{numVariables(), count};
  const auto n = static_cast<std::size_t>(numVariables() + count);
  col_lower_.resize(n, lower);
  col_upper_.resize(n, upper);
  cost_.resize(n, 0.0);
  return block;
}

Index LinearProgram::addVariable(double lower, double upper, double cost) {
  require(std::isfinite(cost), "LinearProgram::addVariable: cost is not finite");
  const Index j = addVariables(1, lower, upper).start;
  cost_[static_cast<std::size_t>(j)] = cost;
  return j;
}

void LinearProgram::setCost(Index variable, double cost) {
  if (variable < 0 || variable >= numVariables())
    throw Error(ErrorCode::InvalidInput,
                "LinearProgram::setCost: variable index " + std::to_string(variable) + " out of range");
  require(std::isfinite(cost), "LinearProgram::setCost: cost is not finite");
  cost_[static_cast<std::size_t>(variable)] = cost;
}

void LinearProgram::addCost(Index variable, double cost) {
  if (variable < 0 || variable >= numVariables())
    throw Error(ErrorCode::InvalidInput,
                "LinearProgram::addCost: variable index " + std::to_string(variable) + " out of range");
  require(std::isfinite(cost), "LinearProgram::addCost: cost is not finite");
  cost_[static_cast<std::size_t>(variable)] += cost;
}

void LinearProgram::setBounds(Index variable, double lower, double upper) {
  if (variable < 0 || variable >= numVariables())
    throw Error(ErrorCode::InvalidInput,
                "LinearProgram::setBounds: variable index " + std::to_string(variable) + " out of range");
  requireBounds(lower, upper, "LinearProgram::setBounds(", variable);
  col_lower_[static_cast<std::size_t>(variable)] = lower;
  col_upper_[static_cast<std::size_t>(variable)] = upper;
}

void LinearProgram::setRowBounds(Index row, double lower, double upper) {
  if (row < 0 || row >= numRows())
    throw Error(ErrorCode::InvalidInput, "LinearProgram::setRowBounds: row index " + std::to_string(row) + " out of range");
  requireBounds(lower, upper, "LinearProgram::setRowBounds(", row);
  row_lower_[static_cast<std::size_t>(row)] = lower;
  row_upper_[static_cast<std::size_t>(row)] = upper;
}

Index LinearProgram::addRow(std::span<const Term> terms, double lower, double upper) {
  require(numRows() < kMaxIndex, "LinearProgram::addRow: too many rows");
  requireBounds(lower, upper, "LinearProgram::addRow(row ", numRows());
  // Validate every term before touching the program, so a throw leaves it unchanged.
  for (const Term& t : terms) {
    requireVariable(t.variable, numVariables(), "LinearProgram::addRow");
    requireFiniteCoefficient(t.coefficient, "LinearProgram::addRow", t.variable);
  }
  const Index row = numRows();
  for (const Term& t : terms) {
    if (t.coefficient != 0.0) {
      triplets_.emplace_back(static_cast<int>(row), static_cast<int>(t.variable), t.coefficient);
    }
  }
  row_lower_.push_back(lower);
  row_upper_.push_back(upper);
  return row;
}

Index LinearProgram::addDenseRows(const Eigen::Ref<const Matrix>& m, std::span<const Index> vars,
                                  const Eigen::Ref<const Vector>& lower,
                                  const Eigen::Ref<const Vector>& upper, double drop_tol) {
  require(m.cols() == static_cast<Index>(vars.size()),
          "LinearProgram::addDenseRows: matrix has " + std::to_string(m.cols()) + " columns but " +
              std::to_string(vars.size()) + " variables were given");
  require(lower.size() == m.rows() && upper.size() == m.rows(),
          "LinearProgram::addDenseRows: lower/upper must have one entry per matrix row");
  require(m.allFinite(), "LinearProgram::addDenseRows: matrix holds NaN or Inf");
  require(!std::isnan(drop_tol) && drop_tol >= 0.0,
          "LinearProgram::addDenseRows: drop_tol must be >= 0");
  require(numRows() + m.rows() <= kMaxIndex, "LinearProgram::addDenseRows: too many rows");
  for (const Index v : vars) requireVariable(v, numVariables(), "LinearProgram::addDenseRows");
  for (Index i = 0; i < m.rows(); ++i) {
    requireBounds(lower[i], upper[i], "LinearProgram::addDenseRows(row ", i);
  }
  const Index first = numRows();
  for (Index i = 0; i < m.rows(); ++i) {
    for (Index k = 0; k < m.cols(); ++k) {
      const double a = m(i, k);
      if (a != 0.0 && std::abs(a) > drop_tol) {
        triplets_.emplace_back(static_cast<int>(first + i),
                               static_cast<int>(vars[static_cast<std::size_t>(k)]), a);
      }
    }
    row_lower_.push_back(lower[i]);
    row_upper_.push_back(upper[i]);
  }
  return first;
}

void LinearProgram::addToRow(Index row, Index variable, double coefficient) {
  if (row < 0 || row >= numRows())
    throw Error(ErrorCode::InvalidInput, "LinearProgram::addToRow: row index " + std::to_string(row) + " out of range");
  if (variable < 0 || variable >= numVariables())
    throw Error(ErrorCode::InvalidInput,
                "LinearProgram::addToRow: variable index " + std::to_string(variable) + " out of range");
  require(std::isfinite(coefficient), "LinearProgram::addToRow: coefficient is not finite");
  if (coefficient != 0.0) {
    triplets_.emplace_back(static_cast<int>(row), static_cast<int>(variable), coefficient);
  }
}

void LinearProgram::markLinking(Index first, Index count) {
  if (count < 0 || first < 0 || first + count > numRows())
    throw Error(ErrorCode::InvalidInput, "LinearProgram::markLinking: rows [" + std::to_string(first) + ", " +
                                             std::to_string(first + count) + ") out of range [0, " +
                                             std::to_string(numRows()) + ")");
  if (linking_.size() < static_cast<std::size_t>(first + count)) linking_.resize(static_cast<std::size_t>(first + count), false);
  for (Index r = first; r < first + count; ++r) {
    if (!linking_[static_cast<std::size_t>(r)]) ++linking_count_;
    linking_[static_cast<std::size_t>(r)] = true;
  }
}

Index LinearProgram::addAbsEpigraph(std::span<const Term> terms, double offset) {
  require(std::isfinite(offset), "LinearProgram::addAbsEpigraph: offset is not finite");
  for (const Term& t : terms) {
    if (t.variable < 0 || t.variable >= numVariables())
      throw Error(ErrorCode::InvalidInput,
                  "LinearProgram::addAbsEpigraph: variable index " + std::to_string(t.variable) + " out of range");
    require(std::isfinite(t.coefficient), "LinearProgram::addAbsEpigraph: coefficient is not finite");
  }
  const Index t = addVariable(0.0, kInf);
  // t - sum >= offset  and  t + sum >= -offset, i.e. t >= e and t >= -e.
  std::vector<Term> row;
  row.reserve(terms.size() + 1);
  row.push_back({t, 1.0});
  for (const Term& term : terms) row.push_back({term.variable, -term.coefficient});
  addRow(row, offset, kInf);
  for (std::size_t k = 1; k < row.size(); ++k) row[k].coefficient = -row[k].coefficient;
  addRow(row, -offset, kInf);
  return t;
}

SparseMatrix LinearProgram::constraintMatrix() const {
  SparseMatrix a(numRows(), numVariables());
  a.setFromTriplets(triplets_.begin(), triplets_.end());  // sums duplicates
  a.prune(0.0);  // duplicates that cancel leave no explicit zeros for the back-end
  a.makeCompressed();
  return a;
}

}  // namespace safeset
