#pragma once
/// The online robust safety filter, Alg. 5.1 (Sec. 5.4.2, 5.4.3), for a FilterDesign of the
/// identified DT model M* = (Â_D, B̂_D, Ŵ_D). At step k, given the measured x(t_k) and the
/// desired input ũ(t_{k+1}) of the next step, step() returns u(t_k) and then solves (5.9):
///   - u(t_k) = ū*(t_k), the input (5.9) verified one step earlier (ū*(t_0) = u(t_0) of reset());
///   - if ū*(t_k) = ∅ ((5.9) was infeasible), the backup: the stored (3.20) controller (3.4),
///     (3.21) started at t_k with λ_{x,0} by (5.10) from the (5.9) solution made for t_k
///     (two steps earlier); it keeps running until (5.9) is feasible again;
///   - (5.9) for x(t_k), u(t_k), ũ(t_{k+1}): the input ū(t_{k+1}) ∈ U closest to ũ(t_{k+1}) in
///     the 2-norm with reduce(Z̄_x(t_{k+2}), 1) ⊆ Z_x*(t_0) by (5.9e)–(5.9g), a DenseQp whose
///     answer is re-checked rigorously (sets/containment.hpp, docs/numerics.md §11.5);
///   - the conformance check (Def. 5.1) of the sample (x(t_{k−1}), u(t_{k−1}), x(t_k)):
///     ŵ = x(t_k) − Â x(t_{k−1}) − B̂ u(t_{k−1}) ∈ E Ŵ_D.
/// A violation is reported (SafetyFilterStep::conformant, violations()); the update of the
/// model (Sec. 5.4.4) is not done here but by UpdatingSafetyFilter (updating_safety_filter.hpp),
/// which uses stepBackup() while an update runs and adopt() to hand over to the filter of the
/// updated model. Without conformance the guarantee (Thm. 5.6) is void:
/// the filter keeps running, and a backup start whose state is outside Z_x*(t_0) throws
/// NotCertified (no backup exists there).
///
/// Thm. 5.6 assumes x(t_0) ∈ Z_x*(t_0) and {Â x(t_0) + B̂ u(t_0)} ⊕ Ŵ ⊆ Z_x*(t_0) (checked
/// at k = 0) and (5.9) feasible at k = 0 (not required: a backup at k = 1 fits λ_{x,0} by
/// (2.1), as there is no (5.10) for t_1).
///
/// `problem` and `design` must outlive the filter. One filter per plant; not thread-safe.
#include <memory>
#include <vector>

#include "safeset/control/safe_set_controller.hpp"
#include "safeset/filter/filter_design.hpp"
#include "safeset/opt/dense_qp.hpp"
#include "safeset/sets/containment_witness.hpp"
#include "safeset/sets/parameter_fit.hpp"

