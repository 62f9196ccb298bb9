// The supervisor state machine on a hand-made clock: start order, health gating, respawn backoff and its cap,
// required processes, and the SIGINT -> SIGTERM -> SIGKILL stop sequence in reverse dependency order.
#include <gtest/gtest.h>

#include <csignal>

#include "msl/launcher/supervisor.hpp"

namespace msl::launcher {
namespace {

using namespace std::chrono_literals;

ProcessSpec process(const std::string& name, std::vector<Dependency> deps = {}) {
  ProcessSpec p;
  p.name = name;
  p.executable = "/bin/" + name;
  p.depends_on = std::move(deps);
  p.stop_timeout_s = 2;
  p.kill_timeout_s = 1;
  return p;
}

Deployment deployment(std::vector<ProcessSpec> processes) {
  Deployment d;
  d.name = "test";
  d.processes = std::move(processes);
  for (auto& p : d.processes)
    for (auto& dep : p.depends_on)
      for (auto& q : d.processes)
        if (q.name == dep.name && dep.condition == Condition::kHealthy)
          q.health.enabled = true, q.health.node = q.name;
  return d;
}

// Drives a Supervisor like the runner does, giving pid 100 + start count to each start.
struct Harness {
  explicit Harness(Deployment d) : sup(std::move(d)) {}
  TimePoint t0{};
  TimePoint now{};
  Supervisor sup;
  int next_pid = 100;
  std::vector<std::string> log;  // "start a", "SIGINT a", ...
  bool report_at_once = true;    // a stuck process's report takes no time: its signal goes out at once

