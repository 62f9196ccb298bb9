// Unit tests of the evaluation component: FlightEvaluator, the offline metrics, the tracks.csv / metrics.json
// writers, the HTML report, dataset metadata loading, and one end-to-end offline run on an exported scenario.
// Synthetic data: a ballistic flight without drag (x0 = (0, 0, 0.11) m, v0 = (-6, 0.5, 5) m/s, g = 9.81
// m/s^2) sampled at 200 Hz, frames at 30 Hz; no random numbers except the scene's own seed (scenario file).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "msl/evaluation/flight_evaluator.hpp"
#include "msl/evaluation/html_report.hpp"
#include "msl/evaluation/offline_metrics.hpp"
#include "msl/evaluation/offline_run.hpp"
#include "msl/evaluation/offline_team.hpp"
#include "msl/scene/dataset_export.hpp"
#include "msl/scene/scenario.hpp"

namespace msl::evaluation {
namespace {

namespace fs = std::filesystem;
namespace te = trajectory_estimator;

constexpr double kG = 9.81;
constexpr double kR = 0.11;
const Eigen::Vector3d kP0(0.0, 0.0, kR);
const Eigen::Vector3d kV0(-6.0, 0.5, 5.0);
constexpr TimeNs kKick = 300'000'000;  // kick at 0.3 s

// Ball at rest until the kick, then ballistic until the floor, then at rest at the landing point.
BallTruth truth_at(TimeNs t) {
  BallTruth b;
  b.stamp = t;
  const double flight_s = 2 * kV0.z() / kG;
  const double s = to_seconds(t - kKick);
  if (t < kKick) {
    b.position = kP0;
  } else if (s < flight_s) {
    b.position = kP0 + kV0 * s + Eigen::Vector3d(0, 0, -0.5 * kG * s * s);
    b.velocity = kV0 + Eigen::Vector3d(0, 0, -kG * s);
  } else {
    b.position = kP0 + kV0 * flight_s + Eigen::Vector3d(0, 0, -0.5 * kG * flight_s * flight_s);
    b.position.z() = kR;
  }
  return b;
}
Eigen::Vector2d true_landing() {
  const double flight_s = 2 * kV0.z() / kG;
  return (kP0 + kV0 * flight_s).head<2>();
}
std::vector<BallTruth> truth_200hz(double duration_s) {
  std::vector<BallTruth> out;
  for (TimeNs t = 0; t <= from_seconds(duration_s); t += 5'000'000) out.push_back(truth_at(t));
  return out;
}
TimeNs frame_stamp(int k) { return static_cast<TimeNs>(std::llround(k * 1e9 / 30.0)); }

// A confirmed track output at a stamp: position = truth + offset, impact = true landing + impact_offset.
te::TrackOutput track(std::uint32_t id, TimeNs stamp, const Eigen::Vector3d& offset,
                      std::optional<Eigen::Vector2d> impact_offset, double nis = 0.0) {
  te::TrackOutput t;
  t.id = id;
  t.phase = nis > 0 ? te::TrackPhase::kEkf : te::TrackPhase::kMl;
  t.updated = true;
  t.nis = nis;
  t.estimate.stamp = stamp;
  t.estimate.state.head<3>() = truth_at(stamp).position + offset;
  t.estimate.state.tail<3>() = truth_at(stamp).velocity;
  if (impact_offset) {
    te::ImpactPrediction p;
    p.stamp = kKick + from_seconds(2 * kV0.z() / kG);
    p.point = true_landing() + *impact_offset;
    p.covariance = Eigen::Matrix2d::Identity() * 0.01;
    t.impact = p;
  }
  return t;
}

TEST(BallInFlight, RestRollingFlightAndBounce) {
  BallTruth b;
  b.position = {1, 2, kR};
  EXPECT_FALSE(ball_in_flight(b, kR)) << "at rest";
  b.velocity = {2, 0, 0};
  EXPECT_FALSE(ball_in_flight(b, kR)) << "rolling";
  b.velocity = {2, 0, 3};
  EXPECT_TRUE(ball_in_flight(b, kR)) << "kicked, still at floor height";
  b.position.z() = 0.5;
  b.velocity.z() = 0;
  EXPECT_TRUE(ball_in_flight(b, kR)) << "apex";
}

TEST(InterpolateTruth, LinearBetweenSamplesNoneOutside) {
  const auto truth = truth_200hz(1.0);
  const auto mid = interpolate_truth(truth, kKick + 2'500'000);
  ASSERT_TRUE(mid);
  EXPECT_NEAR(mid->position.x(),
              0.5 * (truth_at(kKick).position.x() + truth_at(kKick + 5'000'000).position.x()), 1e-12);
  EXPECT_TRUE(interpolate_truth(truth, 0));
  EXPECT_FALSE(interpolate_truth(truth, -1));
  EXPECT_FALSE(interpolate_truth(truth, from_seconds(1.0) + 1));
}

TEST(NisStats, Chi2BoundsAndSummary) {
  // GIVEN values 1..10 WHEN summarised THEN bounds are the 3-dof 95 % interval and 9 of 10 lie inside.
  std::vector<double> v;
  for (int i = 1; i <= 10; ++i) v.push_back(i);
  const NisStats s = nis_stats(v);
  EXPECT_NEAR(s.lower, 0.2158, 1e-3);
  EXPECT_NEAR(s.upper, 9.3484, 1e-3);
  EXPECT_EQ(s.count, 10u);
  EXPECT_DOUBLE_EQ(s.mean, 5.5);
  EXPECT_DOUBLE_EQ(s.median, 5.5);
  EXPECT_DOUBLE_EQ(s.fraction_inside, 0.9);
  EXPECT_EQ(nis_stats({}).count, 0u);
}

// A flight and a track confirmed at the 8th frame after the kick whose impact error shrinks by 1 cm per frame
// from 0.3 m, fed to ev at 30 fps; with two messages per frame the second comes 11 ms after the first (a
// second robot's camera fused). Returns the stamp of the first confirmed frame.
TimeNs feed_shrinking_track(FlightEvaluator* ev, int messages_per_frame) {
  const auto truth = truth_200hz(2.0);
  std::size_t next = 0;
  int frames_after_kick = 0;
  TimeNs confirmed = 0;
  for (int k = 0; k < 60; ++k) {
    if (frame_stamp(k) > kKick) ++frames_after_kick;  // frames after the kick, as FlightEvaluator counts
    for (int m = 0; m < messages_per_frame; ++m) {
      const TimeNs stamp = frame_stamp(k) + m * 11'000'000;
      while (next < truth.size() && truth[next].stamp <= stamp + 5'000'000) {
        const BallTruth& b = truth[next++];
        ev->add_truth({b.stamp, b.position, b.velocity, ball_in_flight(b, kR)});
      }
      std::vector<TrackSample> tracks;
      if (frames_after_kick >= 8) {
        if (!confirmed) confirmed = stamp;
        TrackSample s;
        s.id = 4;
        s.confirmed = true;
        s.position = truth_at(stamp).position;
        s.has_impact = true;
        s.impact = true_landing() + Eigen::Vector2d(std::max(0.02, 0.3 - 0.01 * (frames_after_kick - 8)), 0);
        tracks.push_back(s);
      }
      ev->add_frame(stamp, tracks);
    }
  }
  return confirmed;
}

TEST(FlightEvaluator, ErrorsByFrameAndConfirmStamp) {
  // GIVEN a flight and a track confirmed at the 8th frame after the kick whose impact error shrinks by 1 cm
  // per frame from 0.3 m.
  FlightEvaluator ev(1.0, kR);
  const TimeNs confirmed = feed_shrinking_track(&ev, 1);
  // WHEN the flight has landed THEN the errors are those of frames 10, 20 and the last before impact.
  const auto results = ev.results();
  ASSERT_EQ(results.size(), 1u);
  const FlightResult& r = results[0];
  ASSERT_TRUE(r.track_id);
  EXPECT_EQ(*r.track_id, 4u);
  EXPECT_EQ(r.frames_to_confirm, 8);
  EXPECT_EQ(r.confirmed_stamp, confirmed);
  EXPECT_NEAR(*r.error_at_10_frames, 0.28, 1e-9);
  EXPECT_NEAR(*r.error_at_20_frames, 0.18, 1e-9);
  ASSERT_FALSE(r.error_by_frame.empty());
  EXPECT_EQ(r.error_by_frame.front().first, 8);
  EXPECT_NEAR(r.error_by_frame.front().second, 0.3, 1e-9);
  EXPECT_NEAR(r.error_by_frame.back().second, *r.error_last_frame, 1e-12);
  EXPECT_TRUE(r.false_tracks.empty());
  EXPECT_NEAR((r.true_landing - true_landing()).norm(), 0.0, 0.05);
}

// GIVEN a team's fused tracks: two messages per camera frame (the second robot's 11 ms later), the track
// confirmed 8 frames after the kick, its error shrinking by 1 cm per frame
// WHEN frames are counted by camera period THEN frames_to_confirm and the errors at 10 and 20 frames are
// those of one message per frame; counted by message they are not.
TEST(FlightEvaluator, FramesCountedByCameraPeriod) {
  FlightEvaluator ev(1.0, kR);
  ev.count_frames_by_period(from_seconds(1.0 / 30.0));
  feed_shrinking_track(&ev, 2);
  const auto results = ev.results();
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].frames_to_confirm, 8);
  EXPECT_NEAR(*results[0].error_at_10_frames, 0.28, 1e-9);
  EXPECT_NEAR(*results[0].error_at_20_frames, 0.18, 1e-9);
  FlightEvaluator by_message(1.0, kR);
  feed_shrinking_track(&by_message, 2);
  EXPECT_GT(by_message.results().at(0).frames_to_confirm, 8);
}

