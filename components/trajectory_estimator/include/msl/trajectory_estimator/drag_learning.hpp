// The match ball's drag coefficient, learned from the flights tracked. Over the first 10 frames drag bends a
// lob by a few mm, so one flight's early fit hardly tells Cd, and the prior of footballs in general (0.3 +-
// 0.1) leaves the 10-frame landing error at 1.4x what a known Cd allows. A whole flight tells Cd to about
// 0.015-0.05, and a match is played with one ball: each finished flight narrows the prior of the next.
// Each flight's Cd is the ball's plus its own deviation (spin, speed: drag_coefficient_flight_sigma). Only
// what the flight's data say counts (its posterior less the prior its fit used), so no prior is counted
// twice. A flight far from the learned value (chi-square(1) 0.999) is set aside; two in a row mean another
// ball, and learning starts over from the configured prior. DDS-free, deterministic.
#pragma once

#include <cstdint>
#include <string>

#include "msl/trajectory_estimator/params.hpp"

namespace msl::trajectory_estimator {

/// A Gaussian prior of Cd.
struct DragPrior {
  double mean = 0.0;
  double sigma = 0.0;
};

struct DragLearningCounters {
  std::uint64_t flights_used = 0;
  std::uint64_t flights_uninformative = 0;  ///< their data told Cd worse than drag_learning_max_sigma
  std::uint64_t flights_inconsistent = 0;   ///< set aside: far from the learned Cd
  std::uint64_t resets = 0;                 ///< learning started over (another ball)
};

class DragLearning {
 public:
  enum class Outcome { kUsed, kUninformative, kInconsistent, kReset, kDisabled };

  explicit DragLearning(const PhysicsParams& physics);

  /// The prior for the next flight's fit: the configured one until a flight was learned.
  DragPrior prior() const;
  /// A finished flight: its Cd posterior and the prior its fit started from.
  Outcome add_flight(const DragPrior& posterior, const DragPrior& used_prior);
  void reset();

  bool enabled() const { return physics_.estimate_drag_coefficient && physics_.learn_drag_coefficient; }
  const DragLearningCounters& counters() const { return counters_; }

 private:
  void start_over();
  void update(double cd, double variance);

  PhysicsParams physics_;
  double mean_ = 0.0;      // the ball's Cd
  double variance_ = 0.0;  // its variance (a flight's deviation is added in prior())
  int inconsistent_in_row_ = 0;
  DragLearningCounters counters_;
};

/// "Cd 0.281 +- 0.020 learned from 12 flights (3 uninformative, 0 set aside, 0 restarts)", or "Cd prior
/// 0.300 +- 0.100 (no flight learned yet)" / "(learning off)".
std::string describe(const DragLearning& learning);

}  // namespace msl::trajectory_estimator