namespace safeset {

struct SafetyFilterOptions {
  /// Backoff of (5.9g) and (5.9b) in the QP: |[Γ γ]| 1 <= 1 − backoff and H_U ū <= h_U −
  /// backoff (1 + |h_U|), so that the answer passes the exact a-posteriori checks (ū ∈ U
  /// without tolerance; P(t_{k+2}) ⊆ Z_x*(t_0) by verifyContainmentWitness, rigorous). An
  /// answer that fails them counts as infeasible (backup). In [0, 1e-3].
  double backoff = 1e-9;
  /// Conformance: ŵ ∈ E Ŵ_D if its parameter vector (2.1) has ||λ||_∞ <= 1 + this. >= 0.
  double conformance_tolerance = 1e-9;
  /// (5.9g) Σ_j |Γ_ij| + |γ_i| <= 1 of generator i is written as its 2^{g+1} sign rows (g =
  /// columns of G_P) when 2^{g+1} <= this, else with epigraph variables T_ij >= |Γ_ij|, t_i >=
  /// |γ_i| (2 g + 3 rows, g + 1 more variables). The same program either way; the sign rows
  /// make a smaller QP (docs/numerics.md §11.5). >= 0 (0: always the epigraph).
  Index max_sign_rows_per_generator = 64;
};

/// What one step() did.
struct SafetyFilterStep {
  Vector input;             ///< u(t_k), to be applied until t_{k+1}
  bool backup = false;      ///< u(t_k) came from the backup controller (ū*(t_k) = ∅)
  bool backup_start = false;///< the backup started at this step
  /// u(t_k) differs from the desired ũ(t_k) given one step earlier (false at k = 0).
  bool intervened = false;
  bool backup_fitted = false;  ///< the backup started with λ_{x,0} from (2.1), not (5.10)
  bool solved = false;      ///< (5.9) for ũ(t_{k+1}) was feasible: ū*(t_{k+1}) is set
  bool conformant = true;   ///< the sample ending at x(t_k) is in the model (true at k = 0)
  double conformance_scaling = 0.0;  ///< ||λ||_∞ of ŵ in E Ŵ_D (+inf off its hull; 0 at k = 0)
};

/// A sample (x(t_{k−1}), u(t_{k−1}), x(t_k)) the model M* does not explain (Def. 5.1).
struct ConformanceViolation {
  int step = 0;  ///< k
  Vector state, input, next_state;
  Vector residual;       ///< ŵ = x(t_k) − Â x(t_{k−1}) − B̂ u(t_{k−1})
  double scaling = 0.0;  ///< ||λ||_∞ of ŵ in E Ŵ_D (> 1 + conformance_tolerance)
};

struct SafetyFilterCounts {
  int steps = 0;
  int interventions = 0;    ///< steps with SafetyFilterStep::intervened
  int backup_steps = 0;     ///< steps with u(t_k) from the backup
  int backup_starts = 0;
  int backup_fits = 0;      ///< backup starts whose λ_{x,0} came from (2.1), not (5.10)
  int infeasible = 0;       ///< (5.9) infeasible (or its answer failed the a-posteriori check)
  int conformance_violations = 0;
};

class SafetyFilter {
 public:
  /// `problem` is the identified model with X, U (and K) the design was made for. Throws
  /// InvalidInput if the design does not fit it (dimensions of Z_x*(t_0), G_P, c_P) or on bad
  /// options.
  SafetyFilter(const SafeSetProblem& problem, const FilterDesign& design, const SafetyFilterOptions& options = {});

  /// Alg. 5.1 line 1: ū*(t_0) = u(t_0) and k = 0. InvalidInput if u(t_0) has the wrong size,
  /// is not finite or not in U (tolerance 1e-9 (1 + |h_U|)).
  void reset(const Vector& u0);

  /// One step of Alg. 5.1 at k: x = x(t_k), desired_next = ũ(t_{k+1}) (outside U it is
  /// projected like any unsafe input). InvalidInput before reset(), on wrong sizes or
  /// non-finite entries, and at k = 0 if x(t_0), u(t_0) violate the hypotheses of Thm. 5.6
  /// above; NotCertified if a backup must start from a state outside Z_x*(t_0) (only after a
  /// non-conformant sample).
  SafetyFilterStep step(const Vector& x, const Vector& desired_next);
  /// Alg. 5.1 with ū*(t_k) = ∅ and no (5.9) (Sec. 5.4.4: while a model update runs there is no
  /// conformant model): the conformance check, then u(t_k) from the backup (3.4)/(3.21), started
  /// here (by (5.10) if the (5.9) answer made for t_k exists, else by (2.1)) unless it is running;
  /// ū*(t_{k+1}) = ∅. Preconditions and errors as step(), except that it must not be the first
  /// step after reset() (InvalidInput: Thm. 5.6 needs (5.9) at k = 0).
  SafetyFilterStep stepBackup(const Vector& x);

  /// Takes over a plant at step k from another filter (the old model's, Sec. 5.4.4): x = x(t_k),
  /// u = u(t_k) (applied by the other filter), desired_next = ũ(t_{k+1}). Solves (5.9) for them
  /// and returns whether it was feasible. If it was, the next step() applies ū*(t_{k+1}) and a
  /// backup from t_{k+2} on has its (5.10); if not, the filter is left as before the call (the
  /// caller keeps the old filter and tries again at the next step, CH4_CH5.md §5 item 22). The
  /// counters restart. InvalidInput on wrong sizes, non-finite entries, k < 1 or u ∉ U.
  bool adopt(int k, const Vector& x, const Vector& u, const Vector& desired_next);

  /// step(x, desired_next).input.
  [[nodiscard]] Vector filter(const Vector& x, const Vector& desired_next) { return step(x, desired_next).input; }

  [[nodiscard]] const SafetyFilterCounts& counts() const { return counts_; }
  /// Every non-conformant sample so far, in order: the input of an update (Sec. 5.4.4).
  [[nodiscard]] const std::vector<ConformanceViolation>& violations() const { return violations_; }

