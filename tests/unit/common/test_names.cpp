// ROS 2 naming on the wire: every generated type registers as pkg::msg::dds_::Name_ and topics are "rt" +
// name.
#include <builtin_interfaces/msg/DurationPubSubTypes.h>
#include <builtin_interfaces/msg/TimePubSubTypes.h>
#include <diagnostic_msgs/msg/DiagnosticArrayPubSubTypes.h>
#include <diagnostic_msgs/msg/DiagnosticStatusPubSubTypes.h>
#include <diagnostic_msgs/msg/KeyValuePubSubTypes.h>
#include <geometry_msgs/msg/PointPubSubTypes.h>
#include <geometry_msgs/msg/PosePubSubTypes.h>
#include <geometry_msgs/msg/PoseStampedPubSubTypes.h>
#include <geometry_msgs/msg/PoseWithCovariancePubSubTypes.h>
#include <geometry_msgs/msg/QuaternionPubSubTypes.h>
#include <geometry_msgs/msg/TransformPubSubTypes.h>
#include <geometry_msgs/msg/TransformStampedPubSubTypes.h>
#include <geometry_msgs/msg/TwistPubSubTypes.h>
#include <geometry_msgs/msg/TwistWithCovariancePubSubTypes.h>
#include <geometry_msgs/msg/Vector3PubSubTypes.h>
#include <gtest/gtest.h>
#include <msl_msgs/msg/BallCandidateArrayPubSubTypes.h>
#include <msl_msgs/msg/BallObservationArrayPubSubTypes.h>
#include <msl_msgs/msg/BallObservationPubSubTypes.h>
#include <msl_msgs/msg/BallCandidatePubSubTypes.h>
#include <msl_msgs/msg/BallStatePubSubTypes.h>
#include <msl_msgs/msg/BallTrackArrayPubSubTypes.h>
#include <msl_msgs/msg/BallTrackPubSubTypes.h>
#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <rmw_dds_common/msg/GidPubSubTypes.h>
#include <rmw_dds_common/msg/NodeEntitiesInfoPubSubTypes.h>
#include <rmw_dds_common/msg/ParticipantEntitiesInfoPubSubTypes.h>
#include <sensor_msgs/msg/CameraInfoPubSubTypes.h>
#include <sensor_msgs/msg/CompressedImagePubSubTypes.h>
#include <sensor_msgs/msg/ImagePubSubTypes.h>
#include <sensor_msgs/msg/ImuPubSubTypes.h>
#include <sensor_msgs/msg/JointStatePubSubTypes.h>
#include <sensor_msgs/msg/RegionOfInterestPubSubTypes.h>
#include <std_msgs/msg/ColorRGBAPubSubTypes.h>
#include <std_msgs/msg/HeaderPubSubTypes.h>
#include <tf2_msgs/msg/TFMessagePubSubTypes.h>
#include <visualization_msgs/msg/MarkerArrayPubSubTypes.h>
#include <visualization_msgs/msg/MarkerPubSubTypes.h>
#include <visualization_msgs/msg/MeshFilePubSubTypes.h>
#include <visualization_msgs/msg/UVCoordinatePubSubTypes.h>

#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include "msl/common/node.hpp"
#include "msl/common/ros_time.hpp"
#include "msl/common/topics.hpp"

