#include "safeset/synthesis/invariant_baselines.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>

#include "safeset/core/error.hpp"
#include "safeset/reach/lqr.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/interval.hpp"

namespace safeset {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// W_D = Π_x W~ as a zero-centred zonotope: a centre c ≠ 0 becomes one more generator, which
/// encloses W_D (c + G λ = [G c] [λ; 1]), so an RPI set for the enclosure is RPI for W_D.
/// Line 7 of Alg. 2.1 scales about the origin, which needs the zero centre.
Matrix centredDisturbanceGenerators(const SampledModel& model) {
  const Zonotope w = model.W_D().withoutZeroGenerators();
  if (w.center().cwiseAbs().maxCoeff() == 0.0) return w.generators();
  Matrix g(w.dim(), w.numGenerators() + 1);
  g << w.generators(), w.center();
  return g;
}

/// Line 7: min{δ >= 0 : <0, M> ⊆ δ <0, G>}. For a square invertible G (a box or parallelotope
/// W_D) Γ = G^{-1} M is unique and δ = max_k (|Γ| 1)_k exactly; otherwise the (2.15) scaling s*
/// (sufficient: <0, M> ⊆ s* <0, G>).
class DisturbanceScaling {
 public:
  DisturbanceScaling(const Matrix& generators, const ContainmentOptions& options)
      : generators_(generators), options_(options) {
    if (generators.rows() == generators.cols()) {
      const Eigen::JacobiSVD<Matrix> svd(generators);
      const Vector& sigma = svd.singularValues();
      if (sigma.minCoeff() > 1e-10 * sigma.maxCoeff()) {
        inverse_ = Eigen::PartialPivLU<Matrix>(generators).inverse();
        square_ = true;
      }
    }
  }

  [[nodiscard]] double operator()(const Matrix& inner) const {
    if (square_) return (inverse_ * inner).cwiseAbs().rowwise().sum().maxCoeff();
    const Index n = generators_.rows();
    return containedIn(Zonotope(Vector::Zero(n), inner), Zonotope(Vector::Zero(n), generators_), options_).scaling;
  }

 private:
  Matrix generators_;
  ContainmentOptions options_;
  Matrix inverse_;
  bool square_ = false;
};

}  // namespace

SafeSetResult rpiOuterApproximation(const SafeSetProblem& problem, const RpiOuterOptions& options) {
  const Clock::time_point start = Clock::now();
  const SampledModel& model = problem.model;
  const Index nx = model.nx();
  require(problem.K.rows() == model.nu() && problem.K.cols() == nx,
          "alg2.1: K must be given as " + std::to_string(model.nu()) + "x" + std::to_string(nx) + ", got " +
              std::to_string(problem.K.rows()) + "x" + std::to_string(problem.K.cols()));
  requireFinite(problem.K, "alg2.1: K");
  require(std::isfinite(options.epsilon) && options.epsilon > 0.0, "alg2.1: epsilon must be finite and > 0");
  require(options.max_iterations >= 1, "alg2.1: max_iterations must be >= 1");
  const Matrix closed_loop = model.A_D + model.B_D * problem.K;
  const double rho = spectralRadius(closed_loop);
  require(rho < 1.0, "alg2.1: K is not stabilizing, spectral radius of A_D + B_D K is " + std::to_string(rho));
  const Matrix w = centredDisturbanceGenerators(model);
  require(w.cols() > 0 && Eigen::FullPivLU<Matrix>(w).rank() == nx,
          "alg2.1: W_D = Pi_x W~ must be full-dimensional (the origin in its interior) for line 7");
  const DisturbanceScaling scaling_of(w, options.certify.containment);

  // Lines 1-10. `power` = A^{i-1} W_D's generators, S^{(i+1)} = ⊕_{j<i} A^j W_D.
  int i = 0;
  double alpha = kInf;
  double beta = 0.0;
  Matrix power = w;
  Matrix sum(nx, 0);
  while (options.epsilon / (options.epsilon + beta) < alpha) {
    if (i >= options.max_iterations)
      throw Error(ErrorCode::NotCertified, "alg2.1: alpha = " + std::to_string(alpha) + " still above eps/(eps + beta) = " +
                                               std::to_string(options.epsilon / (options.epsilon + beta)) +
                                               " after max_iterations = " + std::to_string(options.max_iterations));
    ++i;
    Matrix grown(nx, sum.cols() + power.cols());
    grown << sum, power;  // line 8: S^{(i+1)} = S^{(i)} ⊕ A^{i-1} W_D
    sum = std::move(grown);
    power = closed_loop * power;  // A^i W_D
    alpha = scaling_of(power);    // line 7
    beta = sum.cwiseAbs().rowwise().sum().maxCoeff();  // line 9: S^{(i+1)} ⊆ β [-1, 1] (centre 0)
    if (i % 20 == 0) {
      std::ostringstream s;
      s << "alg2.1: i = " << i << ", alpha = " << alpha << ", beta = " << beta;
      reportProgress(options.progress, s.str());
    }
  }
  require(alpha < 1.0, "alg2.1: alpha >= 1");  // implied by the loop condition (eps/(eps+beta) <= 1)

  SafeSetResult result;
  result.method = "alg2.1";
  result.safe_set = Zonotope(Vector::Zero(nx), sum / (1.0 - alpha));  // line 11
  result.controller.kind = ControllerKind::StateFeedback;
  result.controller.K = problem.K;
  result.controller.after = AfterSequence::StateFeedback;
  result.disturbance_set = model.W_aug;
  result.return_step = 1;
  result.scaling = 1.0 / (1.0 - alpha);
  result.cost = 0.0;
  result.values["iterations"] = i;
  result.values["alpha"] = alpha;
  result.values["beta"] = beta;
  result.values["generators"] = static_cast<double>(sum.cols());
  result.timing.model_seconds = secondsSince(start);
  {
    std::ostringstream s;
    s << "alg2.1: converged after " << i << " iterations, alpha = " << alpha << ", " << sum.cols() << " generators";
    reportProgress(options.progress, s.str());
  }

  const Clock::time_point certify_start = Clock::now();
  result.certificate = certifySafeSet(problem, result, nullptr, options.certify);
  result.timing.certify_seconds = secondsSince(certify_start);
  result.timing.total_seconds = secondsSince(start);
  if (!result.certificate.holds)
    throw Error(ErrorCode::NotCertified, "alg2.1: the certificate of S_RPI failed: " + result.certificate.summary);
  return result;
}

}  // namespace safeset
