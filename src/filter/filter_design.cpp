#include "safeset/filter/filter_design.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/reduce.hpp"
#include "safeset/synthesis/large_safe_set.hpp"

namespace safeset {

namespace {

// G_P with a condition number above this is treated as flat (no G_P⁻¹), as parameter_fit's
// direct path does (docs/numerics.md §8).
constexpr double kMaxInvertibleCondition = 1e10;

// s*_i of Z_x*(t_0) = <c, G_fixed diag(s*)>: the column length ratio.
Vector scalingsOf(const Zonotope& safe_set, const Matrix& fixed_generators) {
  if (safe_set.numGenerators() != fixed_generators.cols()) {
    throw Error(ErrorCode::Internal, "filter design: (3.20) returned " + std::to_string(safe_set.numGenerators()) +
                                         " generators for " + std::to_string(fixed_generators.cols()) + " directions");
  }
  Vector s(fixed_generators.cols());
  for (Index i = 0; i < s.size(); ++i) s[i] = safe_set.generators().col(i).norm() / fixed_generators.col(i).norm();
  return s;
}

// The smallest k with rank [B, AB, .., A^{k-1} B] = n_x (n_x if there is none): for a smaller
// k_{x,0} the zero terminal constraint (3.20c) confines Z_x*(t_0) to a subspace, the cost is 0 for
// every such k, and the "unchanged twice" rule of Sec. 5.5 would stop the search there (the 6-D
// example: 0 at k_{x,0} = 1, 2; docs/numerics.md §11.4).
int controllabilityIndex(const Matrix& A, const Matrix& B) {
  const Index n = A.rows();
  Matrix reachable(n, 0);
  Matrix block = B;
  for (Index k = 1; k <= n; ++k) {
    Matrix next(n, reachable.cols() + block.cols());
    next << reachable, block;
    reachable = std::move(next);
    if (Eigen::FullPivLU<Matrix>(reachable).rank() == n) return static_cast<int>(k);
    block = A * block;
  }
  return static_cast<int>(n);
}

void requireDesignOptions(const SafeSetProblem& problem, const FilterDesignOptions& options) {
  require(!problem.model.continuous(), "filter design: the model must be discrete-time (an identified model)");
  requireProblemShape(problem, "filter design", true);
  require(options.max_steps >= 1, "filter design: max_steps must be >= 1");
  require(options.erase_below >= 0.0, "filter design: erase_below must be >= 0");
  require(std::isfinite(options.recurrent_margin) && options.recurrent_margin >= 0.0,
          "filter design: recurrent_margin must be finite and >= 0");
}

// Alg. 3.1 for Ŵ ⊕ [-δ, δ]^n_w (docs/numerics.md §11.4): an S_Kx that is recurrent for the
// larger disturbance is recurrent for Ŵ (monotonicity), and it absorbs the rounding of the
// zero terminal constraint (3.20c) that the hand-over check (3.21) sees when Ŵ is tiny.
SafeSetResult recurrentSet(const SafeSetProblem& problem, const FilterDesignOptions& options) {
  SmallStateFeedbackOptions small = options.small;
  small.progress = options.progress;
  SafeSetProblem recurrent_problem = problem;
  if (options.recurrent_margin > 0.0) {
    const Index nw = problem.model.system.nw();
    const Zonotope margin(Vector::Zero(nw), options.recurrent_margin * Matrix::Identity(nw, nw));
    recurrent_problem.model = discretize(problem.model.system, problem.model.disturbance + margin);
  }
  return smallStateFeedback(recurrent_problem, small);  // Alg. 3.1
}

LargeSafeSetOptions zeroTerminalOptions(const FilterDesignOptions& options) {
  LargeSafeSetOptions large;
  large.auto_steps = true;
  large.steps = 1;
  large.max_steps = options.max_steps;
  large.cost_tolerance = options.cost_tolerance;
  large.cost = VolumeCost::Sum;
  large.fixed_generators = options.fixed_generators;
  large.progress = options.progress;
  return large;
}

// (5.9d): Z̄_x(t_{k+2}) = {Â²x + ÂB̂u + B̂ū} ⊕ ÂŴ ⊕ Ŵ; its reduction keeps the centre, so
// only the generators of ÂŴ ⊕ Ŵ decide G_P.
void setTwoStepParallelotope(const SafeSetProblem& problem, FilterDesign& design) {
  const Zonotope& w = problem.model.disturbance;
  const Zonotope w_d = problem.model.system.E * w;
  const Zonotope two_steps = problem.model.A_D * w_d + w_d;
  const Zonotope p = reduce(two_steps, 1.0, ReductionMethod::Pca);
  design.c_P_offset = p.center();
  design.G_P = p.generators();
  design.G_P_inverse.reset();
  if (design.G_P.cols() == design.G_P.rows()) {
    const Eigen::JacobiSVD<Matrix> svd(design.G_P);
    const Vector& sv = svd.singularValues();
    if (sv.size() > 0 && sv[sv.size() - 1] > 0.0 && sv[0] / sv[sv.size() - 1] < kMaxInvertibleCondition) {
      design.G_P_inverse = design.G_P.inverse();
    }
  }
}

}  // namespace

FilterDesign designSafetyFilter(const SafeSetProblem& problem, const FilterDesignOptions& options) {
  requireDesignOptions(problem, options);
  FilterDesign design;
  design.recurrent = recurrentSet(problem, options);

  LargeSafeSetOptions large = zeroTerminalOptions(options);
  large.steps = std::min(options.max_steps, controllabilityIndex(problem.model.A_D, problem.model.B_D));
  SafeSetResult first = largeZeroTerminal(problem, design.recurrent, large);  // (3.20)
  design.steps = first.return_step;

  const Vector s = scalingsOf(first.safe_set, options.fixed_generators);
  std::vector<Index> kept;
  for (Index i = 0; i < s.size(); ++i) {
    if (s[i] >= options.erase_below) kept.push_back(i);
  }
  require(!kept.empty(), "filter design: every s*_i of (3.20) is below erase_below = " +
                             std::to_string(options.erase_below));
  design.erased_generators = s.size() - static_cast<Index>(kept.size());
  design.fixed_generators = options.fixed_generators(Eigen::all, kept);
  if (design.erased_generators == 0 && options.warm_start == nullptr) {
    design.safe_set = std::move(first);
  } else {
    // With warm_start the final program is solved (again, if nothing was erased) at the fixed
    // k_x0 into the cache: it is the program of the online updates, so the first update
    // re-poses it and starts warm.
    large.auto_steps = false;
    large.steps = design.steps;
    large.fixed_generators = design.fixed_generators;
    large.program_cache = options.warm_start.get();
    design.safe_set = largeZeroTerminal(problem, design.recurrent, large);
  }
  setTwoStepParallelotope(problem, design);
  return design;
}

FilterDesign redesignSafetyFilter(const SafeSetProblem& problem, const FilterDesign& previous,
                                  const FilterDesignOptions& options) {
  requireDesignOptions(problem, options);
  require(previous.steps >= 1, "filter redesign: the previous design has no k_x0");
  require(previous.fixed_generators.rows() == problem.model.nx() && previous.fixed_generators.cols() >= 1,
          "filter redesign: the previous design's G_fixed does not fit the model");
  FilterDesign design;
  design.recurrent = recurrentSet(problem, options);  // Sec. 5.4.4 (1): S_Kx still exists
  LargeSafeSetOptions large = zeroTerminalOptions(options);
  large.auto_steps = false;
  large.steps = previous.steps;  // Sec. 5.5: the final k_x0 of the offline design
  large.fixed_generators = previous.fixed_generators;
  large.program_cache = options.warm_start.get();
  design.safe_set = largeZeroTerminal(problem, design.recurrent, large);  // (2) (3.20), (3) Z_u (3.21)
  design.steps = previous.steps;
  design.fixed_generators = previous.fixed_generators;
  design.erased_generators = previous.erased_generators;
  setTwoStepParallelotope(problem, design);
  return design;
}

SafeSetResult recurrentSafeSet(const SafeSetProblem& problem, const FilterDesignOptions& options) {
  return recurrentSet(problem, options);
}

void setTwoStepParallelotopeOf(const SafeSetProblem& problem, FilterDesign& design) {
  setTwoStepParallelotope(problem, design);
}

}  // namespace safeset
