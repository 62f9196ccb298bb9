#include "msl/evaluation/landing_crlb.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "msl/trajectory_estimator/measurement.hpp"
#include "msl/trajectory_estimator/motion_model.hpp"

namespace msl::evaluation {

namespace te = msl::trajectory_estimator;

namespace {

// First floor contact (x, y) of the flight state x = [p; v; cd], or none.
std::optional<Eigen::Vector2d> landing_of(const te::MotionModel& model, const te::Vector7d& x) {
  const te::MotionModel m =
      model.type() == te::MotionModelType::kDrag ? model.with_drag_coefficient(x[6]) : model;
  const te::Vector6d s = x.head<6>();
  const auto t = m.time_to_floor(s, 10.0);
  if (!t) return std::nullopt;
  return m.propagate(s, *t).head<2>();
}

}  // namespace

std::optional<LandingCrlb> landing_crlb(const std::vector<CrlbFrame>& frames,
                                        const te::Vector6d& state_at_first,
                                        const geometry::PinholeCamera& camera,
                                        const te::EstimatorParams& params, double centre_sigma_px,
                                        double radius_sigma_px,
                                        const std::vector<Eigen::Matrix3d>& robot_pose_covariance) {
  if (frames.size() < 3) return std::nullopt;
  const te::MotionModel model(params.motion_model, params.physics);
  const bool with_cd = model.estimates_drag();
  const int np = with_cd ? 7 : 6;
  // Pose errors: 3 unknowns per robot that has them, after the state's.
  std::vector<int> bias_column(robot_pose_covariance.size(), -1);
  int n_all = np;
  for (std::size_t r = 0; r < robot_pose_covariance.size(); ++r) {
    if (te::PoseBias{static_cast<int>(r), robot_pose_covariance[r]}.active()) {
      bias_column[r] = n_all;
      n_all += 3;
    }
  }
  te::Vector7d x0;
  x0 << state_at_first,
      (params.motion_model == te::MotionModelType::kDrag ? params.physics.drag_coefficient : 0.0);
  const TimeNs t0 = frames.front().stamp;
  Eigen::MatrixXd information = Eigen::MatrixXd::Zero(n_all, n_all);
  // Cd unknown: what the estimator knows of it beforehand is its prior; so are the pose errors.
  if (with_cd)
    information(6, 6) = 1.0 / (params.physics.drag_coefficient_sigma * params.physics.drag_coefficient_sigma);
  for (std::size_t r = 0; r < bias_column.size(); ++r) {
    if (bias_column[r] >= 0)
      information.block<3, 3>(bias_column[r], bias_column[r]) = robot_pose_covariance[r].inverse();
  }
  LandingCrlb out;
  for (const CrlbFrame& f : frames) {
    te::BallCandidate c;
    c.u_px = f.u_px;
    c.v_px = f.v_px;
    c.radius_px = f.radius_px;
    c.sigma_center_px = centre_sigma_px;
    c.sigma_radius_px = radius_sigma_px;
    const te::MeasurementResult r =
        te::make_measurement(c, f.stamp, f.camera ? *f.camera : camera, f.camera_pose, params.measurement,
                             params.physics.ball_radius_m);
    if (!r.measurement) continue;
    Eigen::Matrix<double, 6, 7> phi;
    const te::Vector6d x = model.propagate_flight(x0, to_seconds(f.stamp - t0), &phi);
    // The bound is about the true trajectory: linearise at the true position, not at the noisy measurement.
    const Eigen::Matrix<double, 3, 7> h =
        te::measurement_jacobian(x.head<3>(), r.measurement->camera_position) * phi.topRows<3>();
    Eigen::MatrixXd hn = Eigen::MatrixXd::Zero(3, n_all);
    hn.leftCols(np) = h.leftCols(np);
    const std::size_t robot = static_cast<std::size_t>(std::max(0, f.robot));
    if (robot < bias_column.size() && bias_column[robot] >= 0)
      hn.middleCols<3>(bias_column[robot]) =
          te::pose_bias_jacobian(x.head<3>(), r.measurement->camera_position);
    information += hn.transpose() * r.measurement->covariance.ldlt().solve(hn);
    ++out.measurements;
  }
  if (out.measurements < 3) return std::nullopt;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(information);
  if (eig.info() != Eigen::Success || !(eig.eigenvalues().minCoeff() > 1e-12 * eig.eigenvalues().maxCoeff()))
    return std::nullopt;
  const Eigen::MatrixXd cov = information.inverse().topLeftCorner(np, np);
  out.state_covariance = cov.topLeftCorner<6, 6>();
  out.drag_coefficient_sigma = with_cd ? std::sqrt(cov(6, 6)) : 0.0;
  const auto landing = landing_of(model, x0);
  if (!landing) return std::nullopt;
  // d(landing)/d(state, cd) by central differences through the motion model.
  Eigen::MatrixXd jac(2, np);
  for (int i = 0; i < np; ++i) {
    const double step = 1e-5 * std::max(1.0, std::abs(x0[i]));
    te::Vector7d xp = x0, xm = x0;
    xp[i] += step;
    xm[i] -= step;
    const auto lp = landing_of(model, xp), lm = landing_of(model, xm);
    if (!lp || !lm) return std::nullopt;
    jac.col(i) = (*lp - *lm) / (2.0 * step);
  }
  out.landing = *landing;
  out.landing_covariance = jac * cov * jac.transpose();
  out.landing_sigma_m = std::sqrt(out.landing_covariance.trace());
  return out;
}

}  // namespace msl::evaluation
