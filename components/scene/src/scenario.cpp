#include "msl/scene/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "msl/robot_description/robot_description.hpp"

namespace msl::scene {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

// One YAML map: typed reads that remember which keys were used, so unknown keys can be reported.
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string source, std::string prefix)
      : node_(node), source_(std::move(source)), prefix_(std::move(prefix)) {
    if (!node_.IsMap()) fail_at(node_, prefix_.empty() ? "<root>" : prefix_, "expected a map");
  }

  [[noreturn]] void fail_at(const YAML::Node& n, const std::string& key, const std::string& reason) const {
    std::ostringstream s;
    s << source_ << ":" << (n.Mark().line + 1) << ": key '" << key << "': " << reason;
    throw ScenarioError(s.str());
  }
  std::string full(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }

  YAML::Node child(const std::string& key) {
    used_.insert(key);
    return node_[key];
  }

  void number(const std::string& key, double* out, double min = -1e300, double max = 1e300) {
    if (!has(key)) return;
    const YAML::Node n = child(key);
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail_at(n, full(key), "expected a number");
    }
    if (!std::isfinite(v) || v < min || v > max) {
      std::ostringstream s;
      s << "value " << v << " outside [" << min << ", " << max << "]";
      fail_at(n, full(key), s.str());
    }
    *out = v;
  }
  void angle_deg(const std::string& key, double* out_rad, double min_deg = -1e6, double max_deg = 1e6) {
    if (!has(key)) return;
    double deg = *out_rad / kDegToRad;
    number(key, &deg, min_deg, max_deg);
    *out_rad = deg * kDegToRad;
  }
  void integer(const std::string& key, int* out, int min, int max) {
    double v = *out;
    number(key, &v, min, max);
    if (v != std::floor(v)) fail_at(node_[key], full(key), "expected an integer");
    *out = static_cast<int>(v);
  }
  void text(const std::string& key, std::string* out) {
    if (!has(key)) return;
    const YAML::Node n = child(key);
    if (!n.IsScalar()) fail_at(n, full(key), "expected a string");
    *out = n.as<std::string>();
  }
  std::vector<double> numbers(const std::string& key, std::size_t size) {
    const YAML::Node n = child(key);
    if (!n.IsSequence() || (size && n.size() != size)) {
      fail_at(n, full(key), "expected a list of " + std::to_string(size) + " numbers");
    }
    std::vector<double> v;
    for (const auto& e : n) {
      try {
        v.push_back(e.as<double>());
      } catch (const YAML::Exception&) {
        fail_at(e, full(key), "expected a number in the list");
      }
      if (!std::isfinite(v.back())) fail_at(e, full(key), "non-finite number");
    }
    return v;
  }
  void vec3(const std::string& key, Eigen::Vector3d* out) {
    if (!has(key)) return;
    const auto v = numbers(key, 3);
    *out = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  void color(const std::string& key, ColorBgr* out) {
    if (!has(key)) return;
    const auto v = numbers(key, 3);
    for (int i = 0; i < 3; ++i) {
      if (v[i] < 0 || v[i] > 255) fail_at(node_[key], full(key), "colour components must be in [0, 255]");
      (*out)[i] = v[i];
    }
  }
  /// Throws for the first key that was never read.
  void finish() const {
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (!used_.count(key)) fail_at(kv.first, full(key), "unknown key");
    }
  }
  MapReader sub(const std::string& key) { return MapReader(child(key), source_, full(key)); }
  const std::string& source() const { return source_; }

 private:
  YAML::Node node_;
  std::string source_;
  std::string prefix_;
  std::set<std::string> used_;
};

