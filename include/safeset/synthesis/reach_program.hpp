#pragma once
/// The controlled reachable sets (3.5)/(3.8) (state feedback (3.4)) or (3.11) (disturbance
/// feedback (3.10)) from a variable initial set Z_x(t_0), as variables and equality rows of a
/// sparse LinearProgram (docs/numerics.md §3.6 "sparse, not condensed"). One implementation shared by every
/// synthesis program: (3.15), (3.16), (3.17), (3.20), (3.22), (3.23) differ only in the rows
/// added on top (containment in X × U, terminal conditions, costs).
///
/// Layout. Step k = 0..N has augmented variables a_k (n~ × 1) and H_k (n~ × cols_k) with
/// [c_x(t_{k+1}) G_x(t_{k+1})] = [A_D B_D] [a_k H_k] (addTimePointRows).
///   StateFeedback: the homogeneous part of Theorem 3.6 only; cols_k = m = gen(Z_x(t_0));
///     input rows = K state rows + correction (c_u(t_k), G_u(t_k) variables, n_u × (1 + m)).
///     The disturbance part R~(t_k, {0}, {0}) (disturbanceReach) is the constant part.
///   DisturbanceFeedback: the whole set; W~ reduced to `disturbance_order` (sound); cols_k =
///     m + k g_w, the state rows of the g_w columns appended at each step are the constant
///     generators of Π_x W~ (fixed by bounds), W~'s centre enters the centre rows; input rows
///     are the free correction variables c_u(t_k), G_u(t_k). The constant part of a time point
///     is {0}; of a time interval it is W~ ((2.22b) adds W~ once).
/// Time intervals use timeIntervalHomogeneous (epigraph variables for the F ⊗ Z term);
/// `sampling_times_only` (and DT models) constrain the time points instead.
#include <memory>
#include <optional>
#include <vector>

#include "safeset/opt/linear_program.hpp"
#include "safeset/reach/affine_reach.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/synthesis/containment_rows.hpp"
#include "safeset/synthesis/safe_set_result.hpp"

namespace safeset {

/// How Z_x(t_0) = <c, G> depends on the program's variables.
struct InitialSetParameterization {
  enum class Kind {
    GeneratorScaled,  ///< G = G_fixed diag(s), s >= min_scaling ((3.16c), (3.20b), ...)
    FreeGenerators,   ///< G free n_x × m ((3.15))
    Fixed,            ///< G = G_fixed, c = fixed_center constants ((3.17))
  };
  Kind kind = Kind::GeneratorScaled;
  Matrix fixed_generators;            ///< GeneratorScaled, Fixed: n_x × m
  Index free_generator_count = 0;     ///< FreeGenerators: m
  double min_scaling = 0.0;           ///< lower bound of s (> 0 where the method needs s > 0)
  std::optional<Vector> fixed_center; ///< given: c is this constant (required for Fixed)
};

struct ReachProgramOptions {
  ControllerKind controller = ControllerKind::StateFeedback;
  int steps = 1;      ///< N >= 1 (k_{x,0})
  Matrix K;           ///< StateFeedback: n_u × n_x
  /// StateFeedback: cap of the disturbance part (0 = exact), as DisturbanceReachOptions.
  Index max_disturbance_generators = 0;
  /// DisturbanceFeedback: Π_x W~ is reduced to this order (1 = a box/parallelotope with n_x
  /// generators, Girard) before it enters the program; 0 keeps every generator.
  Index disturbance_order = 1;
  /// Constrain time points instead of time intervals (a DT version of a CT model, Fig. 3.8).
  bool sampling_times_only = false;
  /// StateFeedback only: output feedback (Sec. 4.3.3) with x(t_k) − x̂(t_k) ∈ E at every sampling
  /// time; Z_x(t_0) is then the set of estimates x̂(t_0) (InitialSetOf::Estimates) and the
  /// constant parts carry E (see the constructor). Dimension 0: state feedback.
  Zonotope estimation_error;
};

class ReachProgram {
 public:
  /// Adds the variables and link rows of steps 0..N to `lp` (which must outlive this object).
  /// Throws InvalidInput on inconsistent dimensions or options.
  ReachProgram(LinearProgram& lp, const SampledModel& model, const InitialSetParameterization& initial,
               const ReachProgramOptions& options);