// GIVEN a track confirmed 1.5 m off the ball (one camera's first range from the radius) that comes within the
// match radius two frames later THEN it is the flight's track from then on and no false track.
TEST(FlightEvaluator, ATrackThatComesCloseLaterIsNotFalse) {
  FlightEvaluator ev(1.0, kR);
  const auto truth = truth_200hz(2.0);
  std::size_t next = 0;
  int frames_after_kick = 0;
  for (int k = 0; k < 60; ++k) {
    const TimeNs stamp = frame_stamp(k);
    while (next < truth.size() && truth[next].stamp <= stamp + 5'000'000) {
      const BallTruth& b = truth[next++];
      ev.add_truth({b.stamp, b.position, b.velocity, ball_in_flight(b, kR)});
    }
    if (stamp > kKick) ++frames_after_kick;
    std::vector<TrackSample> tracks;
    if (frames_after_kick >= 4) {
      TrackSample s;
      s.id = 9;
      s.confirmed = true;
      s.position = truth_at(stamp).position + Eigen::Vector3d(frames_after_kick < 6 ? 1.5 : 0.1, 0, 0);
      tracks.push_back(s);
    }
    ev.add_frame(stamp, tracks);
  }
  const auto results = ev.results();
  ASSERT_EQ(results.size(), 1u);
  ASSERT_TRUE(results[0].track_id);
  EXPECT_EQ(*results[0].track_id, 9u);
  EXPECT_EQ(results[0].frames_to_confirm, 6);
  EXPECT_TRUE(results[0].false_tracks.empty());
}

