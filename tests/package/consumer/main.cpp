// docs/cpp.md "API tour": a certified safe set of the CT double integrator (Section 3.6.1).
#include <iostream>

#include "safeset/reach/lqr.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/synthesis/scaled_state_feedback.hpp"
#include "safeset/synthesis/small_state_feedback.hpp"

int main() {
  using namespace safeset;
  LinearSystem plant{TimeDomain::Continuous, Matrix{{0, 1}, {0, 0}}, Matrix{{0}, {1}}, Matrix::Identity(2, 2), 0.1};
  const Zonotope W = Interval::symmetric(Vector::Constant(2, 0.1)).toZonotope();  // W = [-0.1, 0.1]^2
  SafeSetProblem problem{discretize(plant, W), Interval::symmetric(Vector::Ones(2)).toPolytope(),
                         Interval::symmetric(Vector::Ones(1)).toPolytope(), Matrix()};
  problem.K = dlqr(problem.model.A_D, problem.model.B_D, Matrix::Identity(2, 2), Matrix::Identity(1, 1));
  const SafeSetResult small = smallStateFeedback(problem);  // Alg. 3.1
  const SafeSetResult large = scaledStateFeedback(problem, small);        // Alg. 3.3
  std::cout << "safe set: " << large.safe_set.numGenerators() << " generators, scaling " << large.scaling.value_or(1.0)
            << ", certificate: " << large.certificate.summary << "\n";
  return large.certificate.holds ? 0 : 1;
}