 private:
  /// One answer of (5.9) made at step j: ū*(t_{j+1}) and γ*, Γ*, c_P* of t_{j+2}.
  struct Solution {
    bool feasible = false;
    Vector input;   ///< ū*(t_{j+1})
    Vector gamma;   ///< γ*(t_{j+2}), p
    Matrix Gamma;   ///< Γ*(t_{j+2}), p × gen(G_P)
    Vector c_P;     ///< c_P*(t_{j+2})
  };

  /// The matrices of (5.9) into solver_ (fixed) and the constant vectors into qp_.
  void buildFilterProgram();
  /// Upper bound B of ||aux||² for every feasible point, aux the variables besides ū (p with
  /// sign rows, 2p with the epigraph variables), by (5.9g).
  [[nodiscard]] double auxiliaryNormBound() const;
  /// The vectors of (5.9) for one step: d = c_x − c_P without B̂ū (the right-hand side of
  /// (5.9f)) and ũ.
  void setStepData(const Vector& d, const Vector& desired);
  void solveFilterProgram(const Vector& x, const Vector& u, const Vector& desired, Solution& out);
  /// (5.9) with ū = ũ fixed (the U rows without backoff), checked by acceptSolution.
  bool solveWithDesired(const Vector& desired, const Vector& c_fixed, Solution& out);
  /// H_U v <= h_U − backoff (1 + |h_U|), the U rows of the projection QP.
  [[nodiscard]] bool insideBackedOff(const Vector& v) const;
  bool acceptSolution(const Vector& qp_x, const Vector& c_fixed, Solution& out) const;
  void setInputRowsBackoff(bool on);
  void checkConformance(const Vector& x, SafetyFilterStep& result);
  void checkInitialState(const Vector& x) const;
  bool startBackup(const Vector& x);
  void requireState(const Vector& x) const;
  void requireDesired(const Vector& desired_next) const;
  void applyBackup(const Vector& x, SafetyFilterStep& result);
  void finishStep(const Vector& x, const SafetyFilterStep& result, const Vector& desired_next, Solution next);

  const SafeSetProblem* problem_;
  const FilterDesign* design_;
  SafetyFilterOptions options_;
  SafeSetControllerRuntime backup_;
  std::shared_ptr<const ZonotopeParameterFitter> conformance_fitter_;  ///< for E Ŵ_D
  ContainmentWitnessChecker containment_;  ///< (2.15) into Z_x*(t_0), for every (5.9) answer
  DenseQpSolver solver_;  ///< with the fixed matrices of (5.9) (buildFilterProgram)
  DenseQp qp_;            ///< the vectors of (5.9); its matrices are empty
  bool sign_rows_ = true;   ///< (5.9g) as sign rows (else epigraph variables)
  bool null_space_ = false; ///< (5.9e, f) eliminated by G_x*⁺ and null(G_x*) (else equality rows)
  Index terms_ = 0;         ///< terms per generator: Γ_i1 .. Γ_ig, γ_i
  /// Term (i, c) = row i (g + 1) + c of term_coefficients_ v + term_offsets_ (+ (G⁺d)_i for γ_i
  /// in the null-space form).
  Matrix term_coefficients_;
  Vector term_offsets_;
  Matrix gamma_pseudo_inverse_;  ///< G_x*⁺ (null-space form)
  Matrix input_to_gamma_;        ///< G_x*⁺ B̂ (null-space form)
  Vector row_offset_weight_;     ///< weight of (G⁺d)_i in each row's bounds (null-space form)
  std::vector<Index> row_generator_;  ///< generator i of each row
  Vector base_lower_, base_upper_;    ///< row bounds without the step's offsets
  DenseQpSolution qp_solution_;
  /// The two QPs of (5.9) (ū fixed to ũ, the projection), each warm-started with the active set
  /// of its last optimal solve (the structure of the rows never changes; answers are checked
  /// a posteriori either way).
  DenseQpOptions fixed_options_, projection_options_;
  /// The last step intervened: solve the projection first (solveFilterProgram).
  bool projection_first_ = false;
  Matrix A2_, AB_;  ///< Â², Â B̂ of (5.9c)

  bool started_ = false;
  int k_ = 0;
  bool in_backup_ = false;
  Vector last_state_, last_input_, last_desired_;
  Solution last_;      ///< made at k − 1: ū*(t_k), parameters of t_{k+1}
  Solution before_;    ///< made at k − 2: parameters of t_k
  SafetyFilterCounts counts_;
  std::vector<ConformanceViolation> violations_;
};

}  // namespace safeset