// GIVEN an hour of 50 Hz truth of a ball at rest (a looping deployment)
// THEN the evaluator keeps only the last minute of it (its memory stays flat), still interpolates there, and
// the table's clock still starts at the first sample.
TEST(FlightEvaluator, KeepsTheLastMinuteOfTruth) {
  FlightEvaluator ev(1.0, kR);
  const TimeNs t0 = 1'000 * kNsPerSecond, step = 20'000'000;
  const int samples = 3600 * 50;
  for (int k = 0; k < samples; ++k)
    ev.add_truth({t0 + k * step, Eigen::Vector3d(1.0, 2.0, kR), Eigen::Vector3d::Zero(), false});
  const TimeNs last = t0 + (samples - 1) * step;
  EXPECT_FALSE(ev.truth_at(t0 + step / 2));
  EXPECT_FALSE(ev.truth_at(last - 61 * kNsPerSecond));
  const auto recent = ev.truth_at(last - 59 * kNsPerSecond + step / 2);
  ASSERT_TRUE(recent);
  EXPECT_NEAR(recent->position.x(), 1.0, 1e-12);
  // A kick after the hour: its row's time counts from the first truth sample.
  ev.add_truth({last + step, Eigen::Vector3d(1.0, 2.0, 0.3), Eigen::Vector3d(5.0, 0.0, 3.0), true});
  EXPECT_NE(ev.report().find("3600.00"), std::string::npos) << ev.report();
}

