#include "safeset/mpc/mpc_design.hpp"

#include <string>

#include "safeset/core/error.hpp"

namespace safeset {
namespace {

LuenbergerObserver makeObserver(const MpcProblem& problem) {
  if (problem.L.size() == 0) return LuenbergerObserver(problem.model, problem.output, problem.weights);
  return LuenbergerObserver(problem.model, problem.output, problem.L);
}

/// Infeasible unless some a satisfies the rows of (k, i): a_rows a <= b_{k,i}, a_rows =
/// [H (P_c + S); H (P_c − S); I; −I] (a_i = M_i p reaches every a: x̄(t_i) and c_u(t_i) are free).
void requireNonEmpty(const Matrix& a_rows, const TightenedConstraints& constraints, int k, int i) {
  const HPolytope rows(a_rows, constraints.upper[static_cast<size_t>(k)][static_cast<size_t>(i)]);
  if (rows.isEmpty())
    throw Error(ErrorCode::Infeasible, "mpc design: X x U tightened by the uncontrollable part (Prop. 4.5) is empty "
                                       "for start index k = " + std::to_string(k) + ", step i = " + std::to_string(i));
}

}  // namespace

MpcDesign designMpc(const MpcProblem& problem, const MpcDesignOptions& options) {
  const SampledModel& model = problem.model;
  const int N = problem.horizon;
  require(N >= 1, "mpc design: the horizon N must be >= 1");
  require(problem.state_constraints.dim() == model.nx() && problem.input_constraints.dim() == model.nu(),
          "mpc design: X must have dimension n_x = " + std::to_string(model.nx()) + " and U n_u = " +
              std::to_string(model.nu()));
  require(problem.state_constraints.contains(Vector::Zero(model.nx())), "mpc design: 0 must lie in X (Sec. 4.2)");
  require(problem.input_constraints.contains(Vector::Zero(model.nu())), "mpc design: 0 must lie in U (Sec. 4.2)");

  MpcDesign design;
  design.model = model;
  design.output = problem.output;
  design.K = problem.K;
  design.horizon = N;
  const LuenbergerObserver observer = makeObserver(problem);
  design.L = observer.L();
  design.errors = computeErrorSets(observer, problem.initial_error, N, options.errors);
  design.terminal = outputFeedbackTerminalSet(model, problem.state_constraints, problem.input_constraints, problem.K,
                                              design.errors, options.terminal);
  design.maps = controllableMaps(model, problem.K, N);

  std::vector<UncontrollableTube> tubes;
  tubes.reserve(static_cast<size_t>(N) + 1);
  for (int k = 0; k < N; ++k)
    tubes.push_back(uncontrollableReach(model, problem.K, observer, design.errors, k, N, options.reach));
  // Start index N stands for every k >= N: with E(t_N) replaced by its bound (1 + β*) E_∞ ⊇ E(t_N)
  // every error set of the tube is (1 + β*) E_∞, the one of every later start index.
  ErrorSets late = design.errors;
  late.transient.back() = late.bound;
  tubes.push_back(uncontrollableReach(model, problem.K, observer, late, N, N, options.reach));
  design.constraints = tightenConstraints(design.maps, tubes, problem.state_constraints, problem.input_constraints);

  // The rows in a-space, [H (P_c + S); H (P_c − S); I; −I], for the emptiness test.
  const Index n = model.naug();
  const Index rows_per_step = design.constraints.coefficients.front().rows();
  const Index faces = (rows_per_step - 2 * n) / 2;
  Matrix a_rows(rows_per_step, n);
  {
    Matrix H = Matrix::Zero(faces, n);
    H.topLeftCorner(problem.state_constraints.numHalfspaces(), model.nx()) = problem.state_constraints.H();
    H.bottomRightCorner(problem.input_constraints.numHalfspaces(), model.nu()) = problem.input_constraints.H();
    a_rows << H * (design.maps.interval_center + design.maps.interval_segment),
        H * (design.maps.interval_center - design.maps.interval_segment), Matrix::Identity(n, n),
        -Matrix::Identity(n, n);
  }
  for (int k = 0; k <= N; ++k)
    for (int i = 0; i < N; ++i) requireNonEmpty(a_rows, design.constraints, k, i);

  const SafeSetResult& terminal = design.terminal.set();
  if (terminal.safe_set_of == InitialSetOf::Estimates) {
    // A (3.22) set of estimates (Sec. 4.3.3): mode 2 needs x̂(t_{k+N}) ∈ Z*_x̂, so (4.13c) is
    // x̄(t_N) ⊕ x̂_unc(t_N) ⊆ Z*_x̂ with the estimate rows of the joint tube (x − x̂ at t_{k+N} lies
    // in the terminal problem's E = (1 + β*) E_∞ ⊇ E(t_{k+N}) by (4.20), as mode 2 assumes).
    std::vector<UncontrollableTube> estimate_tubes = tubes;
    for (UncontrollableTube& tube : estimate_tubes)
      tube.time_point.back() = tube.estimate.back().cartesianProduct(Zonotope::origin(model.nu()));
    design.terminal_constraint = terminalConstraint(estimate_tubes, terminal.safe_set, options.lp);
  } else {
    design.terminal_constraint = terminalConstraint(tubes, terminal.safe_set, options.lp);
  }

  design.radii.resize(tubes.size());
  for (size_t k = 0; k < tubes.size(); ++k)
    for (const Zonotope& z : tubes[k].time_point) {
      const Zonotope state = z.project(0, model.nx());
      design.radii[k].center.push_back(state.center());
      design.radii[k].radius.push_back(state.generators().cwiseAbs().rowwise().sum());
    }
  return design;
}

}  // namespace safeset