namespace {

template <class PubSubType>
std::pair<std::string, std::string> registered(const std::string& ros_type) {
  return {ros_type, PubSubType().getName()};
}

// ROS type "pkg/msg/Name" -> the DDS name ROS 2's rmw expects.
std::string ros2_dds_name(const std::string& ros_type) {
  const auto a = ros_type.find('/');
  const auto b = ros_type.rfind('/');
  return ros_type.substr(0, a) + "::msg::dds_::" + ros_type.substr(b + 1) + "_";
}

TEST(Names, EveryIdlTypeRegistersItsRos2Name) {
  const std::map<std::string, std::string> types{
      registered<builtin_interfaces::msg::TimePubSubType>("builtin_interfaces/msg/Time"),
      registered<builtin_interfaces::msg::DurationPubSubType>("builtin_interfaces/msg/Duration"),
      registered<std_msgs::msg::HeaderPubSubType>("std_msgs/msg/Header"),
      registered<std_msgs::msg::ColorRGBAPubSubType>("std_msgs/msg/ColorRGBA"),
      registered<geometry_msgs::msg::PointPubSubType>("geometry_msgs/msg/Point"),
      registered<geometry_msgs::msg::Vector3PubSubType>("geometry_msgs/msg/Vector3"),
      registered<geometry_msgs::msg::QuaternionPubSubType>("geometry_msgs/msg/Quaternion"),
      registered<geometry_msgs::msg::PosePubSubType>("geometry_msgs/msg/Pose"),
      registered<geometry_msgs::msg::PoseStampedPubSubType>("geometry_msgs/msg/PoseStamped"),
      registered<geometry_msgs::msg::PoseWithCovariancePubSubType>("geometry_msgs/msg/PoseWithCovariance"),
      registered<geometry_msgs::msg::TwistPubSubType>("geometry_msgs/msg/Twist"),
      registered<geometry_msgs::msg::TwistWithCovariancePubSubType>("geometry_msgs/msg/TwistWithCovariance"),
      registered<geometry_msgs::msg::TransformPubSubType>("geometry_msgs/msg/Transform"),
      registered<geometry_msgs::msg::TransformStampedPubSubType>("geometry_msgs/msg/TransformStamped"),
      registered<sensor_msgs::msg::ImagePubSubType>("sensor_msgs/msg/Image"),
      registered<sensor_msgs::msg::CompressedImagePubSubType>("sensor_msgs/msg/CompressedImage"),
      registered<sensor_msgs::msg::CameraInfoPubSubType>("sensor_msgs/msg/CameraInfo"),
      registered<sensor_msgs::msg::RegionOfInterestPubSubType>("sensor_msgs/msg/RegionOfInterest"),
      registered<sensor_msgs::msg::ImuPubSubType>("sensor_msgs/msg/Imu"),
      registered<sensor_msgs::msg::JointStatePubSubType>("sensor_msgs/msg/JointState"),
      registered<nav_msgs::msg::OdometryPubSubType>("nav_msgs/msg/Odometry"),
      registered<tf2_msgs::msg::TFMessagePubSubType>("tf2_msgs/msg/TFMessage"),
      registered<visualization_msgs::msg::MarkerPubSubType>("visualization_msgs/msg/Marker"),
      registered<visualization_msgs::msg::MarkerArrayPubSubType>("visualization_msgs/msg/MarkerArray"),
      registered<visualization_msgs::msg::UVCoordinatePubSubType>("visualization_msgs/msg/UVCoordinate"),
      registered<visualization_msgs::msg::MeshFilePubSubType>("visualization_msgs/msg/MeshFile"),
      registered<diagnostic_msgs::msg::DiagnosticArrayPubSubType>("diagnostic_msgs/msg/DiagnosticArray"),
      registered<diagnostic_msgs::msg::DiagnosticStatusPubSubType>("diagnostic_msgs/msg/DiagnosticStatus"),
      registered<diagnostic_msgs::msg::KeyValuePubSubType>("diagnostic_msgs/msg/KeyValue"),
      registered<msl_msgs::msg::BallCandidatePubSubType>("msl_msgs/msg/BallCandidate"),
      registered<msl_msgs::msg::BallCandidateArrayPubSubType>("msl_msgs/msg/BallCandidateArray"),
      registered<msl_msgs::msg::BallTrackPubSubType>("msl_msgs/msg/BallTrack"),
      registered<msl_msgs::msg::BallTrackArrayPubSubType>("msl_msgs/msg/BallTrackArray"),
      registered<msl_msgs::msg::BallStatePubSubType>("msl_msgs/msg/BallState"),
      registered<msl_msgs::msg::BallObservationPubSubType>("msl_msgs/msg/BallObservation"),
      registered<msl_msgs::msg::BallObservationArrayPubSubType>("msl_msgs/msg/BallObservationArray"),
      registered<rmw_dds_common::msg::GidPubSubType>("rmw_dds_common/msg/Gid"),
      registered<rmw_dds_common::msg::NodeEntitiesInfoPubSubType>("rmw_dds_common/msg/NodeEntitiesInfo"),
      registered<rmw_dds_common::msg::ParticipantEntitiesInfoPubSubType>(
          "rmw_dds_common/msg/ParticipantEntitiesInfo"),
  };
  for (const auto& [ros_type, dds_name] : types) EXPECT_EQ(dds_name, ros2_dds_name(ros_type));

  // Every .idl in the tree is covered above, so a new type cannot skip this check.
  std::set<std::string> on_disk;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(MSL_IDL_DIR)) {
    if (entry.path().extension() != ".idl") continue;
    const auto rel = std::filesystem::relative(entry.path(), MSL_IDL_DIR).replace_extension("");
    on_disk.insert(rel.string());
  }
  EXPECT_EQ(on_disk.size(), types.size());
  for (const auto& t : on_disk) EXPECT_TRUE(types.count(t)) << t << ".idl is not checked";
}

