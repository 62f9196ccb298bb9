// Test helper for video_source.sh: writes a short MJPG/AVI video of rendered scenario frames (OpenCV's
// built-in MJPEG encoder, no external codec), a timestamps file, the scenario camera as an OpenCV calibration
// YAML and the expected frames (stamp, FNV-1a of the decoded bytes, as OpenCV decodes the file back). usage:
// msl_test_video_writer SCENARIO.yaml OUT_DIR FRAMES
// msl_test_video_writer --from-dataset DATASET OUT.avi: cam0's images as an MJPG video at cam0's rate (a
// camera recording standing in for a live camera, robot.yaml's test)
#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/core/persistence.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "msl/scene/renderer.hpp"

namespace {
std::uint64_t fnv1a(const cv::Mat& m) {
  std::uint64_t h = 1469598103934665603ull;
  for (int r = 0; r < m.rows; ++r) {
    const std::uint8_t* p = m.ptr<std::uint8_t>(r);
    for (std::size_t i = 0; i < m.cols * m.elemSize(); ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  return h;
}
}  // namespace

namespace {
int video_from_dataset(const std::string& root, const std::string& out) {
  std::ifstream csv(root + "/cam0/data.csv");
  std::vector<std::string> names;
  std::vector<long long> stamps;
  for (std::string line; std::getline(csv, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto comma = line.find(',');
    stamps.push_back(std::stoll(line.substr(0, comma)));
    std::string name = line.substr(comma + 1);
    while (!name.empty() && (name.back() == '\r' || name.back() == ' ')) name.pop_back();
    names.push_back(name);
  }
  if (names.size() < 2) {
    std::fprintf(stderr, "video_writer: no images in %s/cam0/data.csv\n", root.c_str());
    return 1;
  }
  const double rate =
      1e9 * static_cast<double>(names.size() - 1) / static_cast<double>(stamps.back() - stamps[0]);
  cv::VideoWriter w;
  for (const auto& name : names) {
    const cv::Mat img = cv::imread(root + "/cam0/data/" + name, cv::IMREAD_COLOR);
    if (img.empty()) {
      std::fprintf(stderr, "video_writer: cannot read %s\n", name.c_str());
      return 1;
    }
    if (!w.isOpened() &&
        !w.open(out, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), rate, img.size())) {
      std::fprintf(stderr, "video_writer: cannot open an MJPG writer for %s\n", out.c_str());
      return 1;
    }
    w.write(img);
  }
  std::printf("video_writer: %zu frames at %.3f Hz -> %s\n", names.size(), rate, out.c_str());
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--from-dataset") return video_from_dataset(argv[2], argv[3]);
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s SCENARIO.yaml OUT_DIR FRAMES\n", argv[0]);
    return 2;
  }
  const std::string out = argv[2];
  const int n = std::stoi(argv[3]);
  const msl::scene::SceneSimulator sim(msl::scene::load_scenario(argv[1]));
  const msl::scene::Renderer renderer(sim);
  const auto& cam = sim.scenario().camera;
  const cv::Size size(cam.intrinsics.width_px, cam.intrinsics.height_px);
  cv::VideoWriter w(out + "/clip.avi", cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                    cam.rate_hz, size);
  if (!w.isOpened()) {
    std::fprintf(stderr, "video_writer: cannot open an MJPG writer for %s/clip.avi\n", out.c_str());
    return 1;
  }
  // Frames that show the ball first (so a detector downstream has something to fit), then the others.
  std::vector<int> picked;
  for (int k = 0; k < sim.frame_count() && static_cast<int>(picked.size()) < n; ++k) {
    const auto b = renderer.render_frame(k).spheres[0];  // a copy: the frame is a temporary
    if (b.in_front && b.inside_image && b.visible_fraction > 0.95 && b.projection.outline_radius_px >= 4)
      picked.push_back(k);
  }
  const int with_ball = static_cast<int>(picked.size());
  for (int k = 0; k < sim.frame_count() && static_cast<int>(picked.size()) < n; ++k) {
    if (std::find(picked.begin(), picked.end(), k) == picked.end()) picked.push_back(k);
  }
  std::sort(picked.begin(), picked.end());
  for (const int k : picked) w.write(renderer.render_frame(k).bgr);
  w.release();

  // Irregular stamps (33 ms + 0..2.5 ms), so they cannot come from the frame rate.
  std::ofstream stamps(out + "/stamps.txt");
  stamps << "# exposure mid-points [ns], one per frame\n";
  std::vector<long long> t;
  for (std::size_t i = 0; i < picked.size(); ++i) {
    t.push_back(1'700'000'000'000'000'000LL + static_cast<long long>(i) * 33'000'000LL +
                static_cast<long long>(i % 3) * 1'234'567LL);
    stamps << t.back() << "\n";
  }
  cv::FileStorage calib(out + "/calibration.yaml", cv::FileStorage::WRITE);
  calib << "image_width" << size.width << "image_height" << size.height;
  calib << "camera_matrix"
        << (cv::Mat_<double>(3, 3) << cam.intrinsics.fx_px, 0, cam.intrinsics.cx_px, 0, cam.intrinsics.fy_px,
            cam.intrinsics.cy_px, 0, 0, 1);
  calib << "distortion_coefficients"
        << (cv::Mat_<double>(1, 5) << cam.distortion.k1, cam.distortion.k2, cam.distortion.p1,
            cam.distortion.p2, cam.distortion.k3);
  calib.release();

  // What the driver will publish: the frames as OpenCV decodes the file.
  cv::VideoCapture cap(out + "/clip.avi");
  std::ofstream expected(out + "/expected.txt");
  cv::Mat f;
  std::size_t i = 0;
  while (cap.read(f)) {
    if (i >= t.size()) break;
    char line[64];
    std::snprintf(line, sizeof(line), "%lld %016" PRIx64, t[i++], fnv1a(f));
    expected << line << "\n";
  }
  if (i != t.size()) {
    std::fprintf(stderr, "video_writer: read back %zu of %zu frames\n", i, t.size());
    return 1;
  }
  std::printf("video_writer: %zu frames (%d with the ball) %dx%d MJPG at %.0f fps, backend %s\n", t.size(),
              with_ball, size.width, size.height, cam.rate_hz, cap.getBackendName().c_str());
  return 0;
}