void read_field(MapReader r, FieldSpec* f) {
  r.number("length_m", &f->length_m, 1, 100);
  r.number("width_m", &f->width_m, 1, 100);
  r.number("line_width_m", &f->line_width_m, 0.01, 1);
  r.number("runoff_m", &f->runoff_m, 0, 20);
  r.number("centre_circle_radius_m", &f->centre_circle_radius_m, 0, 20);
  r.number("penalty_depth_m", &f->penalty_depth_m, 0, 20);
  r.number("penalty_width_m", &f->penalty_width_m, 0, 50);
  r.number("goal_area_depth_m", &f->goal_area_depth_m, 0, 20);
  r.number("goal_area_width_m", &f->goal_area_width_m, 0, 50);
  r.number("goal_width_m", &f->goal_width_m, 0.1, 20);
  r.number("goal_height_m", &f->goal_height_m, 0.1, 5);
  r.number("goal_depth_m", &f->goal_depth_m, 0.05, 5);
  r.number("post_thickness_m", &f->post_thickness_m, 0.01, 1);
  r.number("audience_distance_m", &f->audience_distance_m, 0.5, 100);
  r.number("audience_height_m", &f->audience_height_m, 0.1, 50);
  r.number("audience_block_m", &f->audience_block_m, 0.05, 5);
  r.number("audience_ball_colour_fraction", &f->audience_ball_colour_fraction, 0, 1);
  r.color("grass_bgr", &f->grass_bgr);
  r.color("line_bgr", &f->line_bgr);
  r.color("surround_bgr", &f->surround_bgr);
  r.color("ceiling_bgr", &f->ceiling_bgr);
  r.finish();
}

void read_ball(MapReader r, BallSpec* b) {
  r.number("radius_m", &b->radius_m, 0.01, 1);
  r.color("color_bgr", &b->color_bgr);
  r.vec3("initial_position_m", &b->initial_position_m);
  r.finish();
}

Kick read_kick(MapReader r) {
  Kick k;
  r.number("time_s", &k.time_s, 0, 1e6);
  r.vec3("position_m", &k.position_m);
  const bool by_vector = r.has("velocity_mps");
  const bool by_angles = r.has("speed_mps") || r.has("elevation_deg") || r.has("azimuth_deg");
  if (by_vector == by_angles) {
    r.fail_at(YAML::Node(), r.full("velocity_mps"),
              "give either velocity_mps or speed_mps + elevation_deg + azimuth_deg");
  }
  if (by_vector) {
    r.vec3("velocity_mps", &k.velocity_mps);
  } else {
    double speed = 0, elevation = 0, azimuth = 0;
    r.number("speed_mps", &speed, 0, 60);
    r.angle_deg("elevation_deg", &elevation, -90, 90);
    r.angle_deg("azimuth_deg", &azimuth, -360, 360);
    k.velocity_mps = speed * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                             std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  }
  r.finish();
  return k;
}

// `kicks:` of a ball, sorted by time.
std::vector<Kick> read_kicks(MapReader* r) {
  const YAML::Node list = r->child("kicks");
  if (!list.IsSequence()) r->fail_at(list, r->full("kicks"), "expected a list");
  std::vector<Kick> kicks;
  for (std::size_t i = 0; i < list.size(); ++i)
    kicks.push_back(read_kick(MapReader(list[i], r->source(), r->full("kicks[" + std::to_string(i) + "]"))));
  std::stable_sort(kicks.begin(), kicks.end(),
                   [](const Kick& a, const Kick& b) { return a.time_s < b.time_s; });
  return kicks;
}

void read_physics(MapReader r, PhysicsSpec* p) {
  r.number("gravity_mps2", &p->gravity_mps2, 0, 30);
  r.number("drag_coefficient", &p->drag_coefficient, 0, 2);
  r.number("air_density_kgpm3", &p->air_density_kgpm3, 0, 5);
  r.number("ball_mass_kg", &p->ball_mass_kg, 0.01, 10);
  r.number("restitution", &p->restitution, 0, 1);
  r.number("bounce_friction", &p->bounce_friction, 0, 1);
  r.number("rolling_friction", &p->rolling_friction, 0, 1);
  r.number("min_bounce_speed_mps", &p->min_bounce_speed_mps, 0, 10);
  r.number("step_s", &p->step_s, 1e-5, 0.01);
  r.finish();
}

