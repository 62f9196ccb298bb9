#include "track_messages.hpp"

#include <algorithm>
#include <cmath>

#include "msl/common/ros_time.hpp"

namespace msl::trajectory_estimator {

geometry::Pose3 from_msg(const geometry_msgs::msg::Quaternion& q, double x, double y, double z) {
  return geometry::Pose3(Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized(),
                         Eigen::Vector3d(x, y, z));
}

geometry_msgs::msg::Point point(double x, double y, double z) {
  geometry_msgs::msg::Point p;
  p.x(x);
  p.y(y);
  p.z(z);
  return p;
}

namespace {

std::uint8_t phase_code(TrackPhase phase) {
  switch (phase) {
    case TrackPhase::kTentative:
      return msl_msgs::msg::BallTrack_Constants::PHASE_TENTATIVE;
    case TrackPhase::kMl:
      return msl_msgs::msg::BallTrack_Constants::PHASE_ML;
    case TrackPhase::kEkf:
      return msl_msgs::msg::BallTrack_Constants::PHASE_EKF;
    case TrackPhase::kLost:
      break;
  }
  return msl_msgs::msg::BallTrack_Constants::PHASE_LOST;
}

}  // namespace

msl_msgs::msg::BallTrack to_msg(const TrackOutput& t) {
  msl_msgs::msg::BallTrack m;
  m.id(t.id);
  m.phase(phase_code(t.phase));
  m.motion(t.motion == TrackMotion::kRolling ? msl_msgs::msg::BallTrack_Constants::MOTION_ROLLING
                                             : msl_msgs::msg::BallTrack_Constants::MOTION_AERIAL);
  // Paper 3.5: the filter's state is the initial position and velocity at the fit's reference time.
  m.reference_time(runtime::to_ros_time(t.initial.stamp));
  for (int i = 0; i < 6; ++i) {
    m.initial_state()[i] = t.initial.state[i];
    for (int j = 0; j < 6; ++j) m.initial_covariance()[6 * i + j] = t.initial.covariance(i, j);
  }
  m.position(point(t.estimate.state[0], t.estimate.state[1], t.estimate.state[2]));
  m.velocity().x(t.estimate.state[3]);
  m.velocity().y(t.estimate.state[4]);
  m.velocity().z(t.estimate.state[5]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.position_covariance()[3 * i + j] = t.estimate.covariance(i, j);
  m.measurement_count(static_cast<std::uint32_t>(t.measurements));
  m.last_nis(t.nis);
  if (t.impact) {
    m.has_impact(true);
    m.impact_point(point(t.impact->point.x(), t.impact->point.y(), t.impact->state[2]));
    m.impact_time(runtime::to_ros_time(t.impact->stamp));
    for (int i = 0; i < 4; ++i) m.impact_covariance()[i] = t.impact->covariance(i / 2, i % 2);
  }
  if (t.goal_crossing) {
    m.has_goal_crossing(true);
    m.goal_crossing_y(t.goal_crossing->y_m);
    m.goal_crossing_z(t.goal_crossing->z_m);
    m.goal_crossing_time(runtime::to_ros_time(t.goal_crossing->stamp));
    for (int i = 0; i < 4; ++i) m.goal_crossing_covariance()[i] = t.goal_crossing->covariance(i / 2, i % 2);
  }
  m.has_apex(t.apex.has_value());
  m.apex_height(t.apex ? t.apex->point.z() : 0.0);
  m.confidence(t.confidence);
  m.drag_coefficient(t.drag_coefficient);
  m.drag_coefficient_sigma(t.drag_coefficient_sigma);
  return m;
}

void track_messages(const FrameOutput& out, const std::string& world_frame, const MotionModel& model,
                    const EstimatorParams& core, int marker_points, msl_msgs::msg::BallTrackArray* tracks,
                    visualization_msgs::msg::MarkerArray* markers) {
  tracks->tracks().clear();
  markers->markers().clear();
  tracks->header().stamp(runtime::to_ros_time(out.stamp));
  tracks->header().frame_id(world_frame);
  visualization_msgs::msg::Marker clear;
  clear.header(tracks->header());
  clear.action(visualization_msgs::msg::Marker_Constants::DELETEALL);
  markers->markers().push_back(clear);

  for (const TrackOutput& t : out.tracks) {
    tracks->tracks().push_back(to_msg(t));
    if (t.phase != TrackPhase::kMl && t.phase != TrackPhase::kEkf) continue;
    const double horizon_s =
        t.impact ? to_seconds(t.impact->stamp - out.stamp) : core.tracker.max_prediction_horizon_s / 3;
    visualization_msgs::msg::Marker line;
    line.header(tracks->header());
    line.ns("ball_trajectory");
    line.id(static_cast<std::int32_t>(t.id));
    line.type(visualization_msgs::msg::Marker_Constants::LINE_STRIP);
    line.pose().orientation().w(1.0);
    line.scale().x(0.03);
    line.color().r(1.0f);
    line.color().g(0.5f);
    line.color().a(1.0f);
    for (int i = 0; i < marker_points; ++i) {
      const double dt = horizon_s * i / (marker_points - 1);
      const Vector6d x = model.propagate(t.estimate.state, dt);
      line.points().push_back(point(x[0], x[1], x[2]));
    }
    markers->markers().push_back(line);
    if (t.impact) {
      visualization_msgs::msg::Marker sphere;
      sphere.header(tracks->header());
      sphere.ns("ball_impact");
      sphere.id(static_cast<std::int32_t>(t.id));
      sphere.type(visualization_msgs::msg::Marker_Constants::SPHERE);
      sphere.pose().position(point(t.impact->point.x(), t.impact->point.y(), core.physics.ball_radius_m));
      sphere.pose().orientation().w(1.0);
      // Diameter: the ball, grown to the 2-sigma impact ellipse.
      sphere.scale().x(std::max(0.22, 4 * std::sqrt(std::max(0.0, t.impact->covariance(0, 0)))));
      sphere.scale().y(std::max(0.22, 4 * std::sqrt(std::max(0.0, t.impact->covariance(1, 1)))));
      sphere.scale().z(0.22);
      sphere.color().r(1.0f);
      sphere.color().a(0.6f);
      markers->markers().push_back(sphere);
    }
  }
}

}  // namespace msl::trajectory_estimator