TEST(FlightEvaluator, TwoBallsInFlightEachFollowedAndNotFalseForTheOther) {
  // GIVEN two balls kicked 0.3 s apart (the second 2 m to the side), a track on each from the 5th frame after
  // its kick, and a third confirmed track near neither ball.
  FlightEvaluator ev(1.0, kR);
  const TimeNs second_kick_delay = 300'000'000;
  const Eigen::Vector3d side(0.0, 2.0, 0.0);
  const auto second_at = [&](TimeNs t) {
    BallTruth b = truth_at(t - second_kick_delay);
    b.stamp = t;
    b.position += side;
    return b;
  };
  TimeNs next = 0;
  for (int k = 0; k < 75; ++k) {
    const TimeNs stamp = frame_stamp(k);
    for (; next <= stamp + 5'000'000; next += 5'000'000) {
      const BallTruth a = truth_at(next), b = second_at(next);
      ev.add_truth({a.stamp, a.position, a.velocity, ball_in_flight(a, kR)}, 0);
      ev.add_truth({b.stamp, b.position, b.velocity, ball_in_flight(b, kR)}, 1);
    }
    std::vector<TrackSample> tracks;
    const auto add = [&](std::uint32_t id, const Eigen::Vector3d& p, const Eigen::Vector2d& impact) {
      TrackSample s;
      s.id = id;
      s.confirmed = true;
      s.position = p;
      s.has_impact = true;
      s.impact = impact;
      tracks.push_back(s);
    };
    if (stamp > kKick + from_seconds(5 / 30.0) && ball_in_flight(truth_at(stamp), kR))
      add(1, truth_at(stamp).position, true_landing() + Eigen::Vector2d(0.05, 0));
    if (stamp > kKick + second_kick_delay + from_seconds(5 / 30.0) && ball_in_flight(second_at(stamp), kR))
      add(2, second_at(stamp).position, true_landing() + side.head<2>() + Eigen::Vector2d(0, 0.03));
    if (k == 20) add(3, Eigen::Vector3d(-8.0, -5.0, 1.0), Eigen::Vector2d(-9.0, -5.0));
    ev.add_frame(stamp, tracks);
  }
  // WHEN both have landed THEN the flights come in kick order, each with its ball's track and errors, and
  // only the third track is false (for both flights, which it overlapped).
  const auto r = ev.results();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].ball, 0);
  EXPECT_EQ(r[1].ball, 1);
  ASSERT_TRUE(r[0].track_id && r[1].track_id);
  EXPECT_EQ(*r[0].track_id, 1u);
  EXPECT_EQ(*r[1].track_id, 2u);
  EXPECT_NEAR(*r[0].error_last_frame, 0.05, 1e-9);
  EXPECT_NEAR(*r[1].error_last_frame, 0.03, 1e-9);
  EXPECT_NEAR(r[1].true_landing.y(), true_landing().y() + 2.0, 0.02);
  EXPECT_EQ(r[0].false_tracks, std::vector<std::uint32_t>{3});
  EXPECT_EQ(r[1].false_tracks, std::vector<std::uint32_t>{3});
  // The table names the ball of each flight.
  const std::string table = ev.report();
  EXPECT_NE(table.find("flight  ball  kick"), std::string::npos) << table;
}

// A run of 60 frames: ball track 1 from the 8th frame after the kick, false track 2 (3 m away) for 10
// frames, candidates on the ball from the 2nd frame after the kick.
RunResult synthetic_run() {
  RunResult run;
  run.info.root = "synthetic<&>";
  run.info.name = "synthetic";
  run.ball_truth = truth_200hz(2.0);
  int after = 0;
  for (int k = 0; k < 60; ++k) {
    FrameRecord f;
    f.stamp = frame_stamp(k);
    f.processed = true;
    f.camera_position = Eigen::Vector3d(-9, 0, 0.7);
    if (f.stamp > kKick) ++after;
    const bool flying = ball_in_flight(truth_at(f.stamp), kR);
    if (after >= 2 && flying) {
      f.true_ball_px = Eigen::Vector2d(320, 240);
      f.candidates.push_back({320.5, 240.2, 6.0, 0.9, true, 0});
    }
    f.candidates.push_back({100, 50, 8.0, 0.5, false});
    if (after >= 8 && flying)
      f.tracks.push_back(track(1, f.stamp, Eigen::Vector3d(0.05, 0, 0), Eigen::Vector2d(0.05, 0.0),
                               after >= 11 ? 2.0 + 0.1 * after : 0.0));
    if (k >= 20 && k < 30)
      f.tracks.push_back(track(2, f.stamp, Eigen::Vector3d(0, 3.0, 0), std::nullopt, 50.0));
    run.frames.push_back(f);
  }
  return run;
}

