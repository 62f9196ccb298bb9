// report.html of an offline run: one self-contained page (inline SVG, inline CSS, a few lines of inline JS,
// no external resources) with top and side views of the true and estimated trajectories, the landing-point
// prediction error against frames since the kick, a timeline of detections and tracks, and the NIS over
// time with its chi-square bounds. DDS-free.
#pragma once

#include <string>

#include "msl/evaluation/offline_metrics.hpp"
#include "msl/evaluation/offline_run.hpp"

namespace msl::evaluation {

struct ReportOptions {
  double field_length_m = 22.0;  ///< drawn as the field outline in the top view [m]
  double field_width_m = 14.0;
  std::string title;  ///< page title; empty: "msl-eval: <dataset name>"
};

/// The page. An element with id "js-status" reads "ok" once the inline script ran; a script error replaces
/// it with the message (a sentinel for headless-browser tests).
std::string html_report(const RunResult& run, const Metrics& metrics, const ReportOptions& options = {});

}  // namespace msl::evaluation
