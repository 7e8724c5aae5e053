# Dissertation Sec. 5.5.2: the unstable 3-D system (from [236]) with W_D = [-0.04, 0.04]^3.
# 100 uniform training samples of X, U and W_D; the (5.6) box lies strictly inside W_D, so
# online samples violate it and the box updates of Sec. 5.4.4 fire (the dissertation: 38 in
# 1e5 steps). G_fixed: 70 directions on the unit half sphere (seed 1). ũ(t_k) uniform in U.
#   ./build/release/safeset filter examples/filter/unstable_3d.yaml --steps 100000 --out out/filter_3d.json
name: unstable 3-D system (Sec. 5.5.2)
system:
  time: discrete
  A: [[-0.5, 1.4, 0.4],
      [-0.9, 0.3, -1.5],
      [1.1, 1.0, -0.4]]
  B: [[0.1, -0.3],
      [-0.1, -0.7],
      [0.7, -1.0]]
  dt: 0.1
disturbance: {lower: [-0.04, -0.04, -0.04], upper: [0.04, 0.04, 0.04]}
constraints:
  state: {lower: [-1, -1, -1], upper: [1, 1, 1]}
  input: {lower: [-1, -1], upper: [1, 1]}
feedback: {K: [[-2.45, -1.29, -2.40], [-0.61, -0.03, -2.18]]}   # (5.11)
filter:
  training: {samples: 100}
  generators: half_sphere:70:1
  max_steps: 50
  erase_below: 0.05
  initial_state: [0, 0, 0]
  initial_input: [0, 0]
  desired: uniform
  steps: 1000
  # Our update (Alg. 3.1 + (3.20) + certificate) takes 5-8 ms warm-started (the first, cold
  # one 50-140 ms; the dissertation: 57 ms): charged as 2 sampling periods, deterministically,
  # so the runs are the same as with the cold solves (docs/numerics.md §11.6).
  update: {clock: fixed, periods: 2}
