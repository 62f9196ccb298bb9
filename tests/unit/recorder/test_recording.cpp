// Recording core: rosbag2 conventions in the files, splitting, never overwriting, counters, full disk;
// ros2msg definitions generated from our IDL against the ROS 2 Humble .msg field lists; QoS metadata.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "msl/recorder/mcap_reader.hpp"
#include "msl/recorder/message_definitions.hpp"
#include "msl/recorder/qos_profile.hpp"
#include "msl/recorder/recording.hpp"

namespace msl::recorder {
namespace {

// Field and constant lines of a .msg text without comments and blank lines, spaces normalised.
std::vector<std::string> msg_lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::string w, joined;
    while (words >> w) joined += (joined.empty() ? "" : " ") + w;
    if (!joined.empty()) out.push_back(joined);
  }
  return out;
}

// The ROS 2 Humble definitions, fields and constants only (every type under idl/ except msl_msgs). Checked
// against: ros2/common_interfaces sensor_msgs/msg/{Image,CameraInfo}.msg, visualization_msgs/msg/Marker.msg
// (Humble: no ARROW_STRIP, which came later), a Humble MarkerArray ros2msg schema with its dependencies
// (UVCoordinate float32 u/v, MeshFile, CompressedImage header/format/data, Header, Pose, Point, Quaternion
// defaults, Vector3, ColorRGBA), ros/common_msgs sensor_msgs/msg/{Imu,JointState,RegionOfInterest}.msg (same
// fields in ROS 2), ros2/rcl_interfaces builtin_interfaces/msg/{Time,Duration}.msg. Comments are not
// embedded: the texts are generated from idl/ (see message_definitions.hpp).
const std::map<std::string, std::vector<std::string>>& humble() {
  static const std::map<std::string, std::vector<std::string>> kHumble{
      {"builtin_interfaces/msg/Time", {"int32 sec", "uint32 nanosec"}},
      {"std_msgs/msg/Header", {"builtin_interfaces/Time stamp", "string frame_id"}},
      {"sensor_msgs/msg/Image",
       {"std_msgs/Header header", "uint32 height", "uint32 width", "string encoding", "uint8 is_bigendian",
        "uint32 step", "uint8[] data"}},
      {"sensor_msgs/msg/CameraInfo",
       {"std_msgs/Header header", "uint32 height", "uint32 width", "string distortion_model", "float64[] d",
        "float64[9] k", "float64[9] r", "float64[12] p", "uint32 binning_x", "uint32 binning_y",
        "RegionOfInterest roi"}},
      {"sensor_msgs/msg/RegionOfInterest",
       {"uint32 x_offset", "uint32 y_offset", "uint32 height", "uint32 width", "bool do_rectify"}},
      {"sensor_msgs/msg/Imu",
       {"std_msgs/Header header", "geometry_msgs/Quaternion orientation", "float64[9] orientation_covariance",
        "geometry_msgs/Vector3 angular_velocity", "float64[9] angular_velocity_covariance",
        "geometry_msgs/Vector3 linear_acceleration", "float64[9] linear_acceleration_covariance"}},
      {"sensor_msgs/msg/JointState",
       {"std_msgs/Header header", "string[] name", "float64[] position", "float64[] velocity",
        "float64[] effort"}},
      {"geometry_msgs/msg/Quaternion", {"float64 x 0", "float64 y 0", "float64 z 0", "float64 w 1"}},
      {"geometry_msgs/msg/Vector3", {"float64 x", "float64 y", "float64 z"}},
      {"geometry_msgs/msg/TransformStamped",
       {"std_msgs/Header header", "string child_frame_id", "Transform transform"}},
      {"geometry_msgs/msg/Transform", {"Vector3 translation", "Quaternion rotation"}},
      {"tf2_msgs/msg/TFMessage", {"geometry_msgs/TransformStamped[] transforms"}},
      {"nav_msgs/msg/Odometry",
       {"std_msgs/Header header", "string child_frame_id", "geometry_msgs/PoseWithCovariance pose",
        "geometry_msgs/TwistWithCovariance twist"}},
      {"geometry_msgs/msg/PoseWithCovariance", {"Pose pose", "float64[36] covariance"}},
      {"diagnostic_msgs/msg/DiagnosticStatus",
       {"byte OK=0", "byte WARN=1", "byte ERROR=2", "byte STALE=3", "byte level", "string name",
        "string message", "string hardware_id", "KeyValue[] values"}},
      {"diagnostic_msgs/msg/DiagnosticArray", {"std_msgs/Header header", "DiagnosticStatus[] status"}},
      {"diagnostic_msgs/msg/KeyValue", {"string key", "string value"}},
      {"builtin_interfaces/msg/Duration", {"int32 sec", "uint32 nanosec"}},
      {"geometry_msgs/msg/Point", {"float64 x", "float64 y", "float64 z"}},
      {"geometry_msgs/msg/Pose", {"Point position", "Quaternion orientation"}},
      {"geometry_msgs/msg/PoseStamped", {"std_msgs/Header header", "Pose pose"}},
      {"geometry_msgs/msg/Twist", {"Vector3 linear", "Vector3 angular"}},
      {"geometry_msgs/msg/TwistWithCovariance", {"Twist twist", "float64[36] covariance"}},
      {"sensor_msgs/msg/CompressedImage", {"std_msgs/Header header", "string format", "uint8[] data"}},
      {"std_msgs/msg/ColorRGBA", {"float32 r", "float32 g", "float32 b", "float32 a"}},
      {"visualization_msgs/msg/MarkerArray", {"Marker[] markers"}},
      {"visualization_msgs/msg/UVCoordinate", {"float32 u", "float32 v"}},
      {"visualization_msgs/msg/MeshFile", {"string filename", "uint8[] data"}},
      {"visualization_msgs/msg/Marker",
       {"int32 ARROW=0",
        "int32 CUBE=1",
        "int32 SPHERE=2",
        "int32 CYLINDER=3",
        "int32 LINE_STRIP=4",
        "int32 LINE_LIST=5",
        "int32 CUBE_LIST=6",
        "int32 SPHERE_LIST=7",
        "int32 POINTS=8",
        "int32 TEXT_VIEW_FACING=9",
        "int32 MESH_RESOURCE=10",
        "int32 TRIANGLE_LIST=11",
        "int32 ADD=0",
        "int32 MODIFY=0",
        "int32 DELETE=2",
        "int32 DELETEALL=3",
        "std_msgs/Header header",
        "string ns",
        "int32 id",
        "int32 type",
        "int32 action",
        "geometry_msgs/Pose pose",
        "geometry_msgs/Vector3 scale",
        "std_msgs/ColorRGBA color",
        "builtin_interfaces/Duration lifetime",
        "bool frame_locked",
        "geometry_msgs/Point[] points",
        "std_msgs/ColorRGBA[] colors",
        "string texture_resource",
        "sensor_msgs/CompressedImage texture",
        "UVCoordinate[] uv_coordinates",
        "string text",
        "string mesh_resource",
        "MeshFile mesh_file",
        "bool mesh_use_embedded_materials"}},
  };
  return kHumble;
}

