# Chain of N = 2 mass-spring-damper systems (dissertation Section 3.6.4; docs/numerics.md §4.5), k = d = 3,
# unit masses. States are interleaved per mass, x = [p1, v1, p2, v2] (position, velocity), as in
# the dissertation: neighbouring masses are coupled by a spring k and a damper d, the chain is
# free at both ends (no wall), and each mass has its own force input u_i:
#   v1' = -k p1 - d v1 + k p2 + d v2 + u1 + w2
#   v2' =  k p1 + d v1 - k p2 - d v2 + u2 + w4
# (middle masses of longer chains have -2k, -2d on the diagonal). dt = 0.1 s,
# W = [-0.1, 0.1]^4 (E = I), X = [-1, 1]^4, U = [-10, 10]^2, K = dlqr(A_D, B_D, I, I).
name: chain of 2 mass-spring-damper systems
system:
  time: continuous
  A: [[ 0,  1,  0,  0],
      [-3, -3,  3,  3],
      [ 0,  0,  0,  1],
      [ 3,  3, -3, -3]]
  B: [[0, 0],
      [1, 0],
      [0, 0],
      [0, 1]]
  dt: 0.1
constraints:
  state: {lower: [-1, -1, -1, -1], upper: [1, 1, 1, 1]}
  input: {lower: [-10, -10], upper: [10, 10]}
disturbance: {lower: [-0.1, -0.1, -0.1, -0.1], upper: [0.1, 0.1, 0.1, 0.1]}
feedback:
  lqr:
    Q: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    R: [[1, 0], [0, 1]]
initial_set: {lower: [-0.1, -0.1, -0.1, -0.1], upper: [0.1, 0.1, 0.1, 0.1]}
names: {states: [p1, v1, p2, v2], inputs: [u1, u2]}
