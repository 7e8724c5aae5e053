#include "safeset/synthesis/certificate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "safeset/core/error.hpp"
#include "safeset/sets/interval.hpp"
#include "reach_margins.hpp"

namespace safeset {
namespace {

std::string dims(Index rows, Index cols) { return std::to_string(rows) + "x" + std::to_string(cols); }

double maxAbs(const Matrix& m) { return m.size() == 0 ? 0.0 : m.cwiseAbs().maxCoeff(); }

void requireGainShape(const SampledModel& model, const Matrix& K, const std::string& what) {
  require(K.rows() == model.nu() && K.cols() == model.nx(),
          what + ": controller.K must be " + dims(model.nu(), model.nx()) + ", got " + dims(K.rows(), K.cols()));
  requireFinite(K, what + ": controller.K");
}

/// The corrections Z_u(t_k) must have n_u rows and gen(safe_set) (+ k gen(W~) for disturbance
/// feedback) generators, (3.4) and (3.10).
void requireCorrectionShapes(const SampledModel& model, const SafeSetResult& result, const std::string& what) {
  const SafeSetController& ctl = result.controller;
  const Index m = result.safe_set.numGenerators();
  const Index gw = result.disturbance_set.numGenerators();
  for (size_t k = 0; k < ctl.correction.size(); ++k) {
    const Zonotope& zu = ctl.correction[k];
    const Index expected =
        ctl.kind == ControllerKind::StateFeedback ? m : m + static_cast<Index>(k) * gw;
    require(zu.dim() == model.nu() && zu.numGenerators() == expected,
            what + ": controller.correction[" + std::to_string(k) + "] must be " +
                std::to_string(model.nu()) + "-dimensional with " + std::to_string(expected) +
                " generators, got dimension " + std::to_string(zu.dim()) + " with " +
                std::to_string(zu.numGenerators()));
  }
}

/// [x; u] with u = K x + correction (3.5a); `correction` may be null (zero correction).
Zonotope augmentWithCorrection(const Zonotope& state, const Matrix& K, const Zonotope* correction) {
  if (correction == nullptr) return augmentWithFeedback(state, K);
  const Zonotope input(K * state.center() + correction->center(),
                       K * state.generators() + correction->generators());
  return state.stack(input);
}

/// Homogeneous part of (3.5) at t_{k+1} from t_k: [A_D B_D] then u = K x + Z_u(t_{k+1})
/// (zero correction beyond the sequence).
Zonotope nextHomogeneous(const SampledModel& model, const SafeSetController& ctl, const Zonotope& homogeneous,
                         size_t k) {
  if (k + 1 < ctl.correction.size())
    return augmentWithCorrection(model.exp_A_aug.topRows(model.nx()) * homogeneous, ctl.K, &ctl.correction[k + 1]);
  return nextClosedLoopTimePoint(model, ctl.K, homogeneous, false);
}

Zonotope initialHomogeneous(const SafeSetResult& result) {
  const SafeSetController& ctl = result.controller;
  return augmentWithCorrection(result.safe_set, ctl.K, ctl.correction.empty() ? nullptr : &ctl.correction[0]);
}

/// The sequence of stateFeedbackReach reduced to what the certificate needs, step by step
/// without storing it (the disturbance parts of recurrent sets have thousands of generators
/// per step): the (2.14) margins of R~([t_k, t_{k+1})) ⊆ X × U (R~(t_k) for DT models) for
/// k < steps — the slack of a Minkowski sum is h minus the supports of its parts — and both
/// parts at t_steps.
struct StreamedStateFeedback {
  std::vector<double> margins;
  Zonotope homogeneous;
  Zonotope disturbance;
};

StreamedStateFeedback streamStateFeedback(const SampledModel& model, const SafeSetResult& result, int steps,
                                          const DisturbanceReachOptions& options, const HPolytope& state_input) {
  const SafeSetController& ctl = result.controller;
  StreamedStateFeedback out;
  out.homogeneous = initialHomogeneous(result);
  out.disturbance = disturbanceStart(model, ctl.K, options);
  for (int k = 0; k < steps; ++k) {
    Vector slack;
    if (model.continuous()) {
      // (3.8) separated by Theorem 3.6 (Prop. 3.4/3.5), as in stateFeedbackReach.
      slack = state_input.h() - detail::intervalRowSupport(model, state_input, out.homogeneous, false) -
              detail::intervalRowSupport(model, state_input, out.disturbance, true);
    } else {
      slack = state_input.h() - detail::rowSupport(state_input, out.homogeneous) -
              detail::rowSupport(state_input, out.disturbance);
    }
    out.margins.push_back(slack.size() == 0 ? kInf : slack.minCoeff());
    out.disturbance = nextClosedLoopTimePoint(model, ctl.K, out.disturbance, true, options);
    out.homogeneous = nextHomogeneous(model, ctl, out.homogeneous, static_cast<size_t>(k));
  }
  return out;
}

/// State feedback (3.4): homogeneous part of Theorem 3.6 from [Z_x; K Z_x + Z_u(t_0)] with the
/// corrections, then u = K x; the disturbance part of disturbanceReach is added.
ReachSequence stateFeedbackReach(const SampledModel& model, const SafeSetResult& result, int steps,
                                 const DisturbanceReachOptions& options) {
  const SafeSetController& ctl = result.controller;
  const ReachSequence disturbance = disturbanceReach(model, ctl.K, steps, options);

  ReachSequence seq;
  seq.time_point.reserve(static_cast<size_t>(steps) + 1);
  seq.time_interval.reserve(static_cast<size_t>(steps));
  Zonotope homogeneous = initialHomogeneous(result);
  for (int k = 0; k <= steps; ++k) {
    const size_t kk = static_cast<size_t>(k);
    seq.time_point.push_back(homogeneous + disturbance.time_point[kk]);
    if (k == steps) break;
    // (3.8) separated by Theorem 3.6 (Prop. 3.4/3.5).
    seq.time_interval.push_back(reachTimeIntervalHomogeneous(model, homogeneous) +
                                disturbance.time_interval[kk]);
    homogeneous = nextHomogeneous(model, ctl, homogeneous, kk);
  }
  return seq;
}

/// Disturbance feedback (3.11): the whole augmented set; every step appends the g_w columns of
/// Π_x W~ (W~ = result.disturbance_set, whose generators λ_{w,k} refer to) and adds its centre.
/// The input rows are the corrections [c_k; G_k], after the sequence u = K x (after ==
/// StateFeedback).
ReachSequence disturbanceFeedbackReach(const SampledModel& model, const SafeSetResult& result, int steps) {
  const SafeSetController& ctl = result.controller;
  const size_t L = ctl.correction.size();
  const Index nx = model.nx();
  const Zonotope& w = result.disturbance_set;
  const Zonotope wx = w.project(0, nx);
  const Matrix step = model.exp_A_aug.topRows(nx);  // [A_D B_D], (3.11b)

  ReachSequence seq;
  seq.time_point.reserve(static_cast<size_t>(steps) + 1);
  seq.time_interval.reserve(static_cast<size_t>(steps));
  Zonotope current = result.safe_set.stack(ctl.correction[0]);  // (3.11a)
  for (int k = 0; k <= steps; ++k) {
    const size_t kk = static_cast<size_t>(k);
    seq.time_point.push_back(current);
    if (k == steps) break;
    // (2.22b): W~ enters the time-interval set once.
    seq.time_interval.push_back(model.continuous() ? reachTimeIntervalHomogeneous(model, current) + w : current);
    Matrix generators(nx, current.numGenerators() + wx.numGenerators());
    generators << step * current.generators(), wx.generators();
    const Zonotope state(step * current.center() + wx.center(), generators);
    if (kk + 1 < L) {
      current = state.stack(ctl.correction[kk + 1]);
    } else if (ctl.after == AfterSequence::StateFeedback) {
      current = augmentWithFeedback(state, ctl.K);
    } else {
      // t_L of a Restart/Terminal controller: the next input belongs to the restarted
      // sequence or the terminal controller; only the state part is used.
      current = state.stack(Zonotope(Vector::Zero(model.nu()), Matrix::Zero(model.nu(), state.numGenerators())));
    }
  }
  return seq;
}

/// (2.15) for inner ⊆ outer as the certificate needs it: the verdict only, so a closed-form
/// witness (matched generators, least norm) that passes the rigorous check skips the LP, whose
/// gen(outer) · gen(inner) columns run into the thousands for the return sets of recurrent
/// sets. Every accepted answer is checked by verifyContainmentWitness (containedIn); the
/// margin 1 - scaling is then that witness's, a lower bound of the LP's.
ZonotopeContainment zonotopeContainment(const Zonotope& inner, const Zonotope& outer,
                                        const ContainmentOptions& options) {
  ContainmentOptions verdict_only = options;
  verdict_only.minimize_scaling = false;
  return containedIn(inner, outer, verdict_only);
}

class CheckList {
 public:
  explicit CheckList(Certificate& certificate) : certificate_(certificate) {}

