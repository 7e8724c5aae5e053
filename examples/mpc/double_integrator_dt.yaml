# A small example of the robust output-feedback MPC of Chapter 4 (not from the dissertation):
# the DT double integrator with only the position measured, N = 6. It designs in about a second
# and is what the CLI tests run.
#   ./build/release/safeset mpc examples/mpc/double_integrator_dt.yaml --runs 20 --out out/mpc_di.json
name: double integrator (discrete time), position measured
system:
  time: discrete
  A: [[1, 1],
      [0, 1]]
  B: [[0.5],
      [1]]
constraints:
  state: {lower: [-5, -5], upper: [5, 5]}
  input: {lower: [-2], upper: [2]}
disturbance: {lower: [-0.01, -0.01], upper: [0.01, 0.01]}
feedback:
  lqr: {Q: [[1, 0], [0, 1]], R: [[1]]}
mpc:
  output:
    C: [[1, 0]]
    noise: {lower: [-0.01], upper: [0.01]}
  initial_error: {lower: [-0.05, -0.05], upper: [0.05, 0.05]}
  initial_state: [-3, 1]
  horizon: 6
names: {states: [position, velocity], inputs: [acceleration]}
