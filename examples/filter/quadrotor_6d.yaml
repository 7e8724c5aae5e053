# Dissertation Sec. 5.5.3: the nonlinear longitudinal quadrotor (5.13) (model of [143, 247]) as
# the true plant, integrated with the input held over dt = 0.1 s by dopri5 (Boost.Odeint,
# tolerances 1e-10; the dissertation: ode45). Coordinates shifted so that 0 ∈ X, U: x2 is the
# height minus 1.15 m, u1 the thrust minus the hover thrust g/n1 (so x(t_0) = [0, 1.15, 0, 0, 0,
# 0] and u(t_0) = [g/n1, 0] of the dissertation are 0 here). No disturbance: the residuals of the
# identified linear model are the nonlinearity. 100 uniform training samples of X and U, the box
# LP (5.6), K = dlqr(Â_D, B̂_D, 10 I, I), ũ(t_k) uniform in U, and the scaled update (Fig. 5.8).
# G_fixed (the dissertation's 6x48 of [143] is not printed): I and, in each plane of the coupled
# pairs (x1, x3), (x2, x4), (x5, x6), the 14 off-axis directions of 16 on the half circle: 48.
#   ./build/release/safeset filter examples/filter/quadrotor_6d.yaml --steps 100000 --out out/filter_6d.json
# Measured (seed 1, 1e5 steps, shared 2-core machine; docs/numerics.md §11.6): design 430 s
# (k_x0 = 48, 11 of 48 directions kept; the dissertation: 19 s); conformance did not hold: 53
# non-conformant samples, 53 scaled updates (none failed), update time mean 13.5 ms, max 38 ms
# (the dissertation: 145 +- 8 ms), 25 610 interventions, 0 constraint violations.
name: nonlinear 6-D longitudinal quadrotor (Sec. 5.5.3)
system:
  # The linearisation of (5.13) at (x, u) = (0, 0) (checked against filter.plant): the model the
  # identification approximates; the true plant is filter.plant.
  time: continuous
  A: [[0, 0, 1, 0, 0, 0],
      [0, 0, 0, 1, 0, 0],
      [0, 0, 0, 0, 9.81, 0],
      [0, 0, 0, 0, 0, 0],
      [0, 0, 0, 0, 0, 1],
      [0, 0, 0, 0, -70, -17]]
  B: [[0, 0], [0, 0], [0, 0], [0.6357142857142857, 0], [0, 0], [0, 55]]
  dt: 0.1
disturbance: {lower: [0, 0, 0, 0, 0, 0], upper: [0, 0, 0, 0, 0, 0]}
constraints:
  # X: [-1.7, 0.3, -0.8, -1, -pi/12, -pi/2] .. [1.7, 2.0, 0.8, 1, pi/12, pi/2] with x2 - 1.15
  state:
    lower: [-1.7, -0.85, -0.8, -1, -0.2617993877991494, -1.5707963267948966]
    upper: [1.7, 0.85, 0.8, 1, 0.2617993877991494, 1.5707963267948966]
  # U: [g/n1 - 1.5, -pi/12] .. [g/n1 + 1.5, pi/12] with u1 - g/n1
  input: {lower: [-1.5, -0.2617993877991494], upper: [1.5, 0.2617993877991494]}
feedback:
  lqr:   # Q = 10 I, R = I (Sec. 5.5.3), DT LQR of the identified pair (CH4_CH5.md §5 item 5)
    Q: [[10, 0, 0, 0, 0, 0], [0, 10, 0, 0, 0, 0], [0, 0, 10, 0, 0, 0],
        [0, 0, 0, 10, 0, 0], [0, 0, 0, 0, 10, 0], [0, 0, 0, 0, 0, 10]]
    R: [[1, 0], [0, 1]]
filter:
  plant: {kind: quadrotor_longitudinal_6d, g: 9.81, d0: 70, d1: 17, n0: 55, n1: 0.6357142857142857, tolerance: 1e-10}
  training: {samples: 100}
  generators: pairs:16:1-3,2-4,5-6
  generator_scaling: state_box
  max_steps: 50
  erase_below: 0.05
  initial_state: [0, 0, 0, 0, 0, 0]
  initial_input: [0, 0]
  desired: uniform
  steps: 1000
  update: {rule: scaled, clock: fixed, periods: 1}
names:
  states: [x, z, vx, vz, roll, roll_rate]
  inputs: [thrust, roll_input]