TEST(OfflineMetrics, FlightsDetectionsFalseTracksAndNis) {
  // GIVEN the synthetic run WHEN judged THEN the ball track is found 7 frames after the first detection,
  // track 2 is a false track (during the flight and over the run) and only track 1's NIS counts as ball NIS.
  const RunResult run = synthetic_run();
  const Metrics m = compute_metrics(run, 1.0);
  ASSERT_TRUE(m.has_truth);
  ASSERT_EQ(m.flights.size(), 1u);
  const FlightMetrics& f = m.flights[0];
  ASSERT_TRUE(f.result.track_id);
  EXPECT_EQ(*f.result.track_id, 1u);
  EXPECT_EQ(f.result.frames_to_confirm, 8);
  EXPECT_EQ(f.first_detection_frame, 2);
  EXPECT_EQ(f.frames_from_detection, 7);
  EXPECT_NEAR(*f.result.error_last_frame, 0.05, 0.03);
  ASSERT_EQ(f.result.false_tracks.size(), 1u);
  EXPECT_EQ(f.result.false_tracks[0], 2u);
  ASSERT_EQ(m.false_tracks.size(), 1u);
  EXPECT_EQ(m.false_tracks[0], 2u);
  EXPECT_EQ(m.detection.frames, 60u);
  EXPECT_EQ(m.detection.candidates, 60u + m.detection.ball_detected_frames);
  EXPECT_EQ(m.detection.other_candidates, 60u);
  EXPECT_EQ(m.detection.ball_visible_frames, m.detection.ball_detected_frames);
  EXPECT_EQ(m.nis_all.count, m.nis_ball.count + 10u);
  EXPECT_GT(m.nis_ball.count, 0u);
  EXPECT_LT(m.nis_ball.mean, 9.35);
  EXPECT_NE(m.table.find("flight"), std::string::npos);
}

// GIVEN a camera at (-9, 0, 0.7) looking along +x and candidates that are the true ball's silhouette circle
// (ball_detector::cone_outline_circle), once exact and once with the radius 2 % too large
// THEN the measurement stats see no error, then a range 2 % short with the bearing untouched.
TEST(OfflineMetrics, MeasurementStatsSeeARadiusBias) {
  const auto run_with_radius_scale = [](double scale) -> MeasurementStats {
    RunResult run = synthetic_run();
    run.info.camera = camera_driver::CameraCalibration{};
    run.info.camera.distortion = {-0.05, 0.01, 0, 0, 0};
    const geometry::PinholeCamera camera = pinhole_camera(run.info.camera);
    // Optical frame (z forward, x right, y down) to world (x forward, y left, z up).
    Eigen::Matrix3d r;
    r << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    const geometry::Pose3 pose(Eigen::Quaterniond(r), Eigen::Vector3d(-9, 0, 0.7));
    for (FrameRecord& f : run.frames) {
      f.camera_pose = pose;
      for (CandidateRecord& c : f.candidates) {
        if (!c.ball) continue;
        const Eigen::Vector3d to_ball = truth_at(f.stamp).position - pose.translation;
        const auto circle = ball_detector::cone_outline_circle(
            camera, pose.rotation.inverse() * to_ball.normalized(), std::asin(kR / to_ball.norm()));
        if (!circle) {
          ADD_FAILURE() << "the ball is not in front of the camera";
          continue;
        }
        c.u_px = circle->u;
        c.v_px = circle->v;
        c.radius_px = scale * circle->radius;
        c.centre_sigma_px = c.radius_sigma_px = 0.1;
      }
    }
    return compute_metrics(run).measurement;
  };
  const MeasurementStats exact = run_with_radius_scale(1.0), big = run_with_radius_scale(1.02);
  EXPECT_GT(exact.count, 20u);
  EXPECT_EQ(big.count, exact.count);
  EXPECT_NEAR(exact.radius_error_mean_px, 0.0, 1e-3);
  EXPECT_NEAR(exact.range_error_mean_fraction, 0.0, 1e-3);
  EXPECT_NEAR(exact.range_normalized_mean, 0.0, 0.05);
  EXPECT_LT(exact.bearing_error_p95_mrad, 0.02);  // the truth is interpolated between 200 Hz samples
  EXPECT_NEAR(big.radius_error_mean_fraction, 0.02, 1e-4);
  EXPECT_NEAR(big.range_error_median_fraction, 1.0 / 1.02 - 1.0, 2e-3);
  EXPECT_NEAR(big.range_error_mean_fraction, 1.0 / 1.02 - 1.0, 2e-3);
  EXPECT_LT(big.range_normalized_mean, -1.0);   // 2 % is more than the 0.1 px radius sigma explains
  EXPECT_LT(big.bearing_error_p95_mrad, 0.03);  // the bearing barely depends on the radius
  EXPECT_NE(describe(big).find("range from the radius -1.96 % (median"), std::string::npos) << describe(big);
  // And a run without truth has none.
  RunResult no_truth = synthetic_run();
  no_truth.ball_truth.clear();
  EXPECT_EQ(compute_metrics(no_truth).measurement.count, 0u);
  EXPECT_EQ(describe(MeasurementStats{}), "");
}

