# Continuous-time double integrator (dissertation Section 3.6.1; docs/numerics.md §4.3):
#   x' = A x + B u + w,  u = K x(t_k) held over each sampling period dt = 0.1 s,
#   K = dlqr(A_D, B_D, Q = I, R = 1) of the sampled pair.
# Quick start:
#   ./build/release/safeset reach examples/double_integrator_ct.yaml --steps 20 --out out/reach.json
name: double integrator (continuous time)
system:
  time: continuous
  A: [[0, 1],
      [0, 0]]
  B: [[0],
      [1]]
  dt: 0.1            # sampling period [s]; E defaults to the identity
constraints:
  state: {lower: [-1, -1], upper: [1, 1]}    # X = [-1, 1]^2
  input: {lower: [-1], upper: [1]}           # U = [-1, 1]
disturbance: {lower: [-0.1, -0.1], upper: [0.1, 0.1]}   # W = [-0.1, 0.1]^2
feedback:
  lqr: {Q: [[1, 0], [0, 1]], R: [[1]]}
initial_set: {lower: [-0.2, -0.2], upper: [0.2, 0.2]}
names: {states: [position, velocity], inputs: [acceleration]}