TEST(Names, TopicsAreRtPlusTheRosName) {
  EXPECT_EQ(msl::dds_topic_name("", msl::topics::kImageRaw.name), "rt/camera/image_raw");
  EXPECT_EQ(msl::dds_topic_name("/robot1", msl::topics::kOdom.name), "rt/robot1/odom");
  EXPECT_EQ(msl::dds_topic_name("robot1/", "ball/tracks"), "rt/robot1/ball/tracks");
  EXPECT_EQ(msl::qualified_name("", "/diagnostics"), "/diagnostics");
}

TEST(Names, RosTimeRoundTrips) {
  for (msl::TimeNs t :
       {msl::TimeNs{0}, msl::TimeNs{1'500'000'001}, msl::TimeNs{-1}, msl::TimeNs{-2'000'000'000}}) {
    const auto ros = msl::runtime::to_ros_time(t);
    EXPECT_LT(ros.nanosec(), 1'000'000'000u);
    EXPECT_EQ(msl::runtime::from_ros_time(ros), t);
  }
  EXPECT_EQ(msl::runtime::to_ros_time(-1).sec(), -1);
  EXPECT_EQ(msl::runtime::to_ros_time(-1).nanosec(), 999'999'999u);
}

// Found by fuzz_cdr: the generated deserialize let fastcdr's BadParamException (a bool byte of 2) escape,
// which terminated a node from inside take_next_sample. The registered type drops the sample instead.
TEST(ReceivedType, AMalformedPayloadIsADroppedSampleNotAnException) {
  msl::runtime::ReceivedType<msl_msgs::msg::BallTrackArrayPubSubType> type;
  msl_msgs::msg::BallTrackArrayPubSubType raw;
  const auto serialized = [&](bool has_impact) {
    msl_msgs::msg::BallTrackArray tracks;
    tracks.tracks().resize(1);
    tracks.tracks()[0].has_impact(has_impact);
    auto payload = std::make_unique<eprosima::fastrtps::rtps::SerializedPayload_t>(
        type.getSerializedSizeProvider(&tracks)());
    EXPECT_TRUE(type.serialize(&tracks, payload.get()));
    return payload;
  };
  auto payload = serialized(true);
  const auto reference = serialized(false);
  ASSERT_EQ(payload->length, reference->length);
  std::uint32_t bool_at = 0;
  for (std::uint32_t i = 0; i < payload->length; ++i)
    if (payload->data[i] != reference->data[i]) bool_at = i;
  ASSERT_GT(bool_at, 4u);
  msl_msgs::msg::BallTrackArray back;
  ASSERT_TRUE(type.deserialize(payload.get(), &back));
  EXPECT_TRUE(back.tracks().at(0).has_impact());
  payload->data[bool_at] = 2;
  EXPECT_ANY_THROW(raw.deserialize(payload.get(), &back));
  EXPECT_FALSE(type.deserialize(payload.get(), &back));
  payload->data[bool_at] = 1;
  payload->data[1] = 0x7f;  // an encapsulation that is not CDR
  EXPECT_FALSE(type.deserialize(payload.get(), &back));
}

}  // namespace