  void polytope(const std::string& condition, double margin) {
    certificate_.checks.push_back({condition, "2.14", margin, margin >= 0.0, false});
  }
  /// A check that holds only within ContainmentOptions::tol (a flat outer set) says so.
  void zonotope(const std::string& condition, const ZonotopeContainment& c) {
    certificate_.checks.push_back({c.within_tolerance ? condition + " (flat outer set: residual within tol)" : condition,
                                   "2.15", 1.0 - c.scaling, c.contained, c.within_tolerance});
  }
  /// A structural condition of the controller (no containment test; margin 0 or -1, not
  /// counted in min_margin).
  void structure(const std::string& condition, bool holds) {
    certificate_.checks.push_back({condition, "structure", holds ? 0.0 : -1.0, holds, false});
  }
  void nested(const std::string& prefix, const Certificate& nested) {
    for (const CertificateCheck& c : nested.checks)
      certificate_.checks.push_back({prefix + c.condition, c.test, c.margin, c.holds, c.within_tolerance});
  }

 private:
  Certificate& certificate_;
};

void summarize(Certificate& certificate) {
  certificate.min_margin = kInf;
  size_t failed = 0;
  const CertificateCheck* first_failed = nullptr;
  for (const CertificateCheck& c : certificate.checks) {
    // Structural checks have no margin in the units of a containment test.
    if (c.test != "structure") certificate.min_margin = std::min(certificate.min_margin, c.margin);
    if (!c.holds) {
      ++failed;
      if (first_failed == nullptr) first_failed = &c;
    }
  }
  certificate.holds = failed == 0;
  std::ostringstream s;
  s.precision(3);
  if (certificate.holds) {
    s << certificate.checks.size() << " checks hold, min margin " << certificate.min_margin;
  } else {
    s << failed << " of " << certificate.checks.size() << " checks fail, first " << first_failed->condition
      << " (test " << first_failed->test << ", margin " << first_failed->margin << ")";
  }
  certificate.summary = s.str();
}

void requireSameK(const Matrix& a, const Matrix& b, const std::string& what) {
  const bool same = a.rows() == b.rows() && a.cols() == b.cols() &&
                    maxAbs(Matrix(a - b)) <= 1e-12 * (1.0 + maxAbs(a));
  require(same, what);
}

}  // namespace

ReachSequence controllerReach(const SafeSetProblem& problem, const SafeSetResult& result, int steps,
                              Index max_disturbance_generators) {
  const SampledModel& model = problem.model;
  const SafeSetController& ctl = result.controller;
  const size_t L = ctl.correction.size();
  require(steps >= 0, "controllerReach: steps must be >= 0");
  require(result.safe_set.dim() == model.nx(), "controllerReach: safe_set has dimension " +
                                                   std::to_string(result.safe_set.dim()) + ", expected n_x = " +
                                                   std::to_string(model.nx()));
  require(ctl.after == AfterSequence::StateFeedback || static_cast<size_t>(steps) <= L,
          "controllerReach: steps = " + std::to_string(steps) + " exceeds the correction sequence (" +
              std::to_string(L) + ") of a Restart/Terminal controller");
  const bool uses_feedback = ctl.kind == ControllerKind::StateFeedback || L == 0 ||
                             (ctl.after == AfterSequence::StateFeedback && static_cast<size_t>(steps) >= L);
  if (uses_feedback) requireGainShape(model, ctl.K, "controllerReach");
  if (ctl.kind == ControllerKind::DisturbanceFeedback && L > 0)
    require(result.disturbance_set.dim() == model.naug(),
            "controllerReach: disturbance_set has dimension " + std::to_string(result.disturbance_set.dim()) +
                ", expected n_x + n_u = " + std::to_string(model.naug()) + " for disturbance feedback");
  requireCorrectionShapes(model, result, "controllerReach");

  if (ctl.kind == ControllerKind::StateFeedback || L == 0) {
    DisturbanceReachOptions options;
    options.max_generators = max_disturbance_generators;
    options.estimation_error = problem.estimation_error;
    options.initial_set_of = result.safe_set_of;
    return stateFeedbackReach(model, result, steps, options);
  }
  require(problem.estimation_error.dim() == 0,
          "controllerReach: output feedback (an estimation error set) is not supported for disturbance feedback");
  return disturbanceFeedbackReach(model, result, steps);
}

Certificate certifySafeSet(const SafeSetProblem& problem, const SafeSetResult& result,
                           const SafeSetResult* recurrent, const CertifyOptions& options) {
  const SampledModel& model = problem.model;
  const HPolytope& X = problem.state_constraints;
  const HPolytope& U = problem.input_constraints;
  requireProblemShape(problem, "certifySafeSet", false, true);
  require(result.safe_set.dim() == model.nx(), "certifySafeSet: safe_set has dimension " +
                                                   std::to_string(result.safe_set.dim()) + ", expected n_x = " +
                                                   std::to_string(model.nx()));
  const SafeSetController& ctl = result.controller;
  const int L = static_cast<int>(ctl.correction.size());
  const int kr = result.return_step;

  Certificate certificate;
  CheckList checks(certificate);
  checks.polytope("safe set in X", containmentMargin(X, result.safe_set));

  if (ctl.kind == ControllerKind::DisturbanceFeedback && L > 0) {
    // The λ_{w,k} of (2.24) exist only if the model's W~ lies in the W~ the method used.
    require(result.disturbance_set.dim() == model.naug(),
            "certifySafeSet: disturbance_set has dimension " + std::to_string(result.disturbance_set.dim()) +
                ", expected n_x + n_u = " + std::to_string(model.naug()));
    checks.zonotope("W~ of the model in disturbance_set",
                    zonotopeContainment(model.W_aug, result.disturbance_set, options.containment));
  }

  const bool recurrent_set = L == 0 && ctl.after == AfterSequence::StateFeedback;
  int steps = L;
  if (recurrent_set) {
    checks.structure("return step k_r >= 1", kr >= 1);
    steps = std::max(kr, 0);
  } else if (ctl.after == AfterSequence::Restart) {
    checks.structure("Restart: return step k_r = correction length " + std::to_string(L), kr == L && L >= 1);
  }

  const HPolytope xu = detail::stateInputPolytope(X, U);
  const std::string label = model.continuous()
                                ? (recurrent_set ? "(3.14b,c) k=" : "R~([t_k, t_k+1)) in X x U k=")
                                : (recurrent_set ? "(3.14b,c) at t_k, k=" : "R~(t_k) in X x U k=");
  DisturbanceReachOptions dist;
  dist.max_generators = options.max_disturbance_generators;
  dist.estimation_error = problem.estimation_error;
  // A set of estimates x̂(t_0) (output-feedback (3.20)/(3.22)): x(t_0) = x̂(t_0) + e, the error in
  // the state rows at t_0 ((4.6a)); the homogeneous part starts from the set itself.
  dist.initial_set_of = result.safe_set_of;
  if (result.safe_set_of == InitialSetOf::Estimates) {
    require(problem.estimation_error.dim() == model.nx(),
            "certifySafeSet: a safe set of estimates needs problem.estimation_error (output feedback)");
    require(ctl.kind == ControllerKind::StateFeedback && !recurrent_set,
            "certifySafeSet: a safe set of estimates needs a state feedback controller with corrections");
  } else if (problem.estimation_error.dim() > 0) {
    // λ of a set of states would need the unmeasured x(t_0): only u = K x̂ is executable.
    require(L == 0, "certifySafeSet: with output feedback a safe set of states has no corrections (u = K x^); "
                    "correction sequences need a set of estimates (safe_set_of)");
  }
  Zonotope final_state;
  Zonotope final_disturbance;  // state feedback: the disturbance part at t_steps (Prop. 3.9 chain)
  if (ctl.kind == ControllerKind::StateFeedback || L == 0) {
    // Same sets as controllerReach, streamed.
    requireGainShape(model, ctl.K, "certifySafeSet");
    requireCorrectionShapes(model, result, "certifySafeSet");
    const StreamedStateFeedback streamed = streamStateFeedback(model, result, steps, dist, xu);
    for (int k = 0; k < steps; ++k) checks.polytope(label + std::to_string(k), streamed.margins[static_cast<size_t>(k)]);
    final_state = (streamed.homogeneous + streamed.disturbance).project(0, model.nx());
    final_disturbance = streamed.disturbance;
  } else {
    const ReachSequence seq = controllerReach(problem, result, steps, options.max_disturbance_generators);
    for (int k = 0; k < steps; ++k) {
      const size_t kk = static_cast<size_t>(k);
      checks.polytope(label + std::to_string(k),
                      containmentMargin(xu, model.continuous() ? seq.time_interval[kk] : seq.time_point[kk]));
    }
    final_state = seq.time_point[static_cast<size_t>(steps)].project(0, model.nx());
  }

  if (recurrent_set) {
    if (kr < 1) {
      summarize(certificate);
      return certificate;
    }
    const std::string return_label = "(3.14a) return at k=" + std::to_string(kr);
    const ZonotopeContainment direct = zonotopeContainment(final_state, result.safe_set, options.containment);
    if (direct.contained) {
      checks.zonotope(return_label, direct);
    } else {
      // Prop. 3.9: S ⊆ box(X) and R(t_kr, box(X)) ⊆ S give R(t_kr, S) ⊆ S (monotonicity); the
      // disturbance part of R(t_kr, box(X)) is the one of R(t_kr, S) (Theorem 3.6).
      const Interval box = X.boxEnclosure();
      const double in_box = containmentMargin(box.toPolytope(), result.safe_set);
      Zonotope from_box = augmentWithFeedback(box.toZonotope(), ctl.K);
      for (int k = 0; k < kr; ++k) from_box = nextClosedLoopTimePoint(model, ctl.K, from_box, false);
      const ZonotopeContainment chain = zonotopeContainment((from_box + final_disturbance).project(0, model.nx()),
                                                            result.safe_set, options.containment);
      if (!(in_box >= 0.0 && chain.contained)) checks.zonotope(return_label, direct);
      checks.polytope(return_label + " via Prop. 3.9: safe set in box(X)", in_box);
      checks.zonotope(return_label + " via Prop. 3.9: R~(t_k, box(X)) in safe set", chain);
    }
  } else if (ctl.after == AfterSequence::Restart) {
    checks.zonotope("return into the safe set at k=" + std::to_string(L),
                    zonotopeContainment(final_state, result.safe_set, options.containment));
  } else if (ctl.after == AfterSequence::Terminal) {
    require(ctl.terminal != nullptr, "certifySafeSet: controller.after is Terminal but controller.terminal is null");
    require(ctl.terminal->safe_set.dim() == model.nx(), "certifySafeSet: terminal safe_set has dimension " +
                                                            std::to_string(ctl.terminal->safe_set.dim()));
    checks.zonotope("(3.22c) into the terminal set at k=" + std::to_string(L),
                    zonotopeContainment(final_state, ctl.terminal->safe_set, options.containment));
    checks.nested("terminal: ", certifySafeSet(problem, *ctl.terminal, recurrent, options));
  } else {
    // after == StateFeedback with corrections: (3.21), Prop. 3.12.
    require(recurrent != nullptr,
            "certifySafeSet: a controller that hands over to u = K x after its corrections needs the "
            "recurrent safe set S_Kx of that K");
    const SafeSetController& rc = recurrent->controller;
    require(rc.kind == ControllerKind::StateFeedback && rc.correction.empty() &&
                rc.after == AfterSequence::StateFeedback,
            "certifySafeSet: the recurrent set must have a StateFeedback controller without corrections");
    requireSameK(rc.K, ctl.K, "certifySafeSet: the recurrent set was computed for another K");
    checks.zonotope("(3.21) into S_Kx at k=" + std::to_string(L),
                    zonotopeContainment(final_state, recurrent->safe_set, options.containment));
    checks.nested("recurrent: ", certifySafeSet(problem, *recurrent, nullptr, options));
  }
  summarize(certificate);
  return certificate;
}

}  // namespace safeset