  std::vector<Action> step() {
    std::vector<Action> all;
    for (int round = 0; round < 10; ++round) {
      auto actions = sup.step(now);
      if (actions.empty()) break;
      for (const auto& a : actions) {
        const std::string& name = sup.deployment().processes[a.process].name;
        if (a.kind == Action::Kind::kStart) {
          log.push_back("start " + name);
          sup.on_started(a.process, next_pid++, now);
        } else {
          log.push_back(signal_name(a.signal) + " " + name);
          if (a.report_stuck && report_at_once) sup.on_signal_sent(a.process, a.signal, now);
        }
        all.push_back(a);
      }
    }
    return all;
  }
  void advance(Clock::duration d) {
    now += d;
    step();
  }
  int pid(std::size_t i) const { return sup.status()[i].pid; }
  ProcessState state(std::size_t i) const { return sup.status()[i].state; }
};

TEST(Supervisor, StartsInDependencyOrderAndStopsInReverse) {
  // GIVEN camera <- detector <- estimator (started conditions)
  Harness h(deployment(
      {process("estimator", {{"detector"}}), process("detector", {{"camera"}}), process("camera")}));
  // WHEN it steps once
  h.step();
  // THEN all three start at once, dependencies first
  EXPECT_EQ(h.log, (std::vector<std::string>{"start camera", "start detector", "start estimator"}));
  EXPECT_TRUE(h.sup.start_phase_done());

  // WHEN a stop is requested, only the process nothing depends on gets SIGINT
  h.log.clear();
  h.sup.request_stop(h.now, "test");
  h.step();
  EXPECT_EQ(h.log, (std::vector<std::string>{"SIGINT estimator"}));
  // and each exit releases the next one
  h.sup.on_exit(0, ExitStatus::exited(0), h.now);
  h.step();
  h.sup.on_exit(1, ExitStatus::killed(SIGINT), h.now);
  h.step();
  h.sup.on_exit(2, ExitStatus::exited(0), h.now);
  h.step();
  EXPECT_EQ(h.log, (std::vector<std::string>{"SIGINT estimator", "SIGINT detector", "SIGINT camera"}));
  EXPECT_TRUE(h.sup.finished());
  EXPECT_EQ(h.sup.exit_code(), 0) << h.sup.failures().front();
}

TEST(Supervisor, HealthyConditionWaitsForAnOkHeartbeat) {
  Harness h(deployment({process("counter"), process("camera", {{"counter", Condition::kHealthy}})}));
  h.step();
  EXPECT_EQ(h.log, (std::vector<std::string>{"start counter"}));
  EXPECT_EQ(h.state(1), ProcessState::kWaiting);
  EXPECT_EQ(h.sup.status()[1].detail, "waiting for counter healthy");
  h.advance(1s);
  h.sup.on_health(0, 1, "warming up", h.now);  // WARN is not healthy
  h.step();
  EXPECT_EQ(h.state(1), ProcessState::kWaiting);
  h.sup.on_health(0, 0, "counting", h.now);
  h.step();
  EXPECT_EQ(h.log, (std::vector<std::string>{"start counter", "start camera"}));
}

TEST(Supervisor, HealthTimeoutFailsTheDeployment) {
  auto d = deployment({process("counter"), process("camera", {{"counter", Condition::kHealthy}})});
  d.processes[0].health.timeout_s = 5;
  Harness h(d);
  h.step();
  ASSERT_TRUE(h.sup.next_deadline());
  EXPECT_EQ(*h.sup.next_deadline() - h.now, 5s);
  h.advance(4900ms);
  EXPECT_FALSE(h.sup.stopping());
  h.advance(100ms);
  EXPECT_TRUE(h.sup.stopping());
  ASSERT_EQ(h.sup.failures().size(), 1u);
  EXPECT_NE(h.sup.failures()[0].find("counter: not healthy within 5.0 s"), std::string::npos);
  EXPECT_EQ(h.state(1), ProcessState::kSkipped);
  EXPECT_EQ(h.log.back(), "SIGINT counter");
}

TEST(Supervisor, RespawnsWithExponentialBackoffUpToMaxRetries) {
  auto p = process("flaky");
  p.respawn = {RespawnPolicy::kOnFailure, 3, 0.5, 2.0, 1.5, 30.0};
  Harness h(deployment({p}));
  h.step();
  std::vector<double> delays;
  for (int crash = 0; crash < 3; ++crash) {
    h.advance(100ms);
    h.sup.on_exit(0, ExitStatus::killed(SIGKILL), h.now);
    h.step();
    ASSERT_EQ(h.state(0), ProcessState::kBackoff);
    const auto next = h.sup.status()[0].next_start_at;
    delays.push_back(std::chrono::duration<double>(next - h.now).count());
    // nothing happens a moment before the deadline; the respawn comes exactly at it
    h.now = next - 1ms;
    h.step();
    EXPECT_EQ(h.state(0), ProcessState::kBackoff);
    h.now = next;
    h.step();
    ASSERT_EQ(h.state(0), ProcessState::kRunning);
  }
  EXPECT_EQ(delays, (std::vector<double>{0.5, 1.0, 1.5}));  // 0.5, 1.0, then capped at 1.5
  EXPECT_EQ(h.sup.status()[0].starts, 4);
  // The 4th failure exceeds max_retries: a crash loop, reported and final.
  h.advance(100ms);
  h.sup.on_exit(0, ExitStatus::exited(3), h.now);
  h.step();
  EXPECT_EQ(h.state(0), ProcessState::kFailed);
  ASSERT_EQ(h.sup.failures().size(), 1u);
  EXPECT_NE(
      h.sup.failures()[0].find("flaky: crash loop: exit code 3 after 0.1 s, giving up after 3 respawns"),
      std::string::npos)
      << h.sup.failures()[0];
  EXPECT_TRUE(h.sup.finished());
  EXPECT_EQ(h.sup.exit_code(), 1);
}

TEST(Supervisor, LongRunResetsTheRetryCount) {
  auto p = process("flaky");
  p.respawn = {RespawnPolicy::kOnFailure, 1, 0.5, 2.0, 10.0, 10.0};
  Harness h(deployment({p}));
  h.step();
  for (int i = 0; i < 5; ++i) {  // each run lasts 11 s > reset_after_s: never a crash loop
    h.advance(11s);
    h.sup.on_exit(0, ExitStatus::exited(1), h.now);
    h.step();
    EXPECT_EQ(h.state(0), ProcessState::kBackoff);
    EXPECT_EQ(h.sup.status()[0].next_start_at - h.now, 500ms);
    h.advance(500ms);
  }
  EXPECT_TRUE(h.sup.failures().empty());
}

TEST(Supervisor, OnFailureDoesNotRespawnACleanExitButAlwaysDoes) {
  auto a = process("a");
  a.respawn.policy = RespawnPolicy::kOnFailure;
  auto b = process("b");
  b.respawn.policy = RespawnPolicy::kAlways;
  Harness h(deployment({a, b}));
  h.step();
  h.sup.on_exit(0, ExitStatus::exited(0), h.now);
  h.sup.on_exit(1, ExitStatus::exited(0), h.now);
  h.step();
  EXPECT_EQ(h.state(0), ProcessState::kExited);
  EXPECT_EQ(h.state(1), ProcessState::kBackoff);
}

TEST(Supervisor, ConfigurationErrorOfANodeIsNotRespawned) {
  auto node = process("camera_driver");
  node.respawn.policy = RespawnPolicy::kAlways;
  auto script = process("script");  // not an msl node: its exit code 2 means nothing special
  script.node_options = false;
  script.respawn.policy = RespawnPolicy::kOnFailure;
  Harness h(deployment({node, script}));
  h.step();
  h.sup.on_exit(0, ExitStatus::exited(kConfigurationErrorExit), h.now);
  h.sup.on_exit(1, ExitStatus::exited(kConfigurationErrorExit), h.now);
  h.step();
  EXPECT_EQ(h.state(0), ProcessState::kFailed);
  EXPECT_EQ(h.state(1), ProcessState::kBackoff);
  ASSERT_FALSE(h.sup.failures().empty());
  EXPECT_NE(h.sup.failures()[0].find("camera_driver: configuration error (exit code 2)"), std::string::npos)
      << h.sup.failures()[0];
}

TEST(Supervisor, RequiredProcessEndsTheDeployment) {
  auto rec = process("recorder");
  rec.required = true;
  Harness h(deployment({process("camera"), rec}));
  h.step();
  h.advance(1s);
  h.sup.on_exit(1, ExitStatus::exited(3), h.now);
  h.step();
  EXPECT_TRUE(h.sup.stopping());
  EXPECT_EQ(h.log.back(), "SIGINT camera");
  h.sup.on_exit(0, ExitStatus::exited(0), h.now);
  h.step();
  EXPECT_TRUE(h.sup.finished());
  ASSERT_EQ(h.sup.failures().size(), 1u);
  EXPECT_EQ(h.sup.failures()[0], "recorder: exit code 3 after 1.0 s");
}

TEST(Supervisor, EscalatesSigintToSigtermToSigkillOnTimeouts) {
  // GIVEN a process that ignores SIGINT and SIGTERM (stop 2 s, kill 1 s)
  Harness h(deployment({process("stubborn")}));
  h.step();
  h.sup.request_stop(h.now, "test");
  h.step();
  ASSERT_EQ(h.log.back(), "SIGINT stubborn");
  ASSERT_TRUE(h.sup.next_deadline());
  EXPECT_EQ(*h.sup.next_deadline() - h.now, 2s);
  h.advance(1999ms);
  EXPECT_EQ(h.log.back(), "SIGINT stubborn");
  // THEN what it does is recorded with the SIGTERM (the one stop signal that asks for it)
  h.now += 1ms;
  const auto sigterm = h.step();
  ASSERT_EQ(sigterm.size(), 1u);
  EXPECT_EQ(h.log.back(), "SIGTERM stubborn");
  EXPECT_TRUE(sigterm[0].report_stuck);
  EXPECT_EQ(*h.sup.next_deadline() - h.now, 1s);
  h.now += 1s;
  const auto sigkill = h.step();
  ASSERT_EQ(sigkill.size(), 1u);
  EXPECT_EQ(h.log.back(), "SIGKILL stubborn");
  EXPECT_FALSE(sigkill[0].report_stuck);
  EXPECT_FALSE(h.sup.next_deadline());  // nothing after SIGKILL
  h.sup.on_exit(0, ExitStatus::killed(SIGKILL), h.now);
  h.step();
  EXPECT_TRUE(h.sup.finished());
  ASSERT_EQ(h.sup.failures().size(), 1u);
  EXPECT_EQ(h.sup.failures()[0],
            "stubborn: ignored SIGINT for 2.0 s and SIGTERM for 1.0 s; ended by SIGKILL");
  EXPECT_EQ(h.sup.exit_code(), 1);
}

// A process that ignored its SIGINT for stop_timeout_s (2 s): its SIGTERM decided, the runner's report of
// what it does under way.
void until_stuck_report(Harness& h) {
  h.report_at_once = false;
  h.step();
  h.sup.request_stop(h.now, "test");
  h.step();
  h.now += 2s;
  ASSERT_TRUE(h.step().at(0).report_stuck);
}

TEST(Supervisor, TheSigtermTimerStartsWhenTheRunnerSendsIt) {
  // GIVEN a process that ignores SIGINT (stop 2 s, kill 1 s), whose threads the runner records for 1.4 s
  Harness h(deployment({process("stubborn")}));
  until_stuck_report(h);
  // ... however long that takes, nothing escalates before the SIGTERM went out
  EXPECT_FALSE(h.sup.next_deadline());
  h.advance(1400ms);
  EXPECT_EQ(h.log.back(), "SIGTERM stubborn");
  h.sup.on_signal_sent(0, SIGTERM, h.now);
  // THEN SIGKILL comes kill_timeout_s after the SIGTERM went out, and the failure says how long SIGINT was
  // ignored in truth
  EXPECT_EQ(*h.sup.next_deadline() - h.now, 1s);
  h.advance(1s);
  EXPECT_EQ(h.log.back(), "SIGKILL stubborn");
  h.sup.on_exit(0, ExitStatus::killed(SIGKILL), h.now);
  h.step();
  ASSERT_EQ(h.sup.failures().size(), 1u);
  EXPECT_EQ(h.sup.failures()[0],
            "stubborn: ignored SIGINT for 3.4 s and SIGTERM for 1.0 s; ended by SIGKILL");
  // A late report of a signal that is not the last one sent changes nothing.
  h.sup.on_signal_sent(0, SIGTERM, h.now + 5s);
  EXPECT_EQ(h.sup.failures()[0],
            "stubborn: ignored SIGINT for 3.4 s and SIGTERM for 1.0 s; ended by SIGKILL");
}

TEST(Supervisor, ASecondStopRequestDoesNotWaitForAReport) {
  Harness h(deployment({process("stubborn")}));
  until_stuck_report(h);
  h.now += 100ms;
  h.sup.escalate(h.now);
  h.step();
  EXPECT_EQ(h.log.back(), "SIGKILL stubborn");
}

TEST(Supervisor, StoppedBySigtermIsNotClean) {
  Harness h(deployment({process("slow")}));
  h.step();
  h.sup.request_stop(h.now, "test");
  h.step();
  h.advance(2s);
  ASSERT_EQ(h.log.back(), "SIGTERM slow");
  h.sup.on_exit(0, ExitStatus::killed(SIGTERM), h.now);
  h.step();
  ASSERT_EQ(h.sup.failures().size(), 1u);
  EXPECT_EQ(h.sup.failures()[0], "slow: ignored SIGINT for 2.0 s; ended by SIGTERM");
}

TEST(Supervisor, NonZeroExitAfterSigintIsAFailure) {
  Harness h(deployment({process("a")}));
  h.step();
  h.sup.request_stop(h.now, "test");
  h.step();
  h.sup.on_exit(0, ExitStatus::exited(1), h.now);
  h.step();
  ASSERT_EQ(h.sup.failures().size(), 1u);
  EXPECT_EQ(h.sup.failures()[0], "a: exit code 1 while stopping");
}

TEST(Supervisor, SecondStopRequestEscalatesImmediatelyAndIgnoresOrder) {
  Harness h(deployment({process("base"), process("top", {{"base"}})}));
  h.step();
  h.sup.request_stop(h.now, "SIGINT");
  h.step();
  EXPECT_EQ(h.log.back(), "SIGINT top");
  h.advance(100ms);
  h.sup.escalate(h.now);
  const auto actions = h.step();
  EXPECT_EQ(h.log, (std::vector<std::string>{"start base", "start top", "SIGINT top", "SIGTERM top",
                                             "SIGINT base"}));
  // The user hurries: no time is spent recording what top was doing.
  for (const auto& a : actions) EXPECT_FALSE(a.report_stuck);
}

TEST(Supervisor, StopCancelsPendingRespawnAndSkipsWaitingProcesses) {
  auto a = process("a");
  a.respawn.policy = RespawnPolicy::kOnFailure;
  Harness h(deployment({a, process("b", {{"a", Condition::kHealthy}})}));
  h.step();
  h.sup.on_exit(0, ExitStatus::exited(1), h.now);
  h.step();
  ASSERT_EQ(h.state(0), ProcessState::kBackoff);
  h.sup.request_stop(h.now, "test");
  h.step();
  EXPECT_EQ(h.state(0), ProcessState::kFailed);  // the crash is not hidden by the stop
  EXPECT_EQ(h.state(1), ProcessState::kSkipped);
  EXPECT_TRUE(h.sup.finished());
  ASSERT_EQ(h.sup.failures().size(), 1u);
  EXPECT_EQ(h.sup.failures()[0], "a: exit code 1; respawn cancelled by the stop");
}

TEST(Supervisor, FailedDependencySkipsDependent) {
  Harness h(deployment({process("setup"), process("main", {{"setup", Condition::kCompleted}})}));
  h.step();
  EXPECT_EQ(h.state(1), ProcessState::kWaiting);
  h.sup.on_exit(0, ExitStatus::exited(1), h.now);
  h.step();
  EXPECT_EQ(h.state(1), ProcessState::kSkipped);
  EXPECT_TRUE(h.sup.finished());
  EXPECT_EQ(h.sup.failures().size(), 2u);
}

TEST(Supervisor, CompletedConditionStartsAfterCleanExit) {
  Harness h(deployment({process("setup"), process("main", {{"setup", Condition::kCompleted}})}));
  h.step();
  h.sup.on_exit(0, ExitStatus::exited(0), h.now);
  h.step();
  EXPECT_EQ(h.log, (std::vector<std::string>{"start setup", "start main"}));
}

TEST(Supervisor, StartFailureIsFinal) {
  auto a = process("a");
  a.respawn.policy = RespawnPolicy::kAlways;
  a.required = true;
  Harness h(deployment({a}));
  ASSERT_EQ(h.sup.step(h.now).size(), 1u);
  h.sup.on_start_failed(0, "exec /bin/a: No such file or directory", h.now);
  h.step();
  EXPECT_TRUE(h.sup.finished());
  EXPECT_EQ(h.sup.failures()[0], "a: cannot start: exec /bin/a: No such file or directory");
}

TEST(Supervisor, RespawnDelay) {
  RespawnSpec r;
  r.delay_s = 0.25;
  r.backoff = 2;
  r.max_delay_s = 1;
  EXPECT_DOUBLE_EQ(respawn_delay_s(r, 1), 0.25);
  EXPECT_DOUBLE_EQ(respawn_delay_s(r, 2), 0.5);
  EXPECT_DOUBLE_EQ(respawn_delay_s(r, 3), 1.0);
  EXPECT_DOUBLE_EQ(respawn_delay_s(r, 10), 1.0);
}

}  // namespace
}  // namespace msl::launcher
