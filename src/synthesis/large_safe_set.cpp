#include "safeset/synthesis/large_safe_set.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "certify_retry.hpp"
#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/synthesis/reach_program.hpp"

namespace safeset {
namespace {

enum class Terminal { Zero, IntoSet, SelfReturn };

/// The DT view of a CT problem for `sampling_times_only` (Fig. 3.8): x+ = A_D x + B_D u + w_D,
/// w_D ∈ W_D = Π_x W~ (2.28). Its time points are those of the sampled-data model, and its
/// constraints hold at sampling times only, which is what the program enforces; the result
/// is certified against it.
SafeSetProblem samplingTimesProblem(const SafeSetProblem& problem) {
  if (!problem.model.continuous()) return problem;
  LinearSystem dt;
  dt.time = TimeDomain::Discrete;
  dt.A = problem.model.A_D;
  dt.B = problem.model.B_D;
  dt.E = Matrix::Identity(problem.model.nx(), problem.model.nx());
  dt.dt = problem.model.system.dt;
  SafeSetProblem out = problem;
  out.model = discretize(dt, problem.model.W_D());
  return out;
}

struct Method {
  const char* id;
  Terminal terminal;
  const Zonotope* terminal_set = nullptr;  // IntoSet
};

void validate(const SafeSetProblem& problem, const LargeSafeSetOptions& options, const Method& method) {
  const std::string id = method.id;
  const Index nx = problem.model.nx();
  require(nx >= 1 && problem.model.exp_A_aug.rows() == problem.model.naug(), id + ": the model is not discretized");
  // Output feedback (Sec. 4.3.3): (3.20) and (3.22) with the state feedback controller (4.5);
  // (3.23) would need the return of the estimate, Π_x R~(t_N) ⊕ (−E) ⊆ Z_x(t_0) (not implemented).
  const bool output_feedback = options.controller == ControllerKind::StateFeedback &&
                               method.terminal != Terminal::SelfReturn;
  requireProblemShape(problem, id, options.controller == ControllerKind::StateFeedback, output_feedback);
  const Matrix& g = options.fixed_generators;
  require(g.rows() == nx && g.cols() >= 1, id + ": fixed_generators must be n_x x m with m >= 1");
  require(options.unit_generators.cols() == 0 || options.unit_generators.rows() == nx,
          id + ": unit_generators must have n_x rows");
  requireFinite(options.unit_generators, id + ": unit_generators");
  requireFinite(g, id + ": fixed_generators");
  for (Index j = 0; j < g.cols(); ++j)
    require(g.col(j).cwiseAbs().maxCoeff() > 0.0, id + ": fixed_generators column " + std::to_string(j) + " is zero");
  require(options.steps >= 1, id + ": steps (k_x0) must be >= 1");
  require(!options.auto_steps || options.max_steps >= options.steps, id + ": max_steps must be >= steps");
  require(std::isfinite(options.cost_tolerance) && options.cost_tolerance >= 0.0,
          id + ": cost_tolerance must be finite and >= 0");
  require(std::isfinite(options.min_scaling) && options.min_scaling >= 0.0, id + ": min_scaling must be finite and >= 0");
  if (method.terminal == Terminal::SelfReturn)
    require(options.min_scaling > 0.0, id + ": min_scaling must be > 0 ((3.23) needs s > 0 for (2.15))");
  if (method.terminal == Terminal::Zero)
    require(options.controller == ControllerKind::StateFeedback, id + ": (3.20) uses the state feedback controller (3.4)");
  require(options.tolerances.constraint_backoff >= 0.0 && options.tolerances.constraint_backoff < 1.0,
          id + ": tolerances.constraint_backoff must be in [0, 1)");
  if (method.terminal_set != nullptr)
    require(method.terminal_set->dim() == nx && method.terminal_set->numGenerators() >= 1,
            id + ": the terminal safe set must be an n_x-dimensional zonotope with generators");
}

/// One program (3.20), (3.22) or (3.23) for k_x0 = steps, built (not solved).
struct Built {
  std::shared_ptr<LinearProgram> lp;  // ReachProgram keeps a pointer: heap, never moved
  std::optional<ReachProgram> program;
  Index m_cost = 0;                   // columns of G_fixed (in the cost)
  Index q = 0;                        // unit_generators appended at scale 1
  double log_geomean_factor = 0.0;
};

/// The program solved, with its answer.
struct Solved {
  Built built;
  VolumeCostSolution solution;
  double model_seconds = 0.0;
  bool feasible_only = false;  // accept_feasible: a checked feasible point, optimality not proven
  bool reused = false;         // the program of the ZeroTerminalProgramCache, re-posed for W

