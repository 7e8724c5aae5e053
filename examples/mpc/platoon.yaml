# Vehicle platoon, dissertation Sec. 4.5.1 (model of Sec. 3.6.3, T_i = 0.5 s): robust
# output-feedback dual-mode MPC of Chapter 4 with dt = 0.15 s, N = 20 and Table 4.1's bounds;
# K of (3.26) (u = K x^), only the distances and relative velocities measured.
#   ./build/release/safeset mpc examples/mpc/platoon.yaml --runs 10 --out out/mpc_platoon.json
# Terminal set (Sec. 4.3.3, 4.5.1): output-feedback Alg. 3.1 + 3.3, then (3.22) into that set
# (k_x0 = 35, geometric mean, G_fixed = reduce(S*, 2)), a set of estimates with a correction
# sequence in mode 2. Measurements: docs/numerics.md §10.7.
# The uncontrollable tubes are the joint zonotopes of x and x - x^ (docs/numerics.md §10.2): with
# (4.6c)'s independent -K E(t_i) the input rows were tightened by up to 5.9 of 8 and no initial
# plan existed. Design ~3-8 min under load incl. E_inf; save it with --controller-out and reuse
# it with --controller.
name: vehicle platoon (3 followers)
system:
  time: continuous
  A: [[0, 1, 0, 0, 0, 0, 0, 0, 0],
      [0, 0, -1, 0, 0, 0, 0, 0, 0],
      [0, 0, -2, 0, 0, 0, 0, 0, 0],
      [0, 0, 0, 0, 1, 0, 0, 0, 0],
      [0, 0, 1, 0, 0, -1, 0, 0, 0],
      [0, 0, 0, 0, 0, -2, 0, 0, 0],
      [0, 0, 0, 0, 0, 0, 0, 1, 0],
      [0, 0, 0, 0, 0, 1, 0, 0, -1],
      [0, 0, 0, 0, 0, 0, 0, 0, -2]]
  B: [[0, 0, 0],
      [0, 0, 0],
      [2, 0, 0],
      [0, 0, 0],
      [0, 0, 0],
      [0, 2, 0],
      [0, 0, 0],
      [0, 0, 0],
      [0, 0, 2]]
  E: [[0],
      [1],
      [0],
      [0],
      [0],
      [0],
      [0],
      [0],
      [0]]
  dt: 0.15
constraints:
  state: {lower: [-10, -5, -8, -10, -5, -8, -10, -5, -8], upper: [10, 5, 8, 10, 5, 8, 10, 5, 8]}
  input: {lower: [-8, -8, -8], upper: [8, 8, 8]}
disturbance: {lower: [-1], upper: [1]}        # a^(0) in [-1, 1] m/s^2 (Table 4.1)
feedback:
  K: [[0.8025, 2.434, -0.7877, -0.4099, 0.2135, -0.0225, -0.0971, 0.1813, -0.0473],
      [0.4359, 1.907, -0.0377, 0.5968, 1.8129, -0.6198, -0.2975, 0.0647, -0.0398],
      [0.3566, 1.7865, -0.0482, 0.4236, 1.6284, -0.0438, 0.6363, 1.536, -0.5678]]
names: {states: [e1, e1_dot, a1, e2, e2_dot, a2, e3, e3_dot, a3], inputs: [u1, u2, u3]}
mpc:
  output:
    C: [[1, 0, 0, 0, 0, 0, 0, 0, 0],
        [0, 1, 0, 0, 0, 0, 0, 0, 0],
        [0, 0, 0, 1, 0, 0, 0, 0, 0],
        [0, 0, 0, 0, 1, 0, 0, 0, 0],
        [0, 0, 0, 0, 0, 0, 1, 0, 0],
        [0, 0, 0, 0, 0, 0, 0, 1, 0]]
    noise: {lower: [-0.05, -0.05, -0.05, -0.05, -0.05, -0.05], upper: [0.05, 0.05, 0.05, 0.05, 0.05, 0.05]}
  initial_error: {lower: [-0.5, -0.5, -0.5, -0.5, -0.5, -0.5, -0.5, -0.5, -0.5],
                  upper: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5]}
  initial_state: [-9, 4, 7, 9, -4, 7, 3, 3, 0]
  # x^(t_0) is not given in Sec. 4.5.1 (one initial plan for all runs of Fig. 4.4); drawn in
  # x(t_0) + (-E(t_0)) the set x^ + E(t_0) reaches the faces of X (x(t_0) is exactly 2 * 0.5 from
  # six of them) and the first interval cannot be certified (docs/numerics.md §10.7).
  initial_estimate: [-9, 4, 7, 9, -4, 7, 3, 3, 0]
  horizon: 20
  alpha: 0.001
  cost: {state: 1, input: 10, terminal: 1}
  # Sec. 4.5.1's ε; E = (1 + beta*) E_inf (494 generators) reduced to order 5 for Alg. 3.1/3.3/(3.22)
  terminal: {method: large, steps: 35, cost: geomean, generator_order: 2,
             small_epsilon: 0.01, scaled_epsilon: 0.01, error_order: 5}
  error_sets: {epsilon: 0.01, box_enlargement: 0.1}
  max_generators: 200      # of the joint tubes; 45 left the (4.6c) tightening of start index 0 empty
  deadline_ms: 150