TEST(OfflineMetrics, NoTruthNoFlightsNoFalseTracks) {
  RunResult run = synthetic_run();
  run.ball_truth.clear();
  const Metrics m = compute_metrics(run);
  EXPECT_FALSE(m.has_truth);
  EXPECT_TRUE(m.flights.empty());
  EXPECT_TRUE(m.false_tracks.empty());
  EXPECT_EQ(m.confirmed_tracks.size(), 2u);
  EXPECT_EQ(m.detection.other_candidates, 0u) << "without truth no candidate is judged";
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

TEST(TracksCsv, DatasetFormatHeaderAndEmptyImpactColumns) {
  const RunResult run = synthetic_run();
  std::ostringstream out;
  write_tracks_csv(out, run);
  std::istringstream in(out.str());
  std::string header, line;
  std::getline(in, header);
  // DATASET.md "Track output": these 15 columns first, in this order.
  EXPECT_EQ(header.rfind("#timestamp [ns],track_id,phase,measurements,p_x [m],p_y [m],p_z [m],v_x [m s^-1],"
                         "v_y [m s^-1],v_z [m s^-1],impact_timestamp [ns],impact_x [m],impact_y [m],"
                         "impact_sigma_x [m],impact_sigma_y [m]",
                         0),
            0u);
  const std::size_t columns = split(header).size();
  int rows = 0, without_impact = 0;
  while (std::getline(in, line)) {
    const auto cells = split(line);
    ASSERT_EQ(cells.size(), columns) << line;
    EXPECT_TRUE(cells[2] == "ml" || cells[2] == "ekf") << line;
    if (cells[10].empty()) {
      ++without_impact;
      EXPECT_TRUE(cells[11].empty() && cells[14].empty());
    } else {
      EXPECT_NEAR(std::stod(cells[13]), 0.1, 1e-6) << "sigma = sqrt(0.01)";
    }
    ++rows;
  }
  EXPECT_EQ(without_impact, 10) << "track 2 predicts no impact";
  EXPECT_GT(rows, 10);
}

TEST(MetricsJson, KeysNullsAndEscaping) {
  RunResult run = synthetic_run();
  run.info.root = "a\"b\\c";
  const Metrics m = compute_metrics(run);
  const std::string j = metrics_json(m, run);
  for (const char* key : {"\"flights\"", "\"track_found\": true", "\"frames_to_track\": 8",
                          "\"frames_from_first_detection\": 7", "\"landing_error_m\"", "\"at_10_frames\"",
                          "\"last_frame\"", "\"false_tracks\": [2]", "\"detection\"", "\"nis\"",
                          "\"bounds\": [0.215795, 9.3484]", "\"dataset\": \"a\\\"b\\\\c\""})
    EXPECT_NE(j.find(key), std::string::npos) << key << "\n" << j;
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (in_string) {
      if (j[i] == '\\')
        ++i;
      else if (j[i] == '"')
        in_string = false;
      continue;
    }
    if (j[i] == '"') in_string = true;
    if (j[i] == '{' || j[i] == '[') ++depth;
    if (j[i] == '}' || j[i] == ']') --depth;
    ASSERT_GE(depth, 0);
  }
  EXPECT_EQ(depth, 0);
  EXPECT_EQ(j.find("nan"), std::string::npos);
  EXPECT_EQ(j.find("inf"), std::string::npos);
}

TEST(HtmlReport, SelfContainedWithFivePlotsAndSentinel) {
  const RunResult run = synthetic_run();
  const Metrics m = compute_metrics(run);
  const std::string html = html_report(run, m);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  std::size_t plots = 0;
  for (std::size_t p = html.find("<svg"); p != std::string::npos; p = html.find("<svg", p + 1)) ++plots;
  EXPECT_EQ(plots, 5u) << "top, side, landing error, timeline, NIS";
  for (const char* external : {"<link", "src=", "@import", "https:", "url(http", "<img", "<iframe"})
    EXPECT_EQ(html.find(external), std::string::npos) << external;
  EXPECT_NE(html.find("id=\"js-status\""), std::string::npos);
  EXPECT_NE(html.find("synthetic&lt;&amp;&gt;"), std::string::npos) << "the dataset path is escaped";
  EXPECT_EQ(html.find("synthetic<&>"), std::string::npos);
  EXPECT_NE(html.find("9.35"), std::string::npos) << "NIS upper bound drawn";
  EXPECT_EQ(html.find("nan"), std::string::npos);
  // Clip-path ids are unique.
  EXPECT_EQ(html.find("id=\"plot-Top-viewc\""), html.rfind("id=\"plot-Top-viewc\""));
}