  [[nodiscard]] bool usable() const { return solution.info.optimal() || feasible_only; }
};

/// accept_feasible: a non-optimal answer whose point satisfies every row and bound of the
/// program to the LP residual tolerance (recomputed on the unscaled data) is kept, with the cost
/// of that point (sum and geometric mean only; the others need their own solver variables).
void acceptFeasiblePoint(Solved& s, const LargeSafeSetOptions& options) {
  const SolveInfo& info = s.solution.info;
  if (!options.accept_feasible || options.auto_steps || info.optimal() || info.status == SolveStatus::Infeasible ||
      info.status == SolveStatus::Unbounded)
    return;
  if (options.cost != VolumeCost::Sum && options.cost != VolumeCost::GeometricMean) return;
  const LinearProgram& lp = *s.built.lp;
  const Index n = lp.numVariables();
  if (s.solution.x.size() < n || !s.solution.x.allFinite()) return;
  const Vector x = s.solution.x.head(n);
  if (!(maxPrimalResidual(lp, x) <= options.solver.lp.residual_tolerance)) return;
  const Vector scaling = s.built.program->initialScaling().valueIn(x).col(0).head(options.fixed_generators.cols());
  if (options.cost == VolumeCost::Sum) {
    s.solution.cost = scaling.sum();
  } else {
    if (!(scaling.minCoeff() > 0.0)) return;
    s.solution.cost = std::exp(scaling.array().log().mean() - s.built.log_geomean_factor);
  }
  s.feasible_only = true;
}

Built buildProgram(const SafeSetProblem& problem, const LargeSafeSetOptions& options, const Method& method,
                   int steps, double backoff) {
  Built b;
  b.lp = std::make_shared<LinearProgram>();
  InitialSetParameterization init;
  init.kind = InitialSetParameterization::Kind::GeneratorScaled;
  init.fixed_generators = options.fixed_generators;  // (3.20b), (3.22b), (3.23b)
  // Log det, box and the geometric mean (up to a constant factor) do not depend on the lengths
  // of G_fixed's columns, only the sum does. For the others each column is scaled by a power
  // of 2 (exact) to |g|_inf in [0.5, 1), so that the scalings s are of order one: a PCA
  // reduction of a set with zero generators leaves columns of 3e-10 next to 0.1 (Table 3.7,
  // N = 2), whose optimal s_j ~ 1e9 the structured method could not reach (its dual residual
  // stalled) and Ipopt reached in 188 iterations (6.3 s). The set G diag(s) is the same.
  if (options.cost != VolumeCost::Sum) {
    for (Index j = 0; j < init.fixed_generators.cols(); ++j) {
      int exponent = 0;
      (void)std::frexp(init.fixed_generators.col(j).cwiseAbs().maxCoeff(), &exponent);
      init.fixed_generators.col(j) *= std::ldexp(1.0, -exponent);
      b.log_geomean_factor += static_cast<double>(exponent) * std::log(2.0);
    }
    b.log_geomean_factor /= static_cast<double>(init.fixed_generators.cols());
  }
  // Sec. 4.3.3 point 2: the columns of −E at scale 1, appended after G_fixed (not normalised).
  b.m_cost = init.fixed_generators.cols();
  b.q = options.unit_generators.cols();
  if (b.q > 0) {
    Matrix all(init.fixed_generators.rows(), b.m_cost + b.q);
    all << init.fixed_generators, options.unit_generators;
    init.fixed_generators = std::move(all);
  }
  // s >= 0 for (3.20b)/(3.22b); s >= min_scaling > 0 for (3.23), where (2.15) needs s > 0.
  init.min_scaling = method.terminal == Terminal::SelfReturn ? options.min_scaling : 0.0;
  ReachProgramOptions reach;
  reach.controller = options.controller;
  reach.steps = steps;
  if (options.controller == ControllerKind::StateFeedback) reach.K = problem.K;
  reach.max_disturbance_generators = options.max_disturbance_generators;
  reach.disturbance_order = options.disturbance_order;
  reach.sampling_times_only = options.sampling_times_only;
  reach.estimation_error = problem.estimation_error;  // output feedback: Z_x(t_0) of x̂, (4.6a)
  b.program.emplace(*b.lp, problem.model, init, reach);
  ReachProgram& program = *b.program;
  for (Index j = b.m_cost; j < b.m_cost + b.q; ++j)
    b.lp->setBounds(program.initialScaling()(j, 0), 1.0, 1.0);
  // (3.20d,e), (3.22d,e), (3.23d,e)
  program.constrainIntervals(problem.state_constraints, problem.input_constraints, backoff);
  switch (method.terminal) {
    case Terminal::Zero: program.addZeroTerminal(); break;                                   // (3.20c)
    case Terminal::IntoSet: program.addTerminalInZonotope(*method.terminal_set, backoff); break;  // (3.22c)
    case Terminal::SelfReturn: program.addTerminalInInitialSet(backoff); break;             // (3.23c)
  }
  return b;
}

bool sameMatrix(const Matrix& a, const Matrix& b) { return a.rows() == b.rows() && a.cols() == b.cols() && a == b; }
bool sameVector(const Vector& a, const Vector& b) { return a.size() == b.size() && a == b; }
bool samePolytope(const HPolytope& a, const HPolytope& b) { return sameMatrix(a.H(), b.H()) && sameVector(a.h(), b.h()); }
bool sameZonotope(const Zonotope& a, const Zonotope& b) {
  return sameVector(a.center(), b.center()) && sameMatrix(a.generators(), b.generators());
}

}  // namespace

struct ZeroTerminalProgramCache::Impl {
  std::optional<Built> built;
  // What the kept program was built for (the model up to W: ReachProgram::setDisturbance checks it).
  SafeSetProblem problem;
  LargeSafeSetOptions options;  // program_cache, progress and certify are not part of the key
  int steps = 0;
  double backoff = 0.0;
  LpBasis basis;
  Index reuses = 0;
  Index builds = 0;

