#include "exporter.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
#include <msl_msgs/msg/BallTrackArray.h>
#include <sensor_msgs/msg/Image.h>
#include <sensor_msgs/msg/Imu.h>
#include <sensor_msgs/msg/JointState.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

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

const char* phase_name(std::uint8_t phase) {
  switch (phase) {
    case msl_msgs::msg::BallTrack_Constants::PHASE_TENTATIVE:
      return "tentative";
    case msl_msgs::msg::BallTrack_Constants::PHASE_ML:
      return "ml";
    case msl_msgs::msg::BallTrack_Constants::PHASE_EKF:
      return "ekf";
    default:
      return "lost";
  }
}

std::unique_ptr<std::ofstream> open_out(const std::filesystem::path& path, const std::string& header) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  auto out = std::make_unique<std::ofstream>(path);
  if (!*out) throw std::runtime_error("cannot write " + path.string());
  *out << header;
  return out;
}

}  // namespace

std::string track_csv_header() {
  return "#timestamp [ns],track_id,phase,measurements,p_x [m],p_y [m],p_z [m],v_x [m s^-1],v_y [m s^-1],"
         "v_z [m s^-1],impact_timestamp [ns],impact_x [m],impact_y [m],impact_sigma_x [m],impact_sigma_y "
         "[m]\n";
}

ExportResult export_recording(McapReader& reader, const ExportOptions& o) {
  ExportResult result;
  // Outputs by topic.
  std::map<std::string, std::unique_ptr<std::ofstream>> track_out;
  std::map<std::string, std::string> track_name;
  for (const auto& [topic, path] : o.csv) {
    track_out[topic] = open_out(path, track_csv_header());
    track_name[topic] = std::filesystem::path(path).filename().string();
    result.rows[track_name[topic]] = 0;
  }
  std::unique_ptr<std::ofstream> cam, imu, joints;
  std::filesystem::path dir(o.dataset_dir);
  if (!o.dataset_dir.empty()) {
    std::filesystem::create_directories(dir / "cam0" / "data");
    cam = open_out(dir / "cam0" / "data.csv", "#timestamp [ns],filename\n");
    imu = open_out(dir / "imu0" / "data.csv",
                   "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
                   "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n");
    std::string header = "#timestamp [ns]";
    for (const auto& j : o.joint_names) header += "," + j + " [rad]";
    joints = open_out(dir / "joints0" / "data.csv", header + "\n");
    result.rows["cam0"] = result.rows["imu0"] = result.rows["joints0"] = 0;
  }

  reader.rewind();
  mcap::MessageView m;
  msl_msgs::msg::BallTrackArray tracks;
  sensor_msgs::msg::Image image;
  sensor_msgs::msg::Imu imu_msg;
  sensor_msgs::msg::JointState joint_msg;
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
        out << ns(tracks.header().stamp()) << "," << t.id() << "," << phase_name(t.phase()) << ","
            << t.measurement_count() << "," << num(t.position().x()) << "," << num(t.position().y()) << ","
            << num(t.position().z()) << "," << num(t.velocity().x()) << "," << num(t.velocity().y()) << ","
            << num(t.velocity().z()) << ",";
        if (t.has_impact())
          out << ns(t.impact_time()) << "," << num(t.impact_point().x()) << "," << num(t.impact_point().y())
              << "," << num(std::sqrt(std::max(0.0, t.impact_covariance()[0]))) << ","
              << num(std::sqrt(std::max(0.0, t.impact_covariance()[3])));
        else
          out << ",,,,";
        out << "\n";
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
      *cam << stamp << "," << name << "\n";
      ++result.rows["cam0"];
    } else if (c->topic == o.imu_topic && s->name == "sensor_msgs/msg/Imu") {
      if (!decode(m, &imu_msg)) {
        ++result.undecodable;
        continue;
      }
      const auto& w = imu_msg.angular_velocity();
      const auto& a = imu_msg.linear_acceleration();
      *imu << ns(imu_msg.header().stamp()) << "," << num(w.x()) << "," << num(w.y()) << "," << num(w.z())
           << "," << num(a.x()) << "," << num(a.y()) << "," << num(a.z()) << "\n";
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
      ++result.rows["joints0"];
    }
  }
  if (reader.end() == ReadEnd::kDamaged) result.damage = reader.error();
  for (auto* f : {cam.get(), imu.get(), joints.get()})
    if (f && !f->flush()) throw std::runtime_error("write error in " + o.dataset_dir);
  for (auto& [t, f] : track_out)
    if (!f->flush()) throw std::runtime_error("write error in the CSV of " + t);
  return result;
}

}  // namespace msl::recorder