void read_robot(MapReader r, RobotMotionSpec* m) {
  if (r.has("initial_pose")) {
    MapReader p = r.sub("initial_pose");
    p.number("x_m", &m->initial_pose.x_m, -100, 100);
    p.number("y_m", &m->initial_pose.y_m, -100, 100);
    p.angle_deg("theta_deg", &m->initial_pose.theta_rad);
    p.finish();
  }
  r.number("wheel_radius_m", &m->wheel_radius_m, 0.005, 1);
  r.number("wheel_separation_m", &m->wheel_separation_m, 0.05, 2);
  r.number("ramp_s", &m->ramp_s, 0, 10);
  if (r.has("path")) {
    const YAML::Node list = r.child("path");
    if (!list.IsSequence()) r.fail_at(list, r.full("path"), "expected a list of segments");
    for (std::size_t i = 0; i < list.size(); ++i) {
      MapReader s(list[i], r.source(), r.full("path[" + std::to_string(i) + "]"));
      DriveSegment seg;
      s.number("duration_s", &seg.duration_s, 0, 1e5);
      s.number("v_mps", &seg.v_mps, -10, 10);
      s.angle_deg("omega_dps", &seg.omega_radps, -1080, 1080);
      s.finish();
      m->path.push_back(seg);
    }
  }
  if (r.has("kicker")) {
    const YAML::Node list = r.child("kicker");
    if (!list.IsSequence()) r.fail_at(list, r.full("kicker"), "expected a list of keyframes");
    for (std::size_t i = 0; i < list.size(); ++i) {
      MapReader s(list[i], r.source(), r.full("kicker[" + std::to_string(i) + "]"));
      KickerKeyframe k;
      s.number("time_s", &k.time_s, 0, 1e6);
      s.angle_deg("angle_deg", &k.angle_rad, -720, 720);
      s.finish();
      if (!m->kicker.empty() && k.time_s <= m->kicker.back().time_s) {
        r.fail_at(list[i], r.full("kicker[" + std::to_string(i) + "].time_s"),
                  "keyframe times must increase");
      }
      m->kicker.push_back(k);
    }
  }
  r.finish();
}

void read_camera(MapReader r, CameraSpec* c) {
  r.integer("width_px", &c->intrinsics.width_px, 16, 8192);
  r.integer("height_px", &c->intrinsics.height_px, 16, 8192);
  if (r.has("intrinsics")) {
    const auto v = r.numbers("intrinsics", 4);
    c->intrinsics.fx_px = v[0];
    c->intrinsics.fy_px = v[1];
    c->intrinsics.cx_px = v[2];
    c->intrinsics.cy_px = v[3];
    if (v[0] <= 0 || v[1] <= 0) r.fail_at(YAML::Node(), r.full("intrinsics"), "focal lengths must be > 0");
  }
  if (r.has("distortion")) {
    const YAML::Node n = r.child("distortion");
    if (!n.IsSequence() || (n.size() != 4 && n.size() != 5)) {
      r.fail_at(n, r.full("distortion"), "expected [k1, k2, p1, p2] or [k1, k2, p1, p2, k3]");
    }
    std::vector<double> v;
    for (const auto& e : n) v.push_back(e.as<double>());
    v.resize(5, 0.0);
    c->distortion = geometry::RadTanDistortion{v[0], v[1], v[2], v[3], v[4]};
  }
  r.vec3("position_in_kicker_m", &c->position_in_kicker_m);
  r.angle_deg("yaw_deg", &c->yaw_rad, -180, 180);
  r.angle_deg("pitch_deg", &c->pitch_rad, -90, 90);
  r.number("rate_hz", &c->rate_hz, 1, 1000);
  r.number("exposure_s", &c->exposure_s, 0, 0.1);
  r.integer("blur_samples", &c->blur_samples, 1, 64);
  r.number("noise_sigma", &c->noise_sigma, 0, 50);
  r.number("stamp_jitter_s", &c->stamp_jitter_s, 0, 0.01);
  r.number("drop_fraction", &c->drop_fraction, 0, 0.5);
  r.finish();
  if (c->exposure_s > 1.0 / c->rate_hz) {
    throw ScenarioError(r.source() + ": key 'camera.exposure_s': longer than the frame period");
  }
}

void read_imu(MapReader r, ImuSpec* s) {
  r.number("rate_hz", &s->rate_hz, 1, 10000);
  r.number("gyroscope_noise_density", &s->gyroscope_noise_density, 0, 1);
  r.number("gyroscope_random_walk", &s->gyroscope_random_walk, 0, 1);
  r.number("accelerometer_noise_density", &s->accelerometer_noise_density, 0, 10);
  r.number("accelerometer_random_walk", &s->accelerometer_random_walk, 0, 10);
  r.finish();
}