  [[nodiscard]] int steps() const;
  [[nodiscard]] ControllerKind controller() const;
  [[nodiscard]] Index initialGeneratorCount() const;  ///< m

  /// Z_x(t_0) variables: centre n_x × 1 (rows 0 if fixed), scaling m × 1 (GeneratorScaled
  /// only, else rows 0), and the state generator variables of step 0 (n_x × m).
  [[nodiscard]] const VariableMatrix& initialCenter() const;
  [[nodiscard]] const VariableMatrix& initialScaling() const;
  [[nodiscard]] const VariableMatrix& initialGenerators() const;
  /// Z_x(t_0) as the outer set of addZonotopeContainmentRows (GeneratorScaled or Fixed).
  [[nodiscard]] ScaledZonotopeVariables initialSetAsOuter() const;

  /// Augmented variables of step k (0..N).
  [[nodiscard]] const VariableMatrix& center(int k) const;
  [[nodiscard]] const VariableMatrix& generators(int k) const;

  /// The variable part of the augmented set at t_k (k = 0..N) and for [t_k, t_{k+1})
  /// (k = 0..N-1; the first call for k adds its epigraph variables), and their constant
  /// parts (see the top of this file). The reachable set is variable part ⊕ constant part.
  [[nodiscard]] AffineZonotope timePoint(int k) const;
  [[nodiscard]] AffineZonotope timeInterval(int k);
  [[nodiscard]] const Zonotope& constantPoint(int k) const;
  [[nodiscard]] const Zonotope& constantInterval(int k) const;
  /// W~ as used (augmented; reduced for DisturbanceFeedback).
  [[nodiscard]] const Zonotope& disturbanceSet() const;

  /// R~([t_k, t_{k+1})) ⊆ X × U for k = 0..N-1 (time points if sampling_times_only or DT):
  /// the constant part tightens X × U (tightenByDisturbance), the variable part gets (2.14)
  /// rows; every row backed off by backoff · (1 + |rhs|). ((3.16g,h), (3.20d,e), ...)
  void constrainIntervals(const HPolytope& X, const HPolytope& U, double backoff);
  /// Π_u R~(t_k) ⊆ U for k in [first, last] (time points; (3.17d)).
  void constrainInputPoints(const HPolytope& U, int first, int last, double backoff);
  /// (3.20c): homogeneous state part at t_N is {0} (centre and generators). StateFeedback only.
  void addZeroTerminal();
  /// (3.22c): Π_x R~(t_N) ⊆ S (constant zonotope), by (2.15) rows.
  void addTerminalInZonotope(const Zonotope& terminal_set, double backoff);
  /// (3.16d), (3.23c): Π_x R~(t_N) ⊆ Z_x(t_0) (GeneratorScaled), by (2.15) rows.
  void addTerminalInInitialSet(double backoff);

  /// StateFeedback: re-poses the program for `model`, the program's model with another
  /// disturbance set W~ (the online model updates of Sec. 5.4.4). W~ enters the program only
  /// through the constant parts (Theorem 3.6), i.e. the right-hand sides of the rows of
  /// constrainIntervals and constrainInputPoints: those are recomputed for the new constant
  /// parts as a fresh construction computes them, so the program is then the one
  /// ReachProgram(lp, model, ...) with the same calls would build (same rows, same numbers);
  /// the matrix, the bounds and every other row are unchanged. InvalidInput for disturbance
  /// feedback, after addTerminalInZonotope / addTerminalInInitialSet (their (2.15) rows hold the
  /// constant part's generators in the matrix), or if `model` differs from the program's in
  /// anything but W~ (e^{Ã dt}, F, dimensions).
  void setDisturbance(const SampledModel& model);

  /// Values at a primal point x of the program: Z_x(t_0), and the controller with the
  /// correction sequence Z_u(t_0..t_{N-1}) (kind and K set; `after` left to the caller).
  /// DisturbanceFeedback corrections have n_u × (m + k g_w) generators.
  [[nodiscard]] Zonotope initialSetAt(const Eigen::Ref<const Vector>& x) const;
  [[nodiscard]] SafeSetController controllerAt(const Eigen::Ref<const Vector>& x) const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace safeset
