#include "exporter.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
#include <msl_msgs/msg/BallState.h>
#include <msl_msgs/msg/BallTrackArray.h>
#include <nav_msgs/msg/Odometry.h>
#include <sensor_msgs/msg/CameraInfo.h>
#include <sensor_msgs/msg/Image.h>
#include <sensor_msgs/msg/Imu.h>
#include <sensor_msgs/msg/JointState.h>
#include <tf2_msgs/msg/TFMessage.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>

#include "msl/common/params.hpp"
#include "msl/dataset/dataset.hpp"
#include "msl/dataset/team.hpp"
#include "msl/dataset/track_csv.hpp"
#include "msl/robot_description/robot_description.hpp"
#include "nav_fuser_params.hpp"

namespace msl::recorder {

namespace {

template <class T>
bool decode(const mcap::MessageView& m, T* out) {
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(const_cast<std::uint8_t*>(m.data)), m.size);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    cdr.read_encapsulation();
    out->deserialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
  return true;
}

std::int64_t ns(const builtin_interfaces::msg::Time& t) {
  return static_cast<std::int64_t>(t.sec()) * 1'000'000'000 + t.nanosec();
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

std::unique_ptr<std::ofstream> open_out(const std::filesystem::path& path, const std::string& header) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  auto out = std::make_unique<std::ofstream>(path);
  if (!*out) throw std::runtime_error("cannot write " + path.string());
  *out << header;
  return out;
}

}  // namespace

