# Template for `safeset identify` (docs/cli.md): the sections identification cannot know.
# 2-D mass-spring-damper of dissertation Sec. 5.5.1: X = [-1, 1] x [-0.4, 1], U = [-2.5, 2.5],
# K = [-4.12, -5.32]; the large safe set (3.20) with 20 generators on the upper half circle.
name: mass-spring-damper 2-D (identified)
constraints:
  state: {lower: [-1, -0.4], upper: [1, 1]}
  input: {lower: [-2.5], upper: [2.5]}
feedback: {K: [[-4.12, -5.32]]}
names: {states: [position, velocity], inputs: [force]}
synthesis:
  method: cop3.20
  steps: auto
  cost: sum
  generators: {rule: half_circle, count: 20}