TEST(HtmlReport, EmptyRunStillRenders) {
  RunResult run;
  const std::string html = html_report(run, compute_metrics(run));
  EXPECT_NE(html.find("</html>"), std::string::npos);
  EXPECT_EQ(html.find("nan"), std::string::npos) << html.substr(html.find("nan") - 300, 400);
  EXPECT_EQ(html.find("inf\""), std::string::npos);
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("msl_eval_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(DatasetInfo, SensorFilesOverrideFuserParams) {
  const fs::path d = temp_dir("info");
  fs::create_directories(d / "cam0");
  fs::create_directories(d / "joints0");
  fs::create_directories(d / "imu0");
  std::ofstream(d / "cam0/sensor.yaml")
      << "%YAML:1.0\r\nsensor_type: camera\r\nrate_hz: 25\r\nresolution: [640, 480]\r\ncamera_model: "
         "pinhole\r\n"
         "intrinsics: [500, 501, 321, 239]\r\ndistortion_model: radial-tangential\r\n"
         "distortion_coefficients: [-0.1, 0.02, 0.001, 0.002]\r\n"
         "T_BS: {cols: 4, rows: 4, data: [0, 0, 1, 0.2, -1, 0, 0, 0, 0, -1, 0, 0.7, 0, 0, 0, 1]}\r\n";
  std::ofstream(d / "joints0/sensor.yaml")
      << "%YAML:1.0\nwheel_radius: 0.06\nwheel_separation: 0.45\nencoder_ticks_per_rev: 0\nrate_hz: 100\n";
  std::ofstream(d / "imu0/sensor.yaml") << "gyroscope_noise_density: 2e-4\ngyroscope_random_walk: 3e-5\n";
  std::ofstream(d / "robot.yaml") << "%YAML:1.0\nx: -10.2\ny: 0.5\ntheta: 0.25\nscenario: lob\n";
  const DatasetInfo info = load_dataset_info(d.string());
  EXPECT_EQ(info.name, "lob");
  EXPECT_DOUBLE_EQ(info.camera.fy, 501);
  EXPECT_DOUBLE_EQ(info.camera_rate_hz, 25);
  nav_fuser::NavFuserParams p;
  apply_dataset(info, &p);
  EXPECT_DOUBLE_EQ(p.initial.x_m, -10.2);
  EXPECT_DOUBLE_EQ(p.initial.theta_rad, 0.25);
  EXPECT_DOUBLE_EQ(p.wheels.radius_m, 0.06);
  EXPECT_DOUBLE_EQ(p.wheels.separation_m, 0.45);
  EXPECT_EQ(p.wheels.encoder_ticks_per_rev, 0u);
  EXPECT_DOUBLE_EQ(p.gyro.noise_density, 2e-4);
  EXPECT_DOUBLE_EQ(p.gyro.bias_random_walk, 3e-5);
  EXPECT_DOUBLE_EQ(p.camera.T_kicker_camera[3], 0.2);
  EXPECT_DOUBLE_EQ(p.camera.T_kicker_camera[11], 0.7);
  const auto cam = pinhole_camera(info.camera);
  EXPECT_DOUBLE_EQ(cam.distortion().p2, 0.002);

  // A dataset without cam0/sensor.yaml is refused with the file named.
  fs::remove(d / "cam0/sensor.yaml");
  try {
    load_dataset_info(d.string());
    FAIL() << "expected DatasetError";
  } catch (const DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find("sensor.yaml"), std::string::npos) << e.what();
  }
  fs::remove_all(d);
}

// End to end on the shipped keeper_lob scenario (seed 11 in the file), exported as a dataset: the cores with
// their in-code defaults (= config/*.yaml) find the lob and predict its landing point.
TEST(RunDataset, KeeperLobEndToEnd) {
  const fs::path d = temp_dir("keeper_lob");
  const scene::SceneSimulator sim(scene::load_scenario(MSL_SOURCE_DIR "/config/scenarios/keeper_lob.yaml"));
  scene::export_dataset(sim, d.string());
  OfflineConfig config;
  apply_dataset(load_dataset_info(d.string()), &config.nav);
  const RunResult run = run_dataset(d.string(), config);
  EXPECT_EQ(run.frames.size(), 75u);
  EXPECT_EQ(run.estimator.frames_dropped_no_pose, 0u);
  const Metrics m = compute_metrics(run);
  ASSERT_EQ(m.flights.size(), 1u);
  const FlightMetrics& f = m.flights[0];
  ASSERT_TRUE(f.result.track_id) << m.table;
  EXPECT_GT(f.first_detection_frame, 0);
  EXPECT_LE(f.frames_from_detection, 10) << m.table;
  ASSERT_TRUE(f.result.error_last_frame);
  EXPECT_LT(*f.result.error_last_frame, 0.15) << m.table;
  EXPECT_TRUE(m.false_tracks.empty()) << m.table;
  // The rendered ball's range from its radius is unbiased to 1 % and the bearing to a milliradian.
  EXPECT_GT(m.measurement.count, 15u);
  EXPECT_LT(std::abs(m.measurement.range_error_median_fraction), 0.01);
  EXPECT_LT(m.measurement.bearing_error_median_mrad, 1.0);
  EXPECT_LT(m.measurement.range_normalized_rms, 1.5);
  fs::remove_all(d);
}