namespace {

// Median interval of increasing stamps as a rate [Hz]; 0 with fewer than two stamps.
double rate_from_stamps(std::vector<std::int64_t> stamps) {
  std::sort(stamps.begin(), stamps.end());
  std::vector<std::int64_t> d;
  for (std::size_t i = 1; i < stamps.size(); ++i)
    if (stamps[i] > stamps[i - 1]) d.push_back(stamps[i] - stamps[i - 1]);
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return 1e9 / static_cast<double>(d[d.size() / 2]);
}

// Rates as written: whole numbers when within 0.1 % of one (30 fps stamps are 33333333/33333334 ns apart).
std::string rate_text(double hz) {
  const double r = std::round(hz);
  return std::fabs(hz - r) <= 1e-3 * r ? num(r) : num(hz);
}

// Row-major 4x4 of a ROS transform (parent <- child).
std::array<double, 16> matrix_of(const geometry_msgs::msg::Transform& t) {
  const double w = t.rotation().w(), x = t.rotation().x(), y = t.rotation().y(), z = t.rotation().z();
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  const double qw = w / n, qx = x / n, qy = y / n, qz = z / n;
  return {1 - 2 * (qy * qy + qz * qz),
          2 * (qx * qy - qz * qw),
          2 * (qx * qz + qy * qw),
          t.translation().x(),
          2 * (qx * qy + qz * qw),
          1 - 2 * (qx * qx + qz * qz),
          2 * (qy * qz - qx * qw),
          t.translation().y(),
          2 * (qx * qz - qy * qw),
          2 * (qy * qz + qx * qw),
          1 - 2 * (qx * qx + qy * qy),
          t.translation().z(),
          0,
          0,
          0,
          1};
}

double yaw_of(const geometry_msgs::msg::Quaternion& q) {
  return std::atan2(2 * (q.w() * q.z() + q.x() * q.y()), 1 - 2 * (q.y() * q.y() + q.z() * q.z()));
}

// Removes the staging folder unless the export completed.
struct Staging {
  std::filesystem::path path;
  bool keep = false;
  ~Staging() {
    if (keep || path.empty()) return;
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

}  // namespace

ExportResult export_recording(McapReader& reader, const ExportOptions& o) {
  namespace fs = std::filesystem;
  ExportResult result;
  // The dataset is written under DIR.partial and renamed at the end: DIR only ever holds a finished export.
  const fs::path final_dir(o.dataset_dir);
  Staging staging;
  if (!o.dataset_dir.empty()) {
    std::error_code ec;
    if (fs::exists(final_dir, ec) && !(fs::is_directory(final_dir, ec) && fs::is_empty(final_dir, ec)))
      throw std::runtime_error(o.dataset_dir + " exists and is not an empty folder (not overwritten)");
    staging.path = fs::path(final_dir.lexically_normal().string() + ".partial");
    fs::remove_all(staging.path, ec);
  }
  // Outputs by topic.
  std::map<std::string, std::unique_ptr<std::ofstream>> track_out;
  std::map<std::string, std::string> track_name;
  for (const auto& [topic, path] : o.csv) {
    track_out[topic] = open_out(path, std::string(dataset::kTrackCsvHeader) + "\n");
    track_name[topic] = std::filesystem::path(path).filename().string();
    result.rows[track_name[topic]] = 0;
  }
  std::unique_ptr<std::ofstream> cam, imu, joints, robot_truth;
  std::map<int, std::unique_ptr<std::ofstream>> ball_truth;  // by ball_id: ball0, ball1, ...
  const fs::path dir = staging.path;
  if (!o.dataset_dir.empty()) {
    std::filesystem::create_directories(dir / "cam0" / "data");
    cam = open_out(dir / dataset::kImages, std::string(dataset::kImagesHeader) + "\n");
    imu = open_out(dir / dataset::kImu, std::string(dataset::kImuHeader) + "\n");
    joints = open_out(dir / dataset::kJoints, dataset::joints_header(o.joint_names) + "\n");
    result.rows["cam0"] = result.rows["imu0"] = result.rows["joints0"] = 0;
  }

  // What the sensor files are made of.
  std::optional<sensor_msgs::msg::CameraInfo> camera_info;
  std::vector<std::int64_t> image_stamps, imu_stamps, joint_stamps;
  std::string image_frame;
  double accel_variance = 0.0;
  std::map<std::pair<std::string, std::string>, geometry_msgs::msg::TransformStamped> transforms;  // first
  std::optional<geometry_msgs::msg::TransformStamped> first_base;  // first world -> base_link
  std::optional<nav_msgs::msg::Odometry> first_odom;

  reader.rewind();
  mcap::MessageView m;
  msl_msgs::msg::BallTrackArray tracks;
  sensor_msgs::msg::Image image;
  sensor_msgs::msg::Imu imu_msg;
  sensor_msgs::msg::JointState joint_msg;
  tf2_msgs::msg::TFMessage tf_msg;
  msl_msgs::msg::BallState ball_msg;
  nav_msgs::msg::Odometry odom_msg;
  while (reader.next(&m)) {
    const mcap::Channel* c = reader.channel(m.channel_id);
    const mcap::Schema* s = c ? reader.schema(c->schema_id) : nullptr;
    if (!c || !s) continue;
    if (auto it = track_out.find(c->topic); it != track_out.end()) {
      if (s->name != "msl_msgs/msg/BallTrackArray")
        throw std::runtime_error("topic " + c->topic + " has type " + s->name +
                                 "; the track CSV needs msl_msgs/msg/BallTrackArray");
      if (!decode(m, &tracks)) {
        ++result.undecodable;
        continue;
      }
      auto& out = *it->second;
      for (const auto& t : tracks.tracks()) {
        dataset::TrackCsvRow r;
        r.stamp = ns(tracks.header().stamp());
        r.id = t.id();
        r.phase = t.phase();
        r.measurements = static_cast<int>(t.measurement_count());
        r.p[0] = t.position().x(), r.p[1] = t.position().y(), r.p[2] = t.position().z();
        r.v[0] = t.velocity().x(), r.v[1] = t.velocity().y(), r.v[2] = t.velocity().z();
        if (t.has_impact())
          r.impact = dataset::TrackCsvImpact{ns(t.impact_time()), t.impact_point().x(), t.impact_point().y(),
                                             std::sqrt(std::max(0.0, t.impact_covariance()[0])),
                                             std::sqrt(std::max(0.0, t.impact_covariance()[3]))};
        r.nis = t.last_nis();
        r.confidence = t.confidence();
        // segment: not on the wire (BallTrack has no such field); 0
        r.motion = t.motion();
        r.drag_coefficient = t.drag_coefficient();
        r.drag_coefficient_sigma = t.drag_coefficient_sigma();
        out << dataset::track_csv_line(r) << "\n";
        ++result.rows[track_name[c->topic]];
      }
      continue;
    }
    if (o.dataset_dir.empty()) continue;
    if (c->topic == o.image_topic && s->name == "sensor_msgs/msg/Image") {
      if (!decode(m, &image)) {
        ++result.undecodable;
        continue;
      }
      const int h = static_cast<int>(image.height()), w = static_cast<int>(image.width());
      const std::string& enc = image.encoding();
      const int type = enc == "mono8" ? CV_8UC1 : (enc == "bgr8" || enc == "rgb8") ? CV_8UC3 : -1;
      const std::size_t row = static_cast<std::size_t>(w) * (type == CV_8UC1 ? 1 : 3);
      if (type < 0 || image.step() < row ||
          image.data().size() < static_cast<std::size_t>(h) * image.step()) {
        ++result.skipped;
        continue;
      }
      cv::Mat view(h, w, type, image.data().data(), image.step());
      cv::Mat bgr;
      if (enc == "rgb8")
        cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
      else
        bgr = view;
      const std::string stamp = std::to_string(ns(image.header().stamp()));
      const std::string name = stamp + ".png";
      if (!cv::imwrite((dir / "cam0" / "data" / name).string(), bgr))
        throw std::runtime_error("cannot write " + (dir / "cam0" / "data" / name).string());
      *cam << dataset::image_line({ns(image.header().stamp()), name}) << "\n";
      image_stamps.push_back(ns(image.header().stamp()));
      if (image_frame.empty()) image_frame = image.header().frame_id();
      ++result.rows["cam0"];
    } else if (c->topic == o.camera_info_topic && s->name == "sensor_msgs/msg/CameraInfo") {
      if (camera_info) continue;
      sensor_msgs::msg::CameraInfo info;
      if (!decode(m, &info)) {
        ++result.undecodable;
        continue;
      }
      camera_info = info;
    } else if ((c->topic == o.tf_topic || c->topic == o.tf_static_topic) &&
               s->name == "tf2_msgs/msg/TFMessage") {
      if (!decode(m, &tf_msg)) {
        ++result.undecodable;
        continue;
      }
      for (const auto& t : tf_msg.transforms()) {
        transforms.emplace(std::make_pair(t.header().frame_id(), t.child_frame_id()), t);
        if (!first_base && t.header().frame_id() == o.sensors.world && t.child_frame_id() == o.sensors.base)
          first_base = t;
      }
    } else if (c->topic == o.odom_topic && s->name == "nav_msgs/msg/Odometry") {
      if (first_odom) continue;
      if (!decode(m, &odom_msg)) {
        ++result.undecodable;
        continue;
      }
      first_odom = odom_msg;
    } else if ((c->topic == o.ball_truth_topic && s->name == "msl_msgs/msg/BallState") ||
               (c->topic == o.robot_truth_topic && s->name == "nav_msgs/msg/Odometry")) {
      const bool ball = c->topic == o.ball_truth_topic;
      if (ball ? !decode(m, &ball_msg) : !decode(m, &odom_msg)) {
        ++result.undecodable;
        continue;
      }
      if (ball) {
        const int id = ball_msg.ball_id();
        const std::string folder = "ball" + std::to_string(id);
        auto& out = ball_truth[id];
        if (!out) {
          out = open_out(dir / dataset::ball_truth_file(id), std::string(dataset::kBallTruthHeader) + "\n");
          result.rows[folder] = 0;
        }
        const auto& p = ball_msg.position();
        const auto& v = ball_msg.velocity();
        *out << dataset::ball_line(
                    {ns(ball_msg.header().stamp()), {p.x(), p.y(), p.z()}, {v.x(), v.y(), v.z()}})
             << "\n";
        ++result.rows[folder];
      } else {
        if (!robot_truth) {
          robot_truth = open_out(dir / dataset::kRobotTruth, std::string(dataset::kRobotTruthHeader) + "\n");
          result.rows["robot0"] = 0;
        }
        const auto& pose = odom_msg.pose().pose();
        *robot_truth << dataset::robot_line({ns(odom_msg.header().stamp()), pose.position().x(),
                                             pose.position().y(), yaw_of(pose.orientation())})
                     << "\n";
        ++result.rows["robot0"];
      }
    } else if (c->topic == o.imu_topic && s->name == "sensor_msgs/msg/Imu") {
      if (!decode(m, &imu_msg)) {
        ++result.undecodable;
        continue;
      }
      const auto& w = imu_msg.angular_velocity();
      const auto& a = imu_msg.linear_acceleration();
      *imu << dataset::imu_line({ns(imu_msg.header().stamp()), {w.x(), w.y(), w.z()}, {a.x(), a.y(), a.z()}})
           << "\n";
      imu_stamps.push_back(ns(imu_msg.header().stamp()));
      if (accel_variance <= 0) accel_variance = imu_msg.linear_acceleration_covariance()[0];
      ++result.rows["imu0"];
    } else if (c->topic == o.joints_topic && s->name == "sensor_msgs/msg/JointState") {
      if (!decode(m, &joint_msg)) {
        ++result.undecodable;
        continue;
      }
      std::string line = std::to_string(ns(joint_msg.header().stamp()));
      bool complete = true;
      for (const auto& j : o.joint_names) {
        const auto& names = joint_msg.name();
        const auto k = std::find(names.begin(), names.end(), j) - names.begin();
        if (static_cast<std::size_t>(k) >= joint_msg.position().size()) {
          complete = false;
          break;
        }
        line += "," + num(joint_msg.position()[static_cast<std::size_t>(k)]);
      }
      if (!complete) {
        ++result.skipped;
        continue;
      }
      *joints << line << "\n";
      joint_stamps.push_back(ns(joint_msg.header().stamp()));
      ++result.rows["joints0"];
    }
  }
  if (reader.end() == ReadEnd::kDamaged) result.damage = reader.error();
  for (auto* f : {cam.get(), imu.get(), joints.get(), robot_truth.get()})
    if (f && !f->flush()) throw std::runtime_error("write error in " + dir.string());
  for (auto& [id, f] : ball_truth)
    if (!f->flush())
      throw std::runtime_error("write error in " + (dir / dataset::ball_truth_file(id)).string());
  for (auto& [t, f] : track_out)
    if (!f->flush()) throw std::runtime_error("write error in the CSV of " + t);
  if (o.dataset_dir.empty()) return result;
  cam.reset();
  imu.reset();
  joints.reset();
  ball_truth.clear();
  robot_truth.reset();

  if (!o.data_only) {
    // Everything a complete dataset needs, or one error that names every missing piece.
    const SensorConfig& sc = o.sensors;
    // The camera's frame: the CameraInfo's frame_id, else (no kicker transform to it) the nav fuser's camera
    // frame (frames.camera), which the nav fuser publishes as the optical frame (camera.T_kicker_camera).
    const std::string info_frame = camera_info ? camera_info->header().frame_id() : std::string();
    std::string camera_frame = info_frame.empty() ? sc.camera : info_frame;
    auto mount = transforms.find({sc.kicker, camera_frame});
    std::string frame_note;
    if (mount == transforms.end() && camera_frame != sc.camera && transforms.count({sc.kicker, sc.camera})) {
      frame_note = "; the CameraInfo's frame '" + camera_frame + "' has no transform from " + sc.kicker +
                   ", so the nav fuser's camera frame '" + sc.camera + "' (frames.camera) was used";
      camera_frame = sc.camera;
      mount = transforms.find({sc.kicker, camera_frame});
    }
    std::vector<std::string> missing;
    if (image_stamps.size() < 2)
      missing.push_back("images on " + o.image_topic + " (" + std::to_string(image_stamps.size()) +
                        ", need 2)");
    if (!camera_info)
      missing.push_back("sensor_msgs/msg/CameraInfo on " + o.camera_info_topic + " (camera intrinsics)");
    if (mount == transforms.end())
      missing.push_back("the " + o.tf_topic + " transform " + sc.kicker + " -> " + camera_frame +
                        " (camera mount T_BS)");
    if (!first_base && !first_odom)
      missing.push_back("a " + o.tf_topic + " transform " + sc.world + " -> " + sc.base + " or " +
                        o.odom_topic + " (initial robot pose)");
    if (imu_stamps.size() < 2)
      missing.push_back("IMU samples on " + o.imu_topic + " (" + std::to_string(imu_stamps.size()) +
                        ", need 2)");
    if (joint_stamps.size() < 2)
      missing.push_back("joint states on " + o.joints_topic + " (" + std::to_string(joint_stamps.size()) +
                        ", need 2)");
    if (camera_info && camera_info->k()[0] <= 0)
      missing.push_back("camera intrinsics (the CameraInfo on " + o.camera_info_topic + " has K all zero)");
    const std::string& dm = camera_info ? camera_info->distortion_model() : std::string();
    const auto& D = camera_info ? camera_info->d() : std::vector<double>();
    const bool radtan =
        dm.empty() || dm == "plumb_bob" || dm == "radial-tangential" ||
        (dm == "rational_polynomial" && std::all_of(D.begin() + std::min<std::size_t>(D.size(), 5), D.end(),
                                                    [](double v) { return v == 0; }));
    if (camera_info && !radtan)
      missing.push_back("a radial-tangential camera model (CameraInfo distortion_model is '" + dm + "')");
    if (!missing.empty()) {
      std::string what;
      for (const auto& x : missing) what += (what.empty() ? "" : "; ") + x;
      throw std::runtime_error("the recording " + o.source_name +
                               " lacks what a complete dataset needs: " + what + ". Nothing was written to " +
                               o.dataset_dir + " (--data-only exports the data files alone)");
    }

    // The recorded robot as a robot description, written by the one dataset writer, with where each value
    // came from as comments.
    robot_description::RobotDescription robot;
    robot_description::DatasetFileNotes notes;
    const std::string from = "written by msl-export from " + o.source_name;
    robot.name.clear();  // no scenario name for a recording
    // cam0/sensor.yaml
    const auto& K = camera_info->k();
    const double cam_rate = rate_from_stamps(image_stamps);
    robot.camera.width_px = static_cast<int>(camera_info->width());
    robot.camera.height_px = static_cast<int>(camera_info->height());
    robot.camera.rate_hz = std::stod(rate_text(cam_rate));
    robot.camera.intrinsics = {K[0], K[4], K[2], K[5]};
    robot.camera.distortion.fill(0.0);
    for (std::size_t i = 0; i < std::min<std::size_t>(D.size(), 5); ++i) robot.camera.distortion[i] = D[i];
    robot.camera.T_kicker_camera = matrix_of(mount->second.transform());
    const std::string info_src = "first sensor_msgs/msg/CameraInfo on " + o.camera_info_topic + " (frame " +
                                 info_frame + ", stamp " + std::to_string(ns(camera_info->header().stamp())) +
                                 ")";
    const std::string rate_src =
        "median interval of the " + std::to_string(image_stamps.size()) + " image stamps on " + o.image_topic;
    const std::string mount_src = "first " + o.tf_topic + " transform " + sc.kicker + " -> " + camera_frame +
                                  " (camera frame -> kicker frame)" + frame_note;
    notes.cam0 = {from, "intrinsics, distortion, resolution: " + info_src, "rate_hz: " + rate_src,
                  "T_BS: " + mount_src};
    result.provenance.push_back("cam0/sensor.yaml intrinsics, distortion, resolution: " + info_src);
    result.provenance.push_back("cam0/sensor.yaml rate_hz " + rate_text(cam_rate) + ": " + rate_src);
    result.provenance.push_back("cam0/sensor.yaml T_BS: " + mount_src);

    // imu0/sensor.yaml: the IMU frame's pose in base_link when /tf has it, else identity.
    const double imu_rate = rate_from_stamps(imu_stamps);
    const std::string imu_frame = imu_msg.header().frame_id();
    auto imu_mount = transforms.find({sc.base, imu_frame});
    const std::string imu_mount_src =
        imu_frame == sc.base ? "identity (the Imu frame is " + sc.base + ")"
        : imu_mount != transforms.end()
            ? o.tf_topic + " transform " + sc.base + " -> " + imu_frame
            : "identity (no " + o.tf_topic + " transform " + sc.base + " -> " + imu_frame +
                  " recorded; the nav fuser assumes the IMU axes are base_link's)";
    if (imu_frame != sc.base && imu_mount != transforms.end())
      notes.T_base_imu = matrix_of(imu_mount->second.transform());
    robot.imu.rate_hz = std::stod(rate_text(imu_rate));
    robot.imu.gyroscope_noise_density = sc.gyro_noise_density;
    robot.imu.gyroscope_random_walk = sc.gyro_random_walk;
    std::string accel_src;
    if (accel_variance > 0 && imu_rate > 0) {
      robot.imu.accelerometer_noise_density = std::sqrt(accel_variance / imu_rate);
      accel_src =
          "accelerometer_noise_density: sqrt(linear_acceleration_covariance[0] / rate) of the recorded Imu";
    } else {
      notes.accelerometer_noise_known = false;
      accel_src = "accelerometer noise: not on any topic nor in the nav fuser config, left out";
    }
    notes.accelerometer_random_walk_known = false;
    notes.imu0 = {from,
                  "rate_hz: median interval of the " + std::to_string(imu_stamps.size()) + " Imu stamps on " +
                      o.imu_topic,
                  "gyroscope noise: " + sc.source,
                  accel_src,
                  "accelerometer_random_walk: not known, left out",
                  "T_BS: " + imu_mount_src};
    result.provenance.push_back("imu0/sensor.yaml rate_hz " + rate_text(imu_rate) + ": Imu stamps on " +
                                o.imu_topic);
    result.provenance.push_back("imu0/sensor.yaml gyroscope_noise_density " + num(sc.gyro_noise_density) +
                                ", gyroscope_random_walk " + num(sc.gyro_random_walk) + ": " + sc.source);
    result.provenance.push_back("imu0/sensor.yaml " + accel_src);
    result.provenance.push_back("imu0/sensor.yaml T_BS: " + imu_mount_src);

    // joints0/sensor.yaml
    const double joint_rate = rate_from_stamps(joint_stamps);
    robot.wheels.radius_m = sc.wheel_radius_m;
    robot.wheels.separation_m = sc.wheel_separation_m;
    robot.wheels.encoder_ticks_per_rev = sc.encoder_ticks_per_rev;
    notes.joints_rate_hz = std::stod(rate_text(joint_rate));
    notes.joints0 = {from, "wheel_radius, wheel_separation, encoder_ticks_per_rev: " + sc.source,
                     "rate_hz: median interval of the " + std::to_string(joint_stamps.size()) +
                         " JointState stamps on " + o.joints_topic};
    result.provenance.push_back("joints0/sensor.yaml wheel_radius " + num(sc.wheel_radius_m) +
                                ", wheel_separation " + num(sc.wheel_separation_m) +
                                ", encoder_ticks_per_rev " + std::to_string(sc.encoder_ticks_per_rev) + ": " +
                                sc.source);
    result.provenance.push_back("joints0/sensor.yaml rate_hz " + rate_text(joint_rate) +
                                ": JointState stamps on " + o.joints_topic);

    // robot.yaml
    double x = 0, y = 0, theta = 0;
    std::string pose_src;
    if (first_base) {
      x = first_base->transform().translation().x();
      y = first_base->transform().translation().y();
      theta = yaw_of(first_base->transform().rotation());
      pose_src = "first " + o.tf_topic + " transform " + sc.world + " -> " + sc.base + " (stamp " +
                 std::to_string(ns(first_base->header().stamp())) + ")";
    } else {
      const auto& pose = first_odom->pose().pose();
      x = pose.position().x();
      y = pose.position().y();
      theta = yaw_of(pose.orientation());
      pose_src =
          "first " + o.odom_topic + " (stamp " + std::to_string(ns(first_odom->header().stamp())) + ")";
    }
    robot.start = robot_description::StartPose{x, y, theta};
    notes.robot = {from, "initial pose: " + pose_src};
    result.provenance.push_back("robot.yaml x " + num(x) + ", y " + num(y) + ", theta " + num(theta) + ": " +
                                pose_src);
    try {
      robot_description::write_dataset_description(robot, dir.string(), notes);
    } catch (const robot_description::DescriptionError& e) {
      throw std::runtime_error(e.what());
    }
  }

  std::error_code ec;
  if (fs::exists(final_dir, ec)) fs::remove(final_dir, ec);  // checked empty above
  fs::rename(dir, final_dir, ec);
  if (ec)
    throw std::runtime_error("cannot rename " + dir.string() + " to " + o.dataset_dir + ": " + ec.message());
  staging.keep = true;
  return result;
}

SensorConfig load_sensor_config(const std::string& path, const std::string& robot) {
  nav_fuser::NavFuserNodeParams p;
  params::ParameterSet set("nav_fuser");
  nav_fuser::declare_parameters(set, &p);
  try {
    set.load_file(path);
  } catch (const params::ParameterError& e) {
    throw std::runtime_error(e.what());
  }
  if (!robot.empty()) p.robot = robot;
  try {
    nav_fuser::finalize(&p);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": robot: " + e.what());
  }
  SensorConfig c;
  c.source = "nav fuser config " + path;
  if (!p.robot.empty()) c.source += " with its robot " + p.robot;
  c.wheel_radius_m = p.core.wheels.radius_m;
  c.wheel_separation_m = p.core.wheels.separation_m;
  c.encoder_ticks_per_rev = p.core.wheels.encoder_ticks_per_rev;
  c.gyro_noise_density = p.core.gyro.noise_density;
  c.gyro_random_walk = p.core.gyro.bias_random_walk;
  c.world = p.frames.world;
  c.base = p.frames.base;
  c.kicker = p.frames.kicker;
  c.camera = p.frames.camera;
  return c;
}

ExportOptions robot_options(const ExportOptions& base, const std::string& ns) {
  ExportOptions o = base;
  for (std::string* topic : {&o.image_topic, &o.imu_topic, &o.joints_topic, &o.camera_info_topic, &o.tf_topic,
                             &o.tf_static_topic, &o.odom_topic, &o.ball_truth_topic, &o.robot_truth_topic})
    *topic = ns + *topic;
  for (auto& [topic, path] : o.csv) topic = ns + topic;
  return o;
}

std::vector<ExportResult> export_team_recording(McapReader& reader, const ExportOptions& base,
                                                const std::vector<TeamExportRobot>& robots) {
  namespace fs = std::filesystem;
  if (robots.empty()) throw std::runtime_error("a team export needs at least one robot namespace");
  const fs::path final_dir(base.dataset_dir);
  std::error_code ec;
  if (fs::exists(final_dir, ec) && !(fs::is_directory(final_dir, ec) && fs::is_empty(final_dir, ec)))
    throw std::runtime_error(base.dataset_dir + " exists and is not an empty folder (not overwritten)");
  Staging staging;
  staging.path = fs::path(final_dir.lexically_normal().string() + ".partial");
  fs::remove_all(staging.path, ec);
  fs::create_directories(staging.path);
  std::vector<ExportResult> out;
  std::vector<dataset::TeamRobot> layout;
  for (const TeamExportRobot& r : robots) {
    if (r.ns.size() < 2 || r.ns.front() != '/' || r.ns.find('/', 1) != std::string::npos)
      throw std::runtime_error("'" + r.ns + "' is not a robot namespace (/robot1)");
    const std::string name = r.ns.substr(1);
    ExportOptions o = robot_options(base, r.ns);
    o.csv.clear();
    o.sensors = r.sensors;
    o.dataset_dir = (staging.path / name).string();
    o.source_name = base.source_name + " (" + r.ns + ")";
    try {
      out.push_back(export_recording(reader, o));
    } catch (const std::exception& e) {
      throw std::runtime_error(r.ns + ": " + e.what());
    }
    layout.push_back({name, o.dataset_dir, 0});
  }
  // The ball truth once, at the top: the first robot's (every robot's simulator flies the same balls).
  for (std::size_t i = 0; i < layout.size(); ++i) {
    for (int b = 0; fs::exists(fs::path(layout[i].root) / dataset::ball_truth_file(b)); ++b) {
      const fs::path folder = (fs::path(layout[i].root) / dataset::ball_truth_file(b)).parent_path();
      if (i == 0) {
        fs::rename(folder, staging.path / folder.filename());
      } else {
        fs::remove_all(folder);
        out[i].rows.erase(folder.filename().string());
      }
    }
  }
  try {
    dataset::write_team_yaml(staging.path.string(), layout,
                             "team recording " + base.source_name + " (msl-export)");
  } catch (const dataset::DatasetError& e) {
    throw std::runtime_error(e.what());
  }
  fs::rename(staging.path, final_dir, ec);
  if (ec)
    throw std::runtime_error("cannot rename " + staging.path.string() + " to " + base.dataset_dir + ": " +
                             ec.message());
  staging.keep = true;
  return out;
}

}  // namespace msl::recorder
