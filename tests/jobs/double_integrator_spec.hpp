#pragma once
/// The CT double integrator of Section 3.6.1 as spec text without a synthesis section (the job
/// tests append the section they test).
namespace safeset::test {

inline constexpr const char* kDoubleIntegratorSpec =
    "system: {time: continuous, A: [[0, 1], [0, 0]], B: [[0], [1]], dt: 0.1}\n"
    "constraints: {state: {lower: [-1, -1], upper: [1, 1]}, input: {lower: [-1], upper: [1]}}\n"
    "disturbance: {lower: [-0.1, -0.1], upper: [0.1, 0.1]}\n"
    "feedback: {lqr: {Q: [[1, 0], [0, 1]], R: [[1]]}}\n";

}  // namespace safeset::test