TEST(MessageDefinitions, GeneratedFromIdlEqualTheHumbleMsgFiles) {
  const auto defs = MessageDefinitions::builtin();
  for (const auto& [type, lines] : humble()) {
    ASSERT_TRUE(defs.contains(type)) << type;
    EXPECT_EQ(msg_lines(defs.all().at(type)), lines) << type;
  }
}

TEST(MessageDefinitions, EveryTopicTypeHasACompleteRos2msgDefinition) {
  const auto defs = MessageDefinitions::builtin();
  for (const char* t : {"sensor_msgs/msg/Image", "sensor_msgs/msg/CameraInfo", "sensor_msgs/msg/JointState",
                        "sensor_msgs/msg/Imu", "nav_msgs/msg/Odometry", "tf2_msgs/msg/TFMessage",
                        "msl_msgs/msg/BallCandidateArray", "msl_msgs/msg/BallTrackArray",
                        "visualization_msgs/msg/MarkerArray", "msl_msgs/msg/BallState",
                        "diagnostic_msgs/msg/DiagnosticArray"}) {
    std::string missing;
    EXPECT_TRUE(defs.ros2msg(t, &missing)) << t << " misses " << missing;
  }
}

TEST(MessageDefinitions, Ros2msgAppendsEachDependencyOnceAfterTheDelimiter) {
  const auto text = *MessageDefinitions::builtin().ros2msg("sensor_msgs/msg/Imu");
  const std::string delim = std::string(80, '=') + "\nMSG: ";
  std::vector<std::string> deps;
  for (auto p = text.find(delim); p != std::string::npos; p = text.find(delim, p + 1)) {
    const auto b = p + delim.size();
    deps.push_back(text.substr(b, text.find('\n', b) - b));
  }
  // rosbag2's order (sorted per type, depth first) and names (as the fields write them).
  EXPECT_EQ(deps, (std::vector<std::string>{"geometry_msgs/Quaternion", "geometry_msgs/Vector3",
                                            "std_msgs/Header", "builtin_interfaces/Time"}));
  EXPECT_EQ(text.rfind("std_msgs/Header header\n", 0), 0u);  // the root definition comes first, undelimited
  EXPECT_NE(text.find("\n\n" + delim + "std_msgs/Header\n"),
            std::string::npos);  // "\n" before each delimiter
  // A bare field type is resolved in the type's own package and named so.
  const auto array = *MessageDefinitions::builtin().ros2msg("msl_msgs/msg/BallCandidateArray");
  EXPECT_NE(array.find(delim + "msl_msgs/BallCandidate\n"), std::string::npos) << array;
}

