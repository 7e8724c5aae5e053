# Dissertation Sec. 5.5.1: the 2-D mass-spring-damper (from [130]) without disturbance.
# The true plant below is only used to make the 600 uniform training samples of X and U and to
# run the closed loop; the filter sees the model identified by (5.6) (exact up to rounding, so
# no updates are expected). G_fixed: 20 directions on the upper half circle; the k_x0 search
# runs to 50 and erases s* < 0.05. x(t_0) = [-0.7, 1] of the dissertation lies 3e-6 outside our
# Z_x*(t_0) (docs/numerics.md §11.5), so the run starts at x_2 = 1 - 1e-5.
#   ./build/release/safeset filter examples/filter/msd_2d.yaml --out out/filter_msd.json --plot out/filter_msd.svg
name: mass-spring-damper 2-D (Sec. 5.5.1)
system:
  time: discrete
  A: [[1.0, 0.1],
      [-0.3, 0.8]]
  B: [[0.0],
      [0.1]]
  dt: 0.1
disturbance: {center: [0, 0], generators: []}   # W_D = {0}
constraints:
  state: {lower: [-1, -0.4], upper: [1, 1]}
  input: {lower: [-2.5], upper: [2.5]}
feedback: {K: [[-4.12, -5.32]]}
names: {states: [position, velocity], inputs: [force]}
filter:
  training: {samples: 600}
  generators: half_circle:20
  max_steps: 50
  erase_below: 0.05
  initial_state: [-0.7, 0.99999]
  initial_input: [-0.2]
  desired:                           # 2 sin(0.01 pi k) + 0.5 sin(0.12 pi k)
    sines: [{amplitude: [2.0], frequency: 0.01}, {amplitude: [0.5], frequency: 0.12}]
  steps: 201                         # k in [0, 200]