  [[nodiscard]] bool matches(const SafeSetProblem& p, const LargeSafeSetOptions& o, int k, double b) const {
    if (!built || k != steps || b != backoff) return false;
    const SampledModel& m = p.model;
    const SampledModel& kept = problem.model;
    const bool model = m.continuous() == kept.continuous() && sameMatrix(m.exp_A_aug, kept.exp_A_aug) &&
                       m.W_aug.dim() == kept.W_aug.dim() &&
                       (!m.continuous() || (sameMatrix(m.F.center(), kept.F.center()) &&
                                            sameMatrix(m.F.radius(), kept.F.radius())));
    return model && sameMatrix(p.K, problem.K) && samePolytope(p.state_constraints, problem.state_constraints) &&
           samePolytope(p.input_constraints, problem.input_constraints) &&
           sameZonotope(p.estimation_error, problem.estimation_error) && o.controller == options.controller &&
           o.cost == options.cost && sameMatrix(o.fixed_generators, options.fixed_generators) &&
           sameMatrix(o.unit_generators, options.unit_generators) && o.min_scaling == options.min_scaling &&
           o.disturbance_order == options.disturbance_order &&
           o.max_disturbance_generators == options.max_disturbance_generators &&
           o.sampling_times_only == options.sampling_times_only;
  }
};

ZeroTerminalProgramCache::ZeroTerminalProgramCache() : impl_(std::make_unique<Impl>()) {}
ZeroTerminalProgramCache::~ZeroTerminalProgramCache() = default;
bool ZeroTerminalProgramCache::holdsProgram() const { return impl_->built.has_value(); }
Index ZeroTerminalProgramCache::reuses() const { return impl_->reuses; }
Index ZeroTerminalProgramCache::builds() const { return impl_->builds; }
void ZeroTerminalProgramCache::clear() { *impl_ = Impl{}; }

namespace {

/// One program for k_x0 = steps, built (or, with `cache`, re-posed for problem's W if the cache
/// holds one for this problem up to W; otherwise built and kept there) and solved.
Solved solveProgram(const SafeSetProblem& problem, const LargeSafeSetOptions& options, const Method& method,
                    int steps, double backoff, ZeroTerminalProgramCache::Impl* cache = nullptr) {
  Solved s;
  const Stopwatch start;
  VolumeCostOptions solver = options.solver;
  if (cache != nullptr && cache->matches(problem, options, steps, backoff)) {
    s.built = *cache->built;
    s.built.program->setDisturbance(problem.model);  // only the right-hand sides of (3.20d,e)
    s.reused = true;
    ++cache->reuses;
  } else {
    s.built = buildProgram(problem, options, method, steps, backoff);
    if (cache != nullptr) {
      cache->built = s.built;
      cache->problem = problem;
      cache->options = options;
      cache->options.program_cache = nullptr;
      cache->options.progress = nullptr;
      cache->steps = steps;
      cache->backoff = backoff;
      cache->basis = LpBasis{};
      ++cache->builds;
    }
  }
  if (cache != nullptr) solver.lp.basis = &cache->basis;
  const double build_seconds = start.seconds();
  const Stopwatch solve_start;
  const ReachProgram& program = *s.built.program;
  // The cost sees the scaled columns only (for log det / box: the smaller set <c, G diag(s)>).
  ScaledZonotopeVariables cost_set = program.initialSetAsOuter();
  if (s.built.q > 0) {
    cost_set.generators = Matrix(cost_set.generators.leftCols(s.built.m_cost));
    cost_set.scaling = cost_set.scaling.middleRows(0, s.built.m_cost);
  }
  s.solution = solveWithVolumeCost(*s.built.lp, options.cost, cost_set, solver);
  // The geometric mean of the caller's s: the column g_j 2^-e_j carries s'_j = 2^e_j s_j.
  if (options.cost == VolumeCost::GeometricMean && s.solution.info.optimal())
    s.solution.cost *= std::exp(-s.built.log_geomean_factor);
  acceptFeasiblePoint(s, options);
  // Everything outside the back-end (the cost's rows, copying, assembling) counts as modelling.
  s.model_seconds = build_seconds + std::max(0.0, solve_start.seconds() - s.solution.info.solve_seconds);
  return s;
}

std::string formatNumber(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

std::string formatCost(double cost) { return formatNumber("%.6g", cost); }
std::string formatMilliseconds(double ms) { return formatNumber("%.0f", ms); }

[[noreturn]] void throwUnsolved(const Method& method, int steps, const SolveInfo& info) {
  if (info.status == SolveStatus::Infeasible) {
    std::string hint;
    switch (method.terminal) {
      case Terminal::Zero: hint = "check 0 in X and 0 in U and that K is stabilizing"; break;
      case Terminal::IntoSet: hint = "raise steps (k_x0) or use a larger terminal safe set"; break;
      case Terminal::SelfReturn: hint = "add generators to fixed_generators or raise steps (k_x0), Prop. 3.15"; break;
    }
    throw Error(ErrorCode::Infeasible, std::string(method.id) + ": program infeasible for k_x0 = " +
                                           std::to_string(steps) + "; " + hint + " (" + info.solver + ": " +
                                           info.message + ")");
  }
  throw Error(ErrorCode::SolverFailure, std::string(method.id) + ": solver returned " + toString(info.status) +
                                            " for k_x0 = " + std::to_string(steps) + " (" + info.message + ")");
}

SafeSetResult run(const SafeSetProblem& problem, const LargeSafeSetOptions& options, const Method& method,
                  const SafeSetResult* recurrent, const SafeSetResult* terminal) {
  const Stopwatch start;
  validate(problem, options, method);
  SafeSetResult result;
  result.method = method.id;
  std::vector<double> series_steps, series_cost;
  std::optional<Solved> best;
  int best_steps = 0;
  std::optional<double> previous_cost;
  bool converged = false;
  const int last = options.auto_steps ? options.max_steps : options.steps;
  // ZeroTerminalProgramCache: (3.20) at a fixed k_x0 only.
  ZeroTerminalProgramCache::Impl* const cache =
      options.program_cache != nullptr && method.terminal == Terminal::Zero && !options.auto_steps
          ? &options.program_cache->impl()
          : nullptr;
  for (int k = options.steps; k <= last; ++k) {
    const Stopwatch step_start;
    Solved solved = solveProgram(problem, options, method, k, options.tolerances.constraint_backoff, cache);
    const SolveInfo& info = solved.solution.info;
    result.timing.model_seconds += solved.model_seconds;
    result.timing.solve_seconds += info.solve_seconds;
    result.solver.programs += 1;
    result.solver.iterations += info.iterations;
    const double ms = 1e3 * step_start.seconds();
    if (!solved.usable()) {
      // auto_steps: (3.22)/(3.23) may be infeasible for small k_x0; keep incrementing.
      if (!options.auto_steps || info.status != SolveStatus::Infeasible) throwUnsolved(method, k, info);
      reportProgress(options.progress, "k_x0=" + std::to_string(k) + " infeasible (" + formatMilliseconds(ms) + " ms)");
      continue;
    }
    const double cost = solved.solution.cost;
    result.solver.max_primal_residual = std::max(result.solver.max_primal_residual, info.max_primal_residual);
    if (solved.feasible_only) {
      result.notes["optimality"] = "not proven (" + std::string(toString(info.status)) + ": " + info.message +
                                   "); a feasible point, certified below";
      reportProgress(options.progress, "k_x0=" + std::to_string(k) + ": optimality not proven, the feasible point is kept");
    }
    reportProgress(options.progress,
                   "k_x0=" + std::to_string(k) + " cost=" + formatCost(cost) + " (" + formatMilliseconds(ms) + " ms)");
    series_steps.push_back(k);
    series_cost.push_back(cost);
    best.emplace(std::move(solved));
    best_steps = k;
    // Theorem 3.13 ((3.20): nondecreasing); (3.22): absolute difference (docs/numerics.md §4.7).
    if (previous_cost && std::abs(cost - *previous_cost) < options.cost_tolerance) {
      converged = true;
      break;
    }
    previous_cost = cost;
  }
  if (!best) throw Error(ErrorCode::Infeasible, std::string(method.id) + ": infeasible for every k_x0 in " +
                                                    std::to_string(options.steps) + ".." + std::to_string(last));

  // The program's answer: set, controller and its diagnostics.
  const auto adopt = [&](const Solved& solved) {
    const ReachProgram& program = *solved.built.program;
    const Vector& x = solved.solution.x;
    result.safe_set = program.initialSetAt(x);
    result.safe_set_of = problem.estimation_error.dim() > 0 ? InitialSetOf::Estimates : InitialSetOf::States;
    result.controller = program.controllerAt(x);
    result.disturbance_set = program.disturbanceSet();
    result.cost = solved.solution.cost;
    result.solver.last = solved.solution.info;
    result.values["program_variables"] = static_cast<double>(solved.solution.info.num_variables);
    result.values["program_rows"] = static_cast<double>(solved.solution.info.num_constraints);
    result.values["program_nonzeros"] = static_cast<double>(solved.solution.info.num_nonzeros);
    if (cache != nullptr) result.values["program_reused"] = solved.reused ? 1.0 : 0.0;
    switch (method.terminal) {
      case Terminal::Zero: result.controller.after = AfterSequence::StateFeedback; break;  // (3.21)
      case Terminal::IntoSet:
        result.controller.after = AfterSequence::Terminal;
        result.controller.terminal = std::make_shared<const SafeSetResult>(*terminal);
        break;
      case Terminal::SelfReturn: result.controller.after = AfterSequence::Restart; break;
    }
  };
  adopt(*best);
  result.return_step = best_steps;
  result.values["k_x0"] = best_steps;
  result.values["generators"] = static_cast<double>(options.fixed_generators.cols());
  result.notes["cost"] = toString(options.cost);
  result.notes["controller"] =
      options.controller == ControllerKind::StateFeedback ? "state-feedback" : "disturbance-feedback";
  if (options.sampling_times_only) result.notes["constraints"] = "sampling-times";
  if (recurrent != nullptr) {
    // Prop. 3.12 evidence: the recurrent set S_Kx of u = K x the sequence hands over to.
    result.notes["recurrent_method"] = recurrent->method;
    result.values["recurrent_return_step"] = recurrent->return_step;
    result.values["recurrent_generators"] = static_cast<double>(recurrent->safe_set.numGenerators());
  }
  if (options.auto_steps) {
    result.notes["auto_steps"] = converged ? "converged" : "max_steps reached";
    result.series["steps"] = std::move(series_steps);
    result.series["cost"] = std::move(series_cost);
  }

  const SafeSetProblem certified_problem = options.sampling_times_only ? samplingTimesProblem(problem) : problem;
  // The (2.15) rows of (3.22c)/(3.23c) are certified on G diag(s) with possibly small s, whose
  // equality residuals can eat the row backoff: re-solve with a 10x, then 100x larger backoff.
  detail::certifyWithBackoffRetries(
      certified_problem, result, recurrent, options.certify, options.tolerances.constraint_backoff, options.progress,
      method.id,
      [&](double backoff) {
        return "re-solving k_x0=" + std::to_string(best_steps) + " with backoff " + formatCost(backoff);
      },
      [&](double backoff) {
        const Solved again = solveProgram(problem, options, method, best_steps, backoff);
        result.timing.model_seconds += again.model_seconds;
        result.timing.solve_seconds += again.solution.info.solve_seconds;
        result.solver.programs += 1;
        result.solver.iterations += again.solution.info.iterations;
        if (!again.usable()) return false;
        result.solver.max_primal_residual =
            std::max(result.solver.max_primal_residual, again.solution.info.max_primal_residual);
        adopt(again);
        return true;
      });
  result.timing.total_seconds = start.seconds();
  if (!result.certificate.holds)
    throw Error(ErrorCode::NotCertified, std::string(method.id) + ": the a-posteriori certificate failed: " +
                                             result.certificate.summary);
  return result;
}

}  // namespace

SafeSetResult largeZeroTerminal(const SafeSetProblem& problem, const SafeSetResult& recurrent,
                                       const LargeSafeSetOptions& options) {
  require(recurrent.safe_set.dim() == problem.model.nx(),
          "cop3.20: the recurrent safe set S_Kx must have dimension n_x");
  require(recurrent.controller.kind == ControllerKind::StateFeedback && recurrent.controller.correction.empty() &&
              recurrent.controller.after == AfterSequence::StateFeedback,
          "cop3.20: the recurrent set must be a safe set of u = K x (Alg. 3.1 / Alg. 3.3)");
  require(problem.K.size() > 0 && recurrent.controller.K.rows() == problem.K.rows() && recurrent.controller.K.cols() == problem.K.cols() &&
              (recurrent.controller.K - problem.K).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + problem.K.cwiseAbs().maxCoeff()),
          "cop3.20: the recurrent set was computed for another K");
  return run(problem, options, {"cop3.20", Terminal::Zero}, &recurrent, nullptr);
}

SafeSetResult largeTerminal(const SafeSetProblem& problem, const SafeSetResult& terminal,
                                       const LargeSafeSetOptions& options) {
  return run(problem, options, {"cop3.22", Terminal::IntoSet, &terminal.safe_set}, nullptr, &terminal);
}

SafeSetResult largeSelfReturning(const SafeSetProblem& problem, const LargeSafeSetOptions& options) {
  return run(problem, options, {"cop3.23", Terminal::SelfReturn}, nullptr, nullptr);
}

}  // namespace safeset