TEST(MessageDefinitions, MissingDependencyIsNamed) {
  MessageDefinitions d;
  d.add("a/msg/A", "b/B field\n");
  std::string missing;
  EXPECT_FALSE(d.ros2msg("a/msg/A", &missing));
  EXPECT_EQ(missing, "b/msg/B");
  EXPECT_FALSE(d.ros2msg("x/msg/Y", &missing));
  EXPECT_EQ(missing, "x/msg/Y");
}

TEST(MessageDefinitions, IdlConverterHandlesBoundsAndRejectsUnknownSyntax) {
  const auto out = idl_to_msg(
      "module p { module msg { struct S { sequence<int16, 5> a; string<10> b; uint8 c[3]; "
      "p::msg::T t; q::msg::U u; }; }; };",
      "s.idl");
  EXPECT_EQ(out.at("p/msg/S"), "int16[<=5] a\nstring<=10 b\nuint8[3] c\nT t\nq/U u\n");
  EXPECT_THROW(idl_to_msg("module p { module msg { typedef long X; }; };", "t.idl"), std::runtime_error);
  EXPECT_THROW(idl_to_msg("module p { module msg { struct S { long a } }; };", "t.idl"), std::runtime_error);
}

TEST(TypeNames, DdsAndRosNamesConvertBothWays) {
  EXPECT_EQ(ros_type_from_dds("sensor_msgs::msg::dds_::Image_"), "sensor_msgs/msg/Image");
  EXPECT_EQ(dds_type_from_ros("sensor_msgs/msg/Image"), "sensor_msgs::msg::dds_::Image_");
  EXPECT_EQ(ros_type_from_dds("SomeVendorType"), "");
  EXPECT_EQ(dds_type_from_ros("Image"), "");
}

TEST(QosProfile, YamlRoundTripAndAdaptation) {
  const std::vector<OfferedQos> offered{{Reliability::kBestEffort, Durability::kVolatile, 0},
                                        {Reliability::kReliable, Durability::kTransientLocal, 5}};
  const std::string yaml = offered_qos_profiles_yaml(offered);
  EXPECT_NE(yaml.find("- history: 3\n  depth: 0\n  reliability: 2\n  durability: 2\n"), std::string::npos);
  const auto back = parse_offered_qos_profiles(yaml);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].reliability, Reliability::kBestEffort);
  EXPECT_EQ(back[1].durability, Durability::kTransientLocal);
  EXPECT_EQ(back[1].depth, 5u);
  EXPECT_EQ(adapted_qos(offered, 7).reliability, Reliability::kBestEffort);
  EXPECT_EQ(adapted_qos({offered[1]}, 7).durability, Durability::kTransientLocal);
  EXPECT_EQ(adapted_qos({offered[1]}, 7).depth, 7u);
  // Iron and later write names instead of numbers.
  const auto iron = parse_offered_qos_profiles("- reliability: best_effort\n  durability: transient_local\n");
  EXPECT_EQ(iron.at(0).reliability, Reliability::kBestEffort);
  EXPECT_EQ(iron.at(0).durability, Durability::kTransientLocal);
  EXPECT_THROW(parse_offered_qos_profiles("reliability: {"), std::runtime_error);
}

