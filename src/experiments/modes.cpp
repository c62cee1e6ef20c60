#include "gearilc/experiments/modes.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

#include "gearilc/experiments/trial.hpp"

namespace gearilc {

namespace {
constexpr double kPi = 3.141592653589793;
}

ModesResult ComputeModes(const LinearDrivetrain& lin) {
  const auto n = static_cast<Eigen::Index>(lin.mass.size());
  Eigen::MatrixXd K(n, n), C(n, n), M = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    M(i, i) = lin.mass[static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j < n; ++j) {
      K(i, j) = lin.K[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
      C(i, j) = lin.C[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
    }
  }
  // K phi = w^2 M phi, M diagonal positive: symmetric-definite
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(K, M);
  ModesResult r;
  r.dof_names = lin.dof_names;
  const double k_scale = K.cwiseAbs().maxCoeff() / M.diagonal().maxCoeff();
  for (Eigen::Index m = 0; m < n; ++m) {
    NaturalMode nm;
    const double w2 = eig.eigenvalues()(m);
    // a rigid-body mode's eigenvalue is round-off of the stiffness scale
    const double w = w2 > 1e-12 * k_scale ? std::sqrt(w2) : 0.0;
    nm.frequency_Hz = w / (2.0 * kPi);
    Eigen::VectorXd phi = eig.eigenvectors().col(m);
    Eigen::Index big = 0;
    phi.cwiseAbs().maxCoeff(&big);
    phi /= phi(big);
    nm.shape.assign(phi.data(), phi.data() + n);
    const double modal_m = phi.dot(M * phi);
    nm.damping_ratio = w > 0.0 ? phi.dot(C * phi) / (2.0 * w * modal_m) : 0.0;
    double total = 0.0;
    std::vector<double> u;
    for (const auto& e : lin.elements) {
      double d = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) d += e.row[static_cast<std::size_t>(j)] * phi(j);
      u.push_back(0.5 * e.k * d * d);
      total += u.back();
    }
    for (std::size_t i = 0; i < lin.elements.size(); ++i)
      nm.strain_energy.push_back({lin.elements[i].name, w > 0.0 && total > 0.0 ? u[i] / total : 0.0});
    r.modes.push_back(std::move(nm));
  }
  return r;
}

void ClassifyPlanetaryModes(const DrivetrainParams& p, const LinearDrivetrain& lin, ModesResult* r) {
  const std::vector<int> carrier = p.CarrierOf();
  std::vector<char> planet(p.bodies.size(), 0);
  for (std::size_t b = 0; b < planet.size(); ++b) planet[b] = carrier[b] >= 0;
  // each coordinate's owner and axis, from its name ("sun.theta", "sun.x")
  std::vector<int> owner;
  std::vector<char> rotation;
  for (const auto& name : lin.dof_names) {
    const auto dot = name.rfind('.');
    owner.push_back(p.BodyIndex(name.substr(0, dot)));
    rotation.push_back(name.substr(dot + 1) == "theta");
  }
  for (auto& m : r->modes) {
    double rot = 0.0, trans = 0.0, total = 0.0;
    for (std::size_t i = 0; i < m.shape.size(); ++i) {
      const double e = lin.mass[i] * m.shape[i] * m.shape[i];
      total += e;
      if (owner[i] < 0 || planet[static_cast<std::size_t>(owner[i])]) continue;
      (rotation[i] ? rot : trans) += e;
    }
    const double tol = 1e-8 * total;
    m.kind = rot <= tol && trans <= tol ? "planet" : trans <= tol ? "rotational" : rot <= tol ? "translational" : "mixed";
  }
  for (auto& m : r->modes) {
    m.multiplicity = 0;
    for (const auto& o : r->modes)
      if (std::fabs(o.frequency_Hz - m.frequency_Hz) <= 1e-6 * std::max(m.frequency_Hz, 1e-9)) ++m.multiplicity;
  }
}

ModesResult RunModes(const TrialProblem& problem) {
  RequireValid(problem);
  const DrivetrainParams p = DrivetrainOf(problem);
  const Drivetrain d(p, problem.task);
  ModesResult r = ComputeModes(d.linear());
  if (p.Planetary()) ClassifyPlanetaryModes(p, d.linear(), &r);
  // each mesh's rolling speed (relative to the planet's carrier for a planet's meshes)
  for (std::size_t m = 0; m < p.meshes.size(); ++m)
    r.meshes.push_back({p.meshes[m].name, p.meshes[m].params.teeth_pinion *
                                              std::fabs(d.MeshPhaseRatio(static_cast<int>(m))) / 60.0});
  double lo = 1e300, hi = 0.0;
  const double T = problem.task.horizon_s;
  for (int k = 0; k <= 2000; ++k) {
    const double w = std::fabs(problem.task.SpeedAt(T * k / 2000.0)) * 60.0 / (2.0 * kPi);
    lo = std::min(lo, w);
    hi = std::max(hi, w);
  }
  r.task_min_rpm = lo;
  r.task_max_rpm = hi;
  return r;
}

}  // namespace gearilc
