// msl_camera_driver: /camera/image_raw (bgr8, stamp = exposure mid-point) and /camera/camera_info (latched)
// from a V4L2 device, a video file, a dataset folder or the synthetic renderer (core:
// msl/camera_driver/camera_driver.hpp).
#include <sensor_msgs/msg/CameraInfoPubSubTypes.h>
#include <sensor_msgs/msg/ImagePubSubTypes.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "msl/camera_driver/camera_driver.hpp"
#include "msl/camera_driver/delivery_queue.hpp"
#include "msl/camera_driver/synthetic_source.hpp"
#include "msl/common/node.hpp"
#include "msl/common/ros_time.hpp"
#include "msl/common/signals.hpp"
#include "msl/robot_description/robot_description.hpp"

namespace cd = msl::camera_driver;

namespace {

struct DriverParams {
  std::string source = "synthetic";
  std::string device = "/dev/video0";
  int width = 640;
  int height = 480;
  double fps = 30.0;
  double exposure_s = 0.0;
  std::string video_path;
  std::string video_timestamps;
  std::string dataset_path;
  std::string dataset_pace = "recorded";
  bool dataset_rebase = true;
  std::string scenario = "config/scenarios/keeper_lob.yaml";
  std::int64_t time_zero_ns = 0;
  double time_zero_delay_s = 0.0;
  double synthetic_delivery_s = 0.005;
  int synthetic_render_threads = 2;
  double synthetic_prerender_max_mb = 512.0;
  std::string calibration_file;
  std::string robot;
  std::string frame_id = "camera";  // the optical frame in /tf (ARCHITECTURE.md), so rviz can place the image
  double retry_initial_s = 0.5;
  double retry_max_s = 8.0;
  bool exit_at_end = true;
  int wait_for_subscribers = 0;
  double wait_timeout_s = 30.0;
  std::vector<std::string> faults;
};

sensor_msgs::msg::CameraInfo camera_info(const cd::CameraCalibration& c, const std::string& frame_id) {
  sensor_msgs::msg::CameraInfo info;
  info.header().frame_id(frame_id);
  info.width(static_cast<std::uint32_t>(c.width));
  info.height(static_cast<std::uint32_t>(c.height));
  info.distortion_model("plumb_bob");
  info.d(c.distortion);
  info.k({c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1});
  info.r({1, 0, 0, 0, 1, 0, 0, 0, 1});
  info.p({c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0});
  return info;
}

void fill_image(const cd::Frame& f, const std::string& frame_id, sensor_msgs::msg::Image* img) {
  img->header().stamp(msl::runtime::to_ros_time(f.stamp));
  img->header().frame_id(frame_id);
  img->height(static_cast<std::uint32_t>(f.bgr.rows));
  img->width(static_cast<std::uint32_t>(f.bgr.cols));
  img->encoding("bgr8");
  img->is_bigendian(0);
  img->step(static_cast<std::uint32_t>(f.bgr.cols * 3));
  img->data().resize(static_cast<std::size_t>(f.bgr.rows) * f.bgr.cols * 3);
  for (int r = 0; r < f.bgr.rows; ++r) {
    std::memcpy(img->data().data() + static_cast<std::size_t>(r) * f.bgr.cols * 3, f.bgr.ptr(r),
                static_cast<std::size_t>(f.bgr.cols) * 3);
  }
}

}  // namespace

