# Discrete-time double integrator (dissertation Section 3.6.2; docs/numerics.md §4.3):
#   x_{k+1} = A x_k + B u_k + E w_k,  w_k in W = [-0.1, 0.1] (one disturbance, entering both
#   states through E = [1; 1]),  u_k = K x_k with K = dlqr(A, B, Q = I, R = 1).
# Constraints of a DT model hold at the sampling times only.
name: double integrator (discrete time)
system:
  time: discrete
  A: [[1, 1],
      [0, 1]]
  B: [[0],
      [1]]
  E: [[1],
      [1]]
  dt: 1              # step length, used for time axes only
constraints:
  state: {lower: [-1, -1], upper: [1, 1]}    # X = [-1, 1]^2
  input: {lower: [-1], upper: [1]}           # U = [-1, 1]
disturbance: {lower: [-0.1], upper: [0.1]}   # W = [-0.1, 0.1] (n_w = 1)
feedback:
  lqr: {Q: [[1, 0], [0, 1]], R: [[1]]}
initial_set: {lower: [-0.2, -0.2], upper: [0.2, 0.2]}
names: {states: [position, velocity], inputs: [acceleration], disturbances: [w]}