// In-memory files for the recording: path -> bytes.
struct MemoryDisk {
  std::map<std::string, std::vector<std::uint8_t>> files;
  std::uint64_t capacity = UINT64_MAX;
  std::set<std::string> existing;
  Recording::SinkFactory factory() {
    return [this](const std::string& path, std::string*) -> std::unique_ptr<ByteSink> {
      return std::make_unique<MemorySink>(&files[path], capacity, path);
    };
  }
  Recording::ExistsFn exists() {
    return [this](const std::string& p) { return existing.count(p) > 0 || files.count(p) > 0; };
  }
};

std::vector<std::uint8_t> cdr(std::size_t n) {
  std::vector<std::uint8_t> p(n, 0x5A);
  p[0] = 0;
  p[1] = 1;
  return p;
}

TEST(Recording, WritesRosbag2ConventionsAndCounts) {
  MemoryDisk disk;
  RecordingOptions o;
  o.output = "/rec/run.mcap";
  Recording rec(o, MessageDefinitions::builtin(), disk.factory(), disk.exists());
  ASSERT_TRUE(rec.start());
  const std::string qos = offered_qos_profiles_yaml({{Reliability::kBestEffort, Durability::kVolatile, 0}});
  const int imu = rec.add_topic({"/robot/imu", "sensor_msgs/msg/Imu", qos});
  const auto p = cdr(332);
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(rec.write(imu, 1000 + i, 900 + i, p.data(), p.size()));
  ASSERT_TRUE(rec.close());
  EXPECT_EQ(rec.counters()[0].received, 10u);
  EXPECT_EQ(rec.counters()[0].written, 10u);
  EXPECT_EQ(rec.files(), std::vector<std::string>{"/rec/run.mcap"});

  const auto& f = disk.files.at("/rec/run.mcap");
  McapReader r;
  ASSERT_TRUE(r.open_memory(f.data(), f.size()));
  EXPECT_EQ(r.profile(), "ros2");
  mcap::MessageView m;
  int n = 0;
  while (r.next(&m)) {
    EXPECT_EQ(m.log_time, 1000u + n);
    EXPECT_EQ(m.publish_time, 900u + n);
    EXPECT_EQ(m.size, 332u);
    ++n;
  }
  EXPECT_EQ(n, 10);
  const auto* c = r.channel(1);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->topic, "/robot/imu");
  EXPECT_EQ(c->message_encoding, "cdr");
  EXPECT_EQ(c->metadata.at("offered_qos_profiles"), qos);
  const auto* s = r.schema(c->schema_id);
  EXPECT_EQ(s->name, "sensor_msgs/msg/Imu");
  EXPECT_EQ(s->encoding, "ros2msg");
  EXPECT_EQ(s->data, *MessageDefinitions::builtin().ros2msg("sensor_msgs/msg/Imu"));
  // rosbag2's Metadata record: the metadata.yaml of a bag of this one file, with its counts and times.
  const std::string bytes(f.begin(), f.end());
  const auto at = bytes.find("serialized_metadata");
  ASSERT_NE(at, std::string::npos);
  EXPECT_NE(bytes.find("rosbag2"), std::string::npos);
  EXPECT_NE(bytes.find("ROS_DISTRO"), std::string::npos);
  const std::string yaml =
      bag_metadata_yaml("run.mcap", {{"/robot/imu", "sensor_msgs/msg/Imu", qos, 10}}, 1000, 1009);
  EXPECT_NE(bytes.find(yaml), std::string::npos) << yaml;
  const YAML::Node info = YAML::Load(yaml)["rosbag2_bagfile_information"];
  EXPECT_EQ(info["version"].as<int>(), 5);
  EXPECT_EQ(info["message_count"].as<int>(), 10);
  EXPECT_EQ(info["duration"]["nanoseconds"].as<int>(), 9);
  EXPECT_EQ(info["files"][0]["path"].as<std::string>(), "run.mcap");
  EXPECT_EQ(info["topics_with_message_count"][0]["topic_metadata"]["offered_qos_profiles"].as<std::string>(),
            qos);
}

