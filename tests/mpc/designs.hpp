#pragma once
/// Designs shared by the mpc tests (built once per test executable).
#include <algorithm>
#include <iostream>

#include "plants.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/mpc/mpc_design.hpp"

namespace safeset::test {

inline MpcProblem problemOf(const OutputFeedbackPlant& p, int horizon) {
  MpcProblem problem;
  problem.model = p.model;
  problem.output = p.output;
  problem.initial_error = p.initial_error;
  problem.state_constraints = p.state_constraints;
  problem.input_constraints = p.input_constraints;
  problem.K = p.K;
  problem.horizon = horizon;
  return problem;
}

inline MpcProblem quadrotorProblem() { return problemOf(quadrotor(), 20); }

/// Sec. 4.5.2: N = 20, ε = 0.1 for Alg. 3.1 and 3.3; the uncontrollable tubes are reduced to
/// 5 n_x generators per step (sound) to keep the Γ* LPs small.
inline const MpcDesign& quadrotorDesign() {
  static const MpcDesign design = [] {
    MpcDesignOptions options;
    options.terminal.small.epsilon = 0.1;
    options.terminal.scaled.epsilon = 0.1;
    options.reach.max_generators = 60;
    const Stopwatch clock;
    MpcDesign d = designMpc(quadrotorProblem(), options);
    std::cout << "quadrotor design: " << clock.seconds() << " s, Z* with " << d.terminal.scaled.safe_set.numGenerators()
              << " generators, max ||Gamma*||_inf "
              << *std::max_element(d.terminal_constraint.gamma_norm.begin(), d.terminal_constraint.gamma_norm.end())
              << "\n";
    return d;
  }();
  return design;
}

}  // namespace safeset::test
