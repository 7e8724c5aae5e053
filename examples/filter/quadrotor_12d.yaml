# Dissertation Sec. 5.5.4: the 12-D quadrotor linearized around hover (the A, B, X, U of Sec.
# 4.5.2, examples/mpc/quadrotor.yaml) as a CT LTI true plant, sampled exactly over dt = 0.1 s
# with the input and the wind held (heldInputSampling); wind [w4 w5 w6] in [-0.05, 0.05]^3 on the
# velocities. 1000 uniform training samples of X, U and W (the dissertation: ode45 on the linear
# ODE; W sampling not stated there), the box LP (5.6), K = dlqr(Â_D, B̂_D, 10 I, I), ũ(t_k)
# uniform in U, and the scaled update (Fig. 5.8).
# G_fixed (the dissertation's 12x52 "from the sparsity of the system matrix" is not printed): I
# and, in the plane of every pair of states that A couples, (x1, x4), (x2, x5), (x3, x6),
# (x4, x8), (x5, x7), (x7, x10), (x8, x11), (x9, x12), the 4 off-axis directions of 6 on the
# half circle (30, 60, 120, 150 degrees): 12 + 8 x 4 = 44 directions.
#   ./build/release/safeset filter examples/filter/quadrotor_12d.yaml --steps 100000 --out out/filter_12d.json
# Measured (seed 1, shared 2-core machine; docs/numerics.md §11.6): the design (k_x0 = 50) took
# 1768 s and kept 13 of 44 directions; its Z_x*(t_0) does not contain x(t_0) = 0, so the run
# stops with exit 2 before the closed loop (the dissertation: 40 min, 20 updates of 1.01 s).
name: 12-D quadrotor (Sec. 5.5.4)
system:
  time: continuous
  A: [[0, 0, 0, 1, 0, 0, 0,     0,    0, 0, 0, 0],
      [0, 0, 0, 0, 1, 0, 0,     0,    0, 0, 0, 0],
      [0, 0, 0, 0, 0, 1, 0,     0,    0, 0, 0, 0],
      [0, 0, 0, 0, 0, 0, 0,    -9.81, 0, 0, 0, 0],
      [0, 0, 0, 0, 0, 0, 9.81,  0,    0, 0, 0, 0],
      [0, 0, 0, 0, 0, 0, 0,     0,    0, 0, 0, 0],
      [0, 0, 0, 0, 0, 0, 0,     0,    0, 1, 0, 0],
      [0, 0, 0, 0, 0, 0, 0,     0,    0, 0, 1, 0],
      [0, 0, 0, 0, 0, 0, 0,     0,    0, 0, 0, 1],
      [0, 0, 0, 0, 0, 0, 0,     0,    0, 0, 0, 0],
      [0, 0, 0, 0, 0, 0, 0,     0,    0, 0, 0, 0],
      [0, 0, 0, 0, 0, 0, 0,     0,    0, 0, 0, 0]]
  B: [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [1, 0, 0, 0],
      [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
  E: [[0, 0, 0], [0, 0, 0], [0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1],
      [0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0]]
  dt: 0.1
constraints:
  state:
    lower: [-3, -3, -3, -3, -3, -3, -0.7853981633974483, -0.7853981633974483, -3.141592653589793, -3, -3, -3]
    upper: [3, 3, 3, 3, 3, 3, 0.7853981633974483, 0.7853981633974483, 3.141592653589793, 3, 3, 3]
  input: {lower: [-9.81, -0.5, -0.5, -0.5], upper: [2.38, 0.5, 0.5, 0.5]}
disturbance: {lower: [-0.05, -0.05, -0.05], upper: [0.05, 0.05, 0.05]}   # wind on x4..x6
feedback:
  lqr:   # Q = 10 I, R = I (Sec. 5.5.4), DT LQR of the identified pair (CH4_CH5.md §5 item 5)
    Q: [[10, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0], [0, 10, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0], [0, 0, 10, 0, 0, 0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 10, 0, 0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 10, 0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 10, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 10, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0, 10, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0, 0, 10, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0, 0, 0, 10, 0, 0], [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 10, 0], [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 10]]
    R: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
filter:
  training: {samples: 1000}
  generators: pairs:6:1-4,2-5,3-6,4-8,5-7,7-10,8-11,9-12
  generator_scaling: state_box
  max_steps: 50
  erase_below: 0.05
  initial_state: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
  initial_input: [0, 0, 0, 0]
  desired: uniform
  steps: 1000
  update: {rule: scaled, clock: fixed, periods: 1}
names:
  states: [x, y, z, vx, vy, vz, roll, pitch, yaw, roll_rate, pitch_rate, yaw_rate]
  inputs: [thrust, roll_acc, pitch_acc, yaw_acc]
