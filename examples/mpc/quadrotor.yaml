# Quadrotor linearized around hover (dissertation Sec. 4.5.2; the model of CORA's
# models/Cora/quadrotor.m after Kaynama & Tomlin, ARCH14-15; CH4_CH5.md §2.3), robust
# output-feedback dual-mode MPC of Chapter 4 with dt = 0.15 s and N = 20:
#   ./build/release/safeset mpc examples/mpc/quadrotor.yaml --runs 100 --out out/mpc_quadrotor.json
# States: positions x1..x3, velocities x4..x6, angles x7..x9, angular velocities x10..x12;
# inputs: normalized thrust u1, angular accelerations u2..u4; wind on the velocities.
name: quadrotor (Sec. 4.5.2)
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
  dt: 0.15
constraints:
  state:
    lower: [-3, -3, -3, -3, -3, -3, -0.7853981633974483, -0.7853981633974483, -3.141592653589793, -3, -3, -3]
    upper: [3, 3, 3, 3, 3, 3, 0.7853981633974483, 0.7853981633974483, 3.141592653589793, 3, 3, 3]
  input: {lower: [-9.81, -0.5, -0.5, -0.5], upper: [2.38, 0.5, 0.5, 0.5]}
disturbance: {lower: [-0.01, -0.01, -0.01], upper: [0.01, 0.01, 0.01]}   # wind on x4..x6
feedback:
  # K = dlqr(A_D, B_D, I, 100 I) of the sampled pair (the dissertation: LQR with Q = I, R = 100 I)
  lqr:
    Q: [[1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
        [0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0],
        [0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0],
        [0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0],
        [0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0],
        [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0], [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1]]
    R: [[100, 0, 0, 0], [0, 100, 0, 0], [0, 0, 100, 0], [0, 0, 0, 100]]
mpc:
  output:
    C: [[1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
        [0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0],
        [0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0],
        [0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0],
        [0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0],
        [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0], [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1]]
    noise:
      lower: [-0.003, -0.003, -0.003, -0.003, -0.003, -0.003, -0.003, -0.003, -0.003, -0.003, -0.003, -0.003]
      upper: [0.003, 0.003, 0.003, 0.003, 0.003, 0.003, 0.003, 0.003, 0.003, 0.003, 0.003, 0.003]
  initial_error:
    lower: [-0.03, -0.03, -0.03, -0.03, -0.03, -0.03, -0.03, -0.03, -0.03, -0.03, -0.03, -0.03]
    upper: [0.03, 0.03, 0.03, 0.03, 0.03, 0.03, 0.03, 0.03, 0.03, 0.03, 0.03, 0.03]
  # Half the dissertation's x(t_0) = [2, -2, 2, -1, 1, -2, 0, 0, 1, 0.2, 0.2, -1]: from that one
  # no plan of N = 20 steps reaches our terminal set (exit 3; its radius is 0.34 in v_z and 0.13
  # in the yaw rate, where x(t_0) has -2 and -1; the dissertation's K, L and Z* are not given).
  initial_state: [1, -1, 1, -0.5, 0.5, -1, 0, 0, 0.5, 0.1, 0.1, -0.5]
  horizon: 20
  alpha: 0.001
  cost: {state: 1, input: 10, terminal: 1}
  terminal: {small_epsilon: 0.1, scaled_epsilon: 0.1}   # Sec. 4.5.2
  error_sets: {epsilon: 0.01}
  max_generators: 60      # the uncontrollable tubes reduced to 5 n_x generators per step (sound)
  deadline_ms: 150        # = dt
names:
  states: [x, y, z, vx, vy, vz, roll, pitch, yaw, roll_rate, pitch_rate, yaw_rate]
  inputs: [thrust, roll_acc, pitch_acc, yaw_acc]
