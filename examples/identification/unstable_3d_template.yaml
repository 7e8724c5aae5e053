# Template for `safeset identify` (docs/cli.md): the sections identification cannot know.
# Unstable 3-D system of dissertation Sec. 5.5.2: X = [-1, 1]^3, U = [-1, 1]^2, K of (5.11);
# the large safe set (3.20) with 70 generators on the unit half sphere.
name: unstable 3-D system (identified)
constraints:
  state: {lower: [-1, -1, -1], upper: [1, 1, 1]}
  input: {lower: [-1, -1], upper: [1, 1]}
feedback: {K: [[-2.45, -1.29, -2.40], [-0.61, -0.03, -2.18]]}
synthesis:
  method: cop3.20
  steps: auto
  cost: sum
  generators: {rule: half_sphere, count: 70, seed: 1}