// A team dataset of the keeper lob and the robot at the side (keeper_lob_side extends keeper_lob), the side
// robot's clock 5 ms ahead: each robot alone, and fused. The fused track is better than either robot alone,
// within the team deployment's limits (0.05 / 0.02 m at 10 frames / last); with the offset left out of
// team.yaml it gets worse, and the comparison names every robot.
TEST(RunTeamDataset, TwoRobotsFusedBeatEachAloneAndTheClockOffsetIsApplied) {
  const fs::path d = temp_dir("team");
  const scene::SceneSimulator keeper(
      scene::load_scenario(MSL_SOURCE_DIR "/config/scenarios/keeper_lob.yaml"));
  const scene::SceneSimulator side(
      scene::load_scenario(MSL_SOURCE_DIR "/config/scenarios/keeper_lob_side.yaml"));
  scene::export_team_dataset({{"robot1", &keeper, 0}, {"robot2", &side, 5'000'000}}, d.string(), 0.0,
                             1'000'000'000'000);
  EXPECT_TRUE(fs::exists(d / "ball0/data.csv"));
  EXPECT_FALSE(fs::exists(d / "robot1/ball0"));
  TeamOfflineConfig config;  // in-code defaults (= config/*.yaml); the simulated robots know their poses
  const TeamRunResult run = run_team_dataset(d.string(), config);
  ASSERT_EQ(run.robots.size(), 2u);
  EXPECT_EQ(run.team.frames.size(), run.robots[0].frames.size() + run.robots[1].frames.size());
  EXPECT_EQ(std::count(run.frame_robot.begin(), run.frame_robot.end(), 1), 75);
  EXPECT_EQ(run.counters.frames_late, 0u);
  EXPECT_EQ(run.frame_period, 33'333'333);
  const TeamMetrics m = compute_team_metrics(run);
  const std::string table = team_comparison(run, m);
  ASSERT_EQ(m.team.flights.size(), 1u) << table;
  const FlightResult& team = m.team.flights[0].result;
  ASSERT_TRUE(team.track_id && team.error_at_10_frames && team.error_last_frame) << table;
  EXPECT_LE(*team.error_at_10_frames, 0.05) << table;
  EXPECT_LE(*team.error_last_frame, 0.02) << table;
  EXPECT_TRUE(m.team.false_tracks.empty()) << table;
  for (const Metrics& alone : m.robots) {
    ASSERT_EQ(alone.flights.size(), 1u) << table;
    ASSERT_TRUE(alone.flights[0].result.error_at_20_frames) << table;
  }
  // The side robot alone lands 0.24 m off (it loses the ball early); the team does far better.
  EXPECT_LT(*team.error_at_20_frames, 0.25 * *m.robots[1].flights[0].result.error_at_20_frames) << table;
  EXPECT_NE(table.find("robot1 alone"), std::string::npos) << table;
  EXPECT_NE(table.find("robot2 alone"), std::string::npos) << table;
  EXPECT_NE(table.find("team (fused)"), std::string::npos) << table;

  // The same folder, the side robot's 5 ms offset unknown: its bearings are 5 ms (5 cm along the flight,
  // many sigmas) off, so the fused track gains little from it (measured: 0.047 m at 10 frames, as the keeper
  // alone, against 0.028 m with the offset known).
  dataset::write_team_yaml(d.string(), {{"robot1", "", 0}, {"robot2", "", 0}});
  const TeamRunResult unknown_run = run_team_dataset(d.string(), config);
  const TeamMetrics unknown = compute_team_metrics(unknown_run);
  ASSERT_EQ(unknown.team.flights.size(), 1u);
  ASSERT_TRUE(unknown.team.flights[0].result.error_at_10_frames);
  EXPECT_GT(*unknown.team.flights[0].result.error_at_10_frames, *team.error_at_10_frames + 0.01)
      << team_comparison(unknown_run, unknown);
  fs::remove_all(d);
}

}  // namespace
}  // namespace msl::evaluation