Distractor read_distractor(MapReader r) {
  Distractor d;
  r.text("name", &d.name);
  std::string shape = "sphere";
  if (r.has("shape")) {
    const YAML::Node n = r.child("shape");
    shape = n.as<std::string>();
    if (shape != "sphere" && shape != "box") r.fail_at(n, r.full("shape"), "expected sphere or box");
  }
  d.shape = shape == "box" ? Distractor::Shape::kBox : Distractor::Shape::kSphere;
  r.vec3("position_m", &d.position_m);
  r.number("radius_m", &d.radius_m, 0.005, 5);
  r.vec3("size_m", &d.size_m);
  r.color("color_bgr", &d.color_bgr);
  r.vec3("amplitude_m", &d.amplitude_m);
  r.number("frequency_hz", &d.frequency_hz, 0, 100);
  r.angle_deg("phase_deg", &d.phase_rad);
  r.finish();
  return d;
}

// The robot a scenario refers to: its hardware replaces the scenario's defaults, and the scenario may not
// repeat it (one description of a robot, shared with the production nodes).
void apply_robot_description(const robot_description::RobotDescription& d, Scenario* s) {
  s->robot.wheel_radius_m = d.wheels.radius_m;
  s->robot.wheel_separation_m = d.wheels.separation_m;
  s->imu.rate_hz = d.imu.rate_hz;
  s->imu.gyroscope_noise_density = d.imu.gyroscope_noise_density;
  s->imu.gyroscope_random_walk = d.imu.gyroscope_random_walk;
  s->imu.accelerometer_noise_density = d.imu.accelerometer_noise_density;
  s->imu.accelerometer_random_walk = d.imu.accelerometer_random_walk;
  auto& c = s->camera;
  c.intrinsics.width_px = d.camera.width_px;
  c.intrinsics.height_px = d.camera.height_px;
  c.intrinsics.fx_px = d.camera.intrinsics[0];
  c.intrinsics.fy_px = d.camera.intrinsics[1];
  c.intrinsics.cx_px = d.camera.intrinsics[2];
  c.intrinsics.cy_px = d.camera.intrinsics[3];
  const auto& k = d.camera.distortion;
  c.distortion = geometry::RadTanDistortion{k[0], k[1], k[2], k[3], k[4]};
  c.rate_hz = d.camera.rate_hz;
  c.mount = geometry::pose_from_row_major(d.camera.T_kicker_camera);
  s->ball.radius_m = d.ball.radius_m;
  s->physics.ball_mass_kg = d.ball.mass_kg;
}

// Keys that belong to the robot description once a scenario names one.
void forbid_robot_keys(const YAML::Node& root, const std::string& source, const std::string& robot) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> owned = {
      {"robot", {"wheel_radius_m", "wheel_separation_m"}},
      {"camera",
       {"width_px", "height_px", "rate_hz", "intrinsics", "distortion", "position_in_kicker_m", "yaw_deg",
        "pitch_deg"}},
      {"imu",
       {"rate_hz", "gyroscope_noise_density", "gyroscope_random_walk", "accelerometer_noise_density",
        "accelerometer_random_walk"}},
      {"ball", {"radius_m"}},
      {"physics", {"ball_mass_kg"}}};
  for (const auto& [section, keys] : owned) {
    const YAML::Node n = root[section];
    if (!n || !n.IsMap()) continue;
    for (const auto& key : keys)
      if (n[key])
        throw ScenarioError(source + ":" + std::to_string(n[key].Mark().line + 1) + ": key '" + section +
                            "." + key + "': given by the robot description " + robot + " (remove it here)");
  }
}

