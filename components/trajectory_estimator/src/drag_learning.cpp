#include "msl/trajectory_estimator/drag_learning.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace msl::trajectory_estimator {
namespace {

constexpr double kGate = 10.83;  // chi-square(1) 0.999
constexpr int kResetAfter = 2;   // inconsistent flights in a row

}  // namespace

DragLearning::DragLearning(const PhysicsParams& physics) : physics_(physics) { start_over(); }

void DragLearning::start_over() {
  const double tau2 = physics_.drag_coefficient_flight_sigma * physics_.drag_coefficient_flight_sigma;
  const double s2 = physics_.drag_coefficient_sigma * physics_.drag_coefficient_sigma;
  mean_ = physics_.drag_coefficient;
  variance_ = std::max(s2 - tau2, 1e-12);  // prior() is the configured sigma until a flight is learned
  inconsistent_in_row_ = 0;
}

void DragLearning::reset() {
  start_over();
  counters_ = DragLearningCounters{};
}

DragPrior DragLearning::prior() const {
  if (!enabled() || counters_.flights_used == 0)
    return {physics_.drag_coefficient, physics_.drag_coefficient_sigma};
  const double tau = physics_.drag_coefficient_flight_sigma;
  return {mean_, std::sqrt(variance_ + tau * tau)};
}

void DragLearning::update(double cd, double variance) {
  const double tau = physics_.drag_coefficient_flight_sigma;
  const double gain = variance_ / (variance_ + tau * tau + variance);
  mean_ += gain * (cd - mean_);
  variance_ *= 1.0 - gain;
  ++counters_.flights_used;
}

DragLearning::Outcome DragLearning::add_flight(const DragPrior& posterior, const DragPrior& used_prior) {
  if (!enabled()) return Outcome::kDisabled;
  if (!(posterior.sigma > 0.0) || !(used_prior.sigma > 0.0) || !std::isfinite(posterior.mean) ||
      !std::isfinite(used_prior.mean)) {
    ++counters_.flights_uninformative;
    return Outcome::kUninformative;
  }
  // What the flight's data alone say: the posterior's information less the prior's.
  const double info_post = 1.0 / (posterior.sigma * posterior.sigma);
  const double info_prior = 1.0 / (used_prior.sigma * used_prior.sigma);
  const double info = info_post - info_prior;
  const double max_sigma = physics_.drag_learning_max_sigma;
  if (!(info > 1.0 / (max_sigma * max_sigma))) {
    ++counters_.flights_uninformative;
    return Outcome::kUninformative;
  }
  const double cd = (posterior.mean * info_post - used_prior.mean * info_prior) / info;
  const double variance = 1.0 / info;
  const double tau = physics_.drag_coefficient_flight_sigma;
  const double innovation = cd - mean_;
  if (innovation * innovation > kGate * (variance_ + tau * tau + variance)) {
    if (++inconsistent_in_row_ < kResetAfter) {
      ++counters_.flights_inconsistent;
      return Outcome::kInconsistent;
    }
    start_over();  // another ball: this flight is the first of it
    ++counters_.resets;
    update(cd, variance);
    return Outcome::kReset;
  }
  inconsistent_in_row_ = 0;
  update(cd, variance);
  return Outcome::kUsed;
}

std::string describe(const DragLearning& learning) {
  const DragPrior p = learning.prior();
  const DragLearningCounters& c = learning.counters();
  char text[160];
  if (!learning.enabled())
    std::snprintf(text, sizeof text, "Cd prior %.3f +- %.3f (learning off)", p.mean, p.sigma);
  else if (c.flights_used == 0)
    std::snprintf(text, sizeof text, "Cd prior %.3f +- %.3f (no flight learned yet)", p.mean, p.sigma);
  else
    std::snprintf(
        text, sizeof text,
        "Cd %.3f +- %.3f learned from %llu flight%s (%llu uninformative, %llu set aside, %llu restarts)",
        p.mean, p.sigma, static_cast<unsigned long long>(c.flights_used), c.flights_used == 1 ? "" : "s",
        static_cast<unsigned long long>(c.flights_uninformative),
        static_cast<unsigned long long>(c.flights_inconsistent), static_cast<unsigned long long>(c.resets));
  return text;
}

}  // namespace msl::trajectory_estimator
