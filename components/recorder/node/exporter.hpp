// msl-export's work: turns a recording into the files of DATASET.md: the track CSV from BallTrackArray
// topics, and a dataset folder (cam0 PNGs + data.csv from images, imu0/data.csv from Imu, joints0/data.csv
// from JointState). Decodes with the generated types' CDR code; creates no DDS entity.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "msl/recorder/mcap_reader.hpp"

namespace msl::recorder {

struct ExportOptions {
  std::vector<std::pair<std::string, std::string>> csv;  ///< (topic, CSV path); topic of BallTrackArray
  std::string dataset_dir;                               ///< "" = no dataset folder
  std::string image_topic = "/camera/image_raw";
  std::string imu_topic = "/robot/imu";
  std::string joints_topic = "/robot/joint_states";
  std::vector<std::string> joint_names = {"left_wheel", "right_wheel", "kicker"};  ///< joints0 columns
};

struct ExportResult {
  std::map<std::string, std::uint64_t>
      rows;                       ///< output name ("tracks.csv", "cam0", "imu0", "joints0") -> rows
  std::uint64_t undecodable = 0;  ///< messages whose CDR did not decode
  std::uint64_t skipped = 0;      ///< images of unsupported encodings, joint states lacking a joint
  std::string damage;             ///< reader error when the file is damaged
};

/// Streams the whole file once; throws std::runtime_error when an output cannot be written.
ExportResult export_recording(McapReader& reader, const ExportOptions& options);

/// The track CSV header line of DATASET.md (with newline).
std::string track_csv_header();

}  // namespace msl::recorder