Scenario parse(const YAML::Node& root, const std::string& source) {
  Scenario s;
  MapReader r(root, source, "");
  r.text("name", &s.name);
  if (r.has("robot_description")) {
    std::string file;
    r.text("robot_description", &file);
    const std::filesystem::path path = std::filesystem::path(file).is_absolute()
                                           ? std::filesystem::path(file)
                                           : std::filesystem::path(source).parent_path() / file;
    try {
      apply_robot_description(robot_description::load_robot_description(path.lexically_normal().string()),
                              &s);
    } catch (const robot_description::DescriptionError& e) {
      throw ScenarioError(source + ": key 'robot_description': " + e.what());
    }
    forbid_robot_keys(root, source, path.lexically_normal().string());
  }
  if (r.has("seed")) {
    double seed = 1;
    r.number("seed", &seed, 0, 4e9);
    s.seed = static_cast<std::uint64_t>(seed);
  }
  r.number("duration_s", &s.duration_s, 0.01, 3600);
  if (r.has("field")) read_field(r.sub("field"), &s.field);
  if (r.has("ball")) read_ball(r.sub("ball"), &s.ball);
  if (r.has("physics")) read_physics(r.sub("physics"), &s.physics);
  if (r.has("robot")) read_robot(r.sub("robot"), &s.robot);
  if (r.has("camera")) read_camera(r.sub("camera"), &s.camera);
  if (r.has("imu")) read_imu(r.sub("imu"), &s.imu);
  if (r.has("kicks")) s.kicks = read_kicks(&r);
  if (r.has("other_balls")) {
    const YAML::Node list = r.child("other_balls");
    if (!list.IsSequence()) r.fail_at(list, "other_balls", "expected a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      MapReader b(list[i], source, "other_balls[" + std::to_string(i) + "]");
      OtherBall other;
      other.ball = s.ball;  // radius and colour of the first ball unless given
      if (b.has("kicks")) other.kicks = read_kicks(&b);
      if (b.has("radius_m"))
        b.fail_at(b.child("radius_m"), b.full("radius_m"),
                  "every ball has the radius of `ball` (the physics)");
      read_ball(b, &other.ball);
      s.other_balls.push_back(std::move(other));
    }
  }
  if (r.has("distractors")) {
    const YAML::Node list = r.child("distractors");
    if (!list.IsSequence()) r.fail_at(list, "distractors", "expected a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      s.distractors.push_back(
          read_distractor(MapReader(list[i], source, "distractors[" + std::to_string(i) + "]")));
    }
  }
  r.finish();
  return s;
}

}  // namespace

Eigen::Vector3d Distractor::centre_at(double t_s) const {
  if (!moving()) return position_m;
  return position_m + amplitude_m * std::sin(2.0 * M_PI * frequency_hz * t_s + phase_rad);
}

geometry::Pose3 Scenario::kicker_camera_pose() const {
  if (camera.mount) return *camera.mount;
  return geometry::Pose3(geometry::optical_rotation(camera.yaw_rad, camera.pitch_rad),
                         camera.position_in_kicker_m);
}

int Scenario::frame_count() const { return static_cast<int>(std::floor(duration_s * camera.rate_hz + 1e-9)); }

Scenario load_scenario_string(const std::string& yaml, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  if (root.IsNull()) return Scenario{};
  return parse(root, source);
}

namespace {

// overlay's keys over base's, maps merged recursively.
YAML::Node merged(const YAML::Node& base, const YAML::Node& overlay) {
  if (!base.IsMap() || !overlay.IsMap()) return YAML::Clone(overlay);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : overlay) {
    const std::string key = kv.first.as<std::string>();
    out[key] = out[key] ? merged(out[key], kv.second) : YAML::Clone(kv.second);
  }
  return out;
}

// The file's YAML with what it extends merged in (depth: a chain longer than a few files is a loop).
YAML::Node load_with_extends(const std::string& path, int depth) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path + ":0: cannot open the scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(ss.str());
  } catch (const YAML::Exception& e) {
    throw ScenarioError(path + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  if (!root.IsMap() || !root["extends"]) return root;
  const YAML::Node ext = root["extends"];
  const std::string where = path + ":" + std::to_string(ext.Mark().line + 1) + ": key 'extends': ";
  if (!ext.IsScalar()) throw ScenarioError(where + "expected a file name");
  if (depth >= 8) throw ScenarioError(where + "more than 8 files extend each other (a loop?)");
  const std::filesystem::path file(ext.as<std::string>());
  const std::string base_path = (file.is_absolute() ? file : std::filesystem::path(path).parent_path() / file)
                                    .lexically_normal()
                                    .string();
  YAML::Node base;
  try {
    base = load_with_extends(base_path, depth + 1);
  } catch (const ScenarioError& e) {
    throw ScenarioError(where + e.what());
  }
  root.remove("extends");
  return merged(base, root);
}

}  // namespace

Scenario load_scenario(const std::string& path) {
  const YAML::Node root = load_with_extends(path, 0);
  if (root.IsNull()) return Scenario{};
  return parse(root, path);
}

}  // namespace msl::scene