TEST(Recording, SplitsBySizeAndDurationAndNeverOverwrites) {
  MemoryDisk disk;
  disk.existing = {"/rec/run.mcap", "/rec/run_2.mcap"};  // an older recording
  RecordingOptions o;
  o.output = "/rec/run.mcap";
  o.split.max_bytes = 50'000;
  o.writer.chunk_size_bytes = 8'000;
  Recording rec(o, MessageDefinitions::builtin(), disk.factory(), disk.exists());
  ASSERT_TRUE(rec.start());
  const int t = rec.add_topic({"/camera/image_raw", "sensor_msgs/msg/Image", "[]"});
  const auto p = cdr(10'000);
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(rec.write(t, i * 1000, i * 1000, p.data(), p.size()));
  ASSERT_TRUE(rec.close());
  // 5 messages per file (the 5th makes it reach 50 kB only with the record overhead, so the 6th opens a
  // file).
  EXPECT_EQ(rec.files(), (std::vector<std::string>{"/rec/run_1.mcap", "/rec/run_3.mcap", "/rec/run_4.mcap",
                                                   "/rec/run_5.mcap", "/rec/run_6.mcap"}));
  std::uint64_t total = 0;
  for (const auto& path : rec.files()) {
    const auto& f = disk.files.at(path);
    McapReader r;
    ASSERT_TRUE(r.open_memory(f.data(), f.size()));
    auto s = r.read_summary();
    ASSERT_TRUE(s) << path;
    total += s->statistics->message_count;
    EXPECT_EQ(s->channels.size(), 1u);
    EXPECT_LE(f.size(), 50'000u + 10'100u);
  }
  EXPECT_EQ(total, 20u);

  MemoryDisk disk2;
  o.split = SplitPolicy{0, 10 * kNsPerSecond};
  Recording by_time(o, MessageDefinitions::builtin(), disk2.factory(), disk2.exists());
  ASSERT_TRUE(by_time.start());
  const int u = by_time.add_topic({"/robot/imu", "sensor_msgs/msg/Imu", "[]"});
  for (int i = 0; i < 30; ++i) ASSERT_TRUE(by_time.write(u, i * kNsPerSecond, 0, p.data(), 100));
  by_time.close();
  EXPECT_EQ(by_time.files().size(), 3u);  // [0,10) [10,20) [20,30) s
}

TEST(Recording, FullDiskStopsWithAnErrorAndCountsTheDropped) {
  MemoryDisk disk;
  disk.capacity = 30'000;
  RecordingOptions o;
  o.output = "/rec/full.mcap";
  o.writer.chunk_size_bytes = 4'000;
  Recording rec(o, MessageDefinitions::builtin(), disk.factory(), disk.exists());
  ASSERT_TRUE(rec.start());
  const int t = rec.add_topic({"/robot/imu", "sensor_msgs/msg/Imu", "[]"});
  const auto p = cdr(1'000);
  int accepted = 0;
  for (int i = 0; i < 100; ++i) accepted += rec.write(t, i, i, p.data(), p.size());
  EXPECT_TRUE(rec.failed());
  EXPECT_EQ(rec.error(), "write to /rec/full.mcap failed: No space left on device");
  EXPECT_EQ(rec.counters()[0].received, 100u);
  EXPECT_EQ(rec.counters()[0].written + rec.counters()[0].dropped, 100u);
  EXPECT_GT(rec.counters()[0].dropped, 60u);
  EXPECT_FALSE(rec.close());
  const auto& f = disk.files.at("/rec/full.mcap");
  McapReader r;
  ASSERT_TRUE(r.open_memory(f.data(), f.size()));
  mcap::MessageView m;
  int n = 0;
  while (r.next(&m)) ++n;
  EXPECT_EQ(r.end(), ReadEnd::kEndOfFile) << r.error();
  EXPECT_GE(n, 20);
  (void)accepted;
}

TEST(Recording, RealFileIsCreatedExclusively) {
  const auto dir = std::filesystem::temp_directory_path() / ("msl_rec_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "x.mcap").string();
  std::ofstream(path) << "precious";
  std::string error;
  EXPECT_FALSE(FileSink::create(path, &error));
  EXPECT_NE(error.find("File exists"), std::string::npos) << error;
  RecordingOptions o;
  o.output = path;
  {
    Recording rec(o, MessageDefinitions::builtin());
    ASSERT_TRUE(rec.start());
    EXPECT_EQ(rec.files().at(0), (dir / "x_1.mcap").string());
  }
  std::ifstream in(path);
  std::string content;
  in >> content;
  EXPECT_EQ(content, "precious");
  McapReader r;
  EXPECT_TRUE(r.open((dir / "x_1.mcap").string()));
  EXPECT_TRUE(r.read_summary());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace msl::recorder