int main(int argc, char** argv) {
  msl::runtime::SignalWatcher signals;
  DriverParams p;
  msl::params::ParameterSet params("camera_driver");
  params.declare("source", &p.source, "image source").choices({"v4l2", "video", "dataset", "synthetic"});
  params.declare("v4l2.device", &p.device, "V4L2 device path or index");
  params.declare("v4l2.width", &p.width, "requested width [px]").range(16, 8192);
  params.declare("v4l2.height", &p.height, "requested height [px]").range(16, 8192);
  params.declare("v4l2.fps", &p.fps, "requested frame rate [Hz] (also the video fallback rate)")
      .range(1, 1000);
  params.declare("v4l2.exposure_s", &p.exposure_s, "manual exposure [s]; 0 = automatic").range(0, 1);
  params.declare("video.path", &p.video_path, "video file");
  params.declare("video.timestamps", &p.video_timestamps, "optional timestamps file (ns per line)");
  params.declare("dataset.path", &p.dataset_path, "DATASET.md folder (root or cam0)");
  params.declare("dataset.pace", &p.dataset_pace, "recorded = original pace, fast = as fast as possible")
      .choices({"recorded", "fast"});
  params.declare("dataset.rebase", &p.dataset_rebase,
                 "restamp images onto time_zero_ns + (stamp - first image), and play them at that wall time "
                 "(robot_sim's dataset_rebase: one time base for a dataset's camera and robot data)");
  params.declare("synthetic.scenario", &p.scenario, "scenario YAML for the synthetic renderer");
  params
      .declare("synthetic.prerender_max_mb", &p.synthetic_prerender_max_mb,
               "synthetic: render the whole scenario at start when its frames fit in this many MB (streaming "
               "then takes no CPU from the pipeline, as camera hardware); 0 = render each frame live")
      .range(0, 65536);
  params
      .declare("synthetic.render_threads", &p.synthetic_render_threads,
               "synthetic: renderer threads (OpenCV parallel_for)")
      .range(1, 64);
  params
      .declare(
          "synthetic.delivery_delay_s", &p.synthetic_delivery_s,
          "synthetic: stamp (mid-exposure) to delivery, as a camera's exposure end + readout [s]; frames "
          "are rendered ahead so the renderer's time is not pipeline latency")
      .range(0, 1);
  params
      .declare("time_zero_delay_s", &p.time_zero_delay_s,
               "added to time_zero_ns (e.g. launch time + a start-up margin) [s]")
      .range(0, 3600);
  params
      .declare("time_zero_ns", &p.time_zero_ns, "scenario time zero on the wall clock [ns]; 0 = now at start")
      .range(0, 9.2e18);
  params.declare("calibration_file", &p.calibration_file,
                 "OpenCV calibration YAML; empty = the source's own (dataset sensor.yaml, scenario)");
  params.declare(
      "robot", &p.robot,
      "robot description (config/robots/*.yaml) or dataset folder: its camera is the calibration when "
      "calibration_file is empty and the source has none (V4L2, video)");
  params.declare("frame_id", &p.frame_id, "header.frame_id of images and camera_info");
  params.declare("retry.initial_s", &p.retry_initial_s, "first reconnect delay for devices [s]")
      .range(0.01, 60);
  params.declare("retry.max_s", &p.retry_max_s, "longest reconnect delay [s]").range(0.01, 600);
  params.declare("exit_at_end", &p.exit_at_end,
                 "stop when a finite source ends (exit 0) or fails (exit 1); false: stay up, idle");
  params
      .declare("wait_for_subscribers", &p.wait_for_subscribers,
               "matched image subscribers to wait for before the first frame (0 = start at once)")
      .range(0, 100);
  params.declare("wait_timeout_s", &p.wait_timeout_s, "give up waiting for subscribers after [s] (exit 1)")
      .range(0.1, 3600);
  params.declare("faults", &p.faults,
                 "injected delivery faults (tests): 'KIND START_S DURATION_S [VALUE]' on frame stamps after "
                 "time zero; KIND duplicate | reorder (VALUE s late) | burst (released at VALUE fps) | rate "
                 "(VALUE fps); see msl/camera_driver/delivery_queue.hpp");
  msl::runtime::NodeOptions options;
  std::optional<msl::robot_description::Camera> robot_camera;
  std::vector<msl::FaultWindow> faults;
  // What each source needs, checked before anything is opened (also by `--check-params`).
  const auto check = [&p, &robot_camera, &faults] {
    faults = msl::parse_fault_windows(p.faults, cd::delivery_fault_kinds());
    auto need_file = [](const std::string& key, const std::string& path) {
      if (path.empty()) throw std::invalid_argument("key '" + key + "': required by this source");
      std::error_code ec;
      if (!std::filesystem::exists(path, ec))
        throw std::invalid_argument("key '" + key + "': no such file or folder: " + path);
    };
    if (p.source == "video") need_file("video.path", p.video_path);
    if (p.source == "video" && !p.video_timestamps.empty()) need_file("video.timestamps", p.video_timestamps);
    if (p.source == "dataset") need_file("dataset.path", p.dataset_path);
    if (p.source == "synthetic") need_file("synthetic.scenario", p.scenario);
    if (!p.calibration_file.empty()) need_file("calibration_file", p.calibration_file);
    if (!p.robot.empty()) robot_camera = msl::robot_description::load_robot_description(p.robot).camera;
  };
  if (auto code = msl::runtime::load_parameters(argc, argv, params, &options, check)) return *code;

  const msl::TimeNs time_zero = (p.time_zero_ns > 0 ? p.time_zero_ns : msl::runtime::Node::now()) +
                                msl::from_seconds(p.time_zero_delay_s);
  // The participant and its writers first: discovery runs while the synthetic source prerenders (seconds on a
  // loaded machine), so subscribers have matched by the first frame.
  msl::runtime::Node node(options);
  const auto on_signal = signals.on_signal([&node](int) { node.request_shutdown(); });
  auto image_pub = node.create_publisher<sensor_msgs::msg::ImagePubSubType>(msl::topics::kImageRaw);
  auto info_pub = node.create_publisher<sensor_msgs::msg::CameraInfoPubSubType>(msl::topics::kCameraInfo);
  std::unique_ptr<cd::FrameSource> source;
  std::optional<cd::CameraCalibration> calibration;
  try {
    if (p.source == "v4l2") source = cd::make_v4l2_source(p.device, p.width, p.height, p.fps, p.exposure_s);
    if (p.source == "video")
      source = cd::make_video_source(p.video_path, p.video_timestamps, p.fps, time_zero);
    if (p.source == "dataset") source = cd::make_dataset_source(p.dataset_path);
    if (p.source == "synthetic") {
      cv::setNumThreads(p.synthetic_render_threads);
      source = cd::make_synthetic_source(
          p.scenario, time_zero, static_cast<std::size_t>(p.synthetic_prerender_max_mb * 1048576.0),
          [&signals] { return signals.received() != 0; }, msl::runtime::Node::now());
    }
    calibration =
        p.calibration_file.empty() ? source->calibration() : cd::load_opencv_calibration(p.calibration_file);
    if (!calibration && robot_camera) calibration = cd::calibration_of(*robot_camera);
  } catch (const cd::Cancelled&) {
    return 0;  // SIGINT while rendering the scenario
  } catch (const std::exception& e) {
    std::fprintf(stderr, "camera_driver: startup error: %s\n", e.what());
    // A device may come back (respawn); a file that does not load will not.
    return p.source == "v4l2" ? 1 : msl::runtime::kConfigurationErrorExit;
  }

  sensor_msgs::msg::CameraInfo info;
  if (calibration) {
    info = camera_info(*calibration, p.frame_id);
    info_pub->publish(info);
  } else {
    node.log().warn("no calibration: /camera/camera_info not published (set calibration_file or robot)");
  }
  auto& diag = node.diagnostics();
  for (const char* k : {"frames_published", "frames_dropped", "read_errors", "reconnects"})
    diag.increment(k, 0);
  diag.set("source", source->describe());
  std::uint64_t published_at_last_tick = 0;
  node.create_timer(1.0, [&]() {
    const std::uint64_t n = diag.counter("frames_published");
    diag.set("fps", std::to_string(n - published_at_last_tick));
    published_at_last_tick = n;
  });
  node.log().info("running: " + source->describe() + " -> " + node.topic_name(msl::topics::kImageRaw.name));
  if (p.wait_for_subscribers > 0) {
    diag.set_status(msl::runtime::Level::kOk, "waiting for subscribers");
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(p.wait_timeout_s);
    while (node.ok() && image_pub->matched() < p.wait_for_subscribers) {
      if (std::chrono::steady_clock::now() > until) {
        node.log().error("no " + std::to_string(p.wait_for_subscribers) + " subscriber(s) matched " +
                         node.topic_name(msl::topics::kImageRaw.name) + " within " +
                         std::to_string(p.wait_timeout_s) + " s");
        return 1;
      }
      node.spin_once(std::chrono::milliseconds(20));
    }
  }
  diag.set_status(msl::runtime::Level::kOk, "streaming");
  int exit_code = 0;

  const bool paced = p.source == "synthetic" || p.source == "video" ||
                     (p.source == "dataset" && p.dataset_pace == "recorded");
  // Dataset and video stamps are on their own clock: play them at their pace relative to the first one.
  std::optional<msl::TimeNs> offset;
  if (p.source == "synthetic") offset = 0;
  // Rebased dataset: image k goes out (and is stamped) at time_zero + (t_k - t_0).
  msl::TimeNs restamp = 0;
  if (p.source == "dataset" && p.dataset_rebase) {
    if (const auto first = source->next_stamp()) offset = restamp = time_zero - *first;
  }
  // The source's own frame interval (its stamps), until two stamps are known the V4L2 rate.
  msl::TimeNs frame_period = msl::from_seconds(1.0 / p.fps);
  std::optional<msl::TimeNs> previous_due;
  sensor_msgs::msg::Image image;
  cd::Frame frame;
  // Every frame goes through the queue: out at its delivery time, or as an injected fault says.
  cd::DeliveryQueue delivery(faults, time_zero);
  if (!faults.empty()) node.log().warn("injecting delivery faults: " + msl::fault_list(p.faults));
  bool delivered_since_read = false;  // a frame went out since the last read
  const auto publish_due = [&] {
    cd::Frame out;
    while (delivery.pop_due(msl::runtime::Node::now(), &out)) {
      delivered_since_read = true;
      fill_image(out, p.frame_id, &image);
      if (!image_pub->publish(image)) diag.increment("frames_dropped");
      diag.increment("frames_published");
      if (calibration && out.index % 30 == 0) {  // re-stamp camera_info now and then; it is latched anyway
        info.header().stamp(image.header().stamp());
        info_pub->publish(info);
      }
    }
    if (!faults.empty()) diag.set("frames_withheld_by_fault", std::to_string(delivery.counters().withheld));
  };
  // Waits until `until` (wall clock) or the next queued delivery, whichever comes first, delivering.
  const auto spin_until = [&](msl::TimeNs until) {
    publish_due();
    msl::TimeNs w = until - msl::runtime::Node::now();
    if (const auto due = delivery.next_due()) w = std::min(w, *due - msl::runtime::Node::now());
    node.spin_once(std::chrono::nanoseconds(std::clamp<msl::TimeNs>(w, 0, 50'000'000)));
    publish_due();
  };
  double backoff = p.retry_initial_s;
  while (node.ok()) {
    publish_due();
    if (paced) {
      const auto due = source->next_stamp();
      if (due) {
        if (!offset) offset = msl::runtime::Node::now() - *due;
        if (previous_due && *due > *previous_due && *due - *previous_due < msl::from_seconds(1.0))
          frame_period = *due - *previous_due;
        previous_due = due;
        // Synthetic: start rendering a frame period ahead; the frame goes out at its delivery time below.
        const msl::TimeNs lead = p.source == "synthetic" ? frame_period : 0;
        // A queued frame due about now goes out before the next one is rendered (rendering blocks).
        if (const auto queued = delivery.next_due();
            queued && !delivered_since_read && *queued <= *due + *offset - lead + frame_period / 2) {
          spin_until(*queued);
          continue;
        }
        const msl::TimeNs wait = *due + *offset - lead - msl::runtime::Node::now();
        if (wait > 0) {
          spin_until(*due + *offset - lead);
          continue;
        }
        // Synthetic: more than a frame period late -> drop this frame (the renderer did not keep up).
        if (p.source == "synthetic" && -wait > lead + frame_period) {
          source->skip();
          diag.increment("frames_dropped");
          continue;
        }
      }
    }
    const cd::ReadResult r = source->read(msl::runtime::Node::now(), &frame);
    if (r.status == cd::ReadStatus::kFrame) {
      backoff = p.retry_initial_s;
      const msl::TimeNs deliver = p.source == "synthetic"
                                      ? frame.stamp + msl::from_seconds(p.synthetic_delivery_s)
                                      : msl::runtime::Node::now();
      frame.stamp += restamp;
      delivered_since_read = false;
      delivery.push(std::move(frame), deliver);
      publish_due();
      node.spin_once(std::chrono::nanoseconds(0));
    } else if (r.status == cd::ReadStatus::kSkipped) {
      node.log().error(r.message);
      diag.increment("read_errors");
      diag.set_status(msl::runtime::Level::kError, r.message);
    } else if (r.status == cd::ReadStatus::kDisconnected) {
      node.log().error(r.message + "; retrying in " + std::to_string(backoff) + " s");
      diag.set_status(msl::runtime::Level::kError, r.message);
      const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(backoff);
      while (node.ok() && std::chrono::steady_clock::now() < until)
        node.spin_once(std::chrono::milliseconds(50));
      if (source->reopen()) {
        node.log().info("camera reopened");
        diag.increment("reconnects");
        diag.set_status(msl::runtime::Level::kOk, "streaming");
      } else {
        backoff = std::min(2 * backoff, p.retry_max_s);
      }
    } else if (r.status == cd::ReadStatus::kFailed) {
      node.log().error(r.message);
      diag.increment("read_errors");
      diag.set_status(msl::runtime::Level::kError, r.message);
      exit_code = 1;
      if (p.exit_at_end) break;
      while (node.ok()) spin_until(msl::runtime::Node::now() + 100'000'000);
    } else {
      node.log().info(r.message);
      diag.set_status(msl::runtime::Level::kOk, r.message);
      if (p.exit_at_end) break;
      while (node.ok()) spin_until(msl::runtime::Node::now() + 100'000'000);
    }
  }
  // Frames still queued (a fault holding them, or the last one) go out before the end.
  while (!delivery.empty() && signals.received() == 0) spin_until(*delivery.next_due());
  for (int i = 0; i < 10; ++i) node.spin_once(std::chrono::milliseconds(20));
  node.publish_diagnostics();
  std::printf("camera_driver: published %llu frames, dropped %llu, read errors %llu\n",
              static_cast<unsigned long long>(diag.counter("frames_published")),
              static_cast<unsigned long long>(diag.counter("frames_dropped")),
              static_cast<unsigned long long>(diag.counter("read_errors")));
  if (!faults.empty()) {
    const cd::DeliveryCounters& c = delivery.counters();
    std::printf(
        "camera_driver: faults: %llu frames duplicated, %llu reordered, %llu held for a burst, %llu "
        "withheld\n",
        static_cast<unsigned long long>(c.duplicated), static_cast<unsigned long long>(c.reordered),
        static_cast<unsigned long long>(c.burst_held), static_cast<unsigned long long>(c.withheld));
  }
  return exit_code;
}
