// Command lines and environments given to children, durations, output line splitting, and the status table.
#include <gtest/gtest.h>

#include "msl/launcher/command.hpp"
#include "msl/launcher/output.hpp"
#include "msl/launcher/status_table.hpp"

namespace msl::launcher {
namespace {

TEST(Command, PassesDomainNamespaceConfigParamsThenArgs) {
  Deployment d;
  d.ns = "/robot1";
  d.domain_id = 73;
  d.env = {{"A", "global"}, {"B", "global"}};
  ProcessSpec p;
  p.name = "det";
  p.resolved_executable = "/bin/det";
  p.config = "/cfg/det.yaml";
  p.params = {{"rate_hz", "30"}};
  p.args = {"--set", "rate_hz=10"};
  p.env = {{"B", "process"}};
  const Command c = build_command(d, p);
  EXPECT_EQ(c.argv, (std::vector<std::string>{"/bin/det", "--config", "/cfg/det.yaml", "--set",
                                              "node.domain_id=73", "--set", "node.namespace=/robot1", "--set",
                                              "rate_hz=30", "--set", "rate_hz=10"}));
  EXPECT_EQ(c.env.at("ROS_DOMAIN_ID"), "73");
  EXPECT_EQ(c.env.at("A"), "global");
  EXPECT_EQ(c.env.at("B"), "process");
  EXPECT_EQ(c.env.count("FASTRTPS_DEFAULT_PROFILES_FILE"), 0u);

  d.dds_profile = "/dds/p.xml";
  p.node_options = false;
  const Command c2 = build_command(d, p);
  EXPECT_EQ(c2.argv.size(), 7u);  // no node.* for a non-msl program
  EXPECT_EQ(c2.env.at("FASTRTPS_DEFAULT_PROFILES_FILE"), "/dds/p.xml");
  EXPECT_EQ(c2.env.at("ROS_DOMAIN_ID"), "73");
}

TEST(Command, ParseDuration) {
  EXPECT_EQ(parse_duration("10s"), 10.0);
  EXPECT_EQ(parse_duration("500ms"), 0.5);
  EXPECT_EQ(parse_duration("2m"), 120.0);
  EXPECT_EQ(parse_duration("1h"), 3600.0);
  EXPECT_EQ(parse_duration("1.5"), 1.5);
  EXPECT_FALSE(parse_duration("ten"));
  EXPECT_FALSE(parse_duration("10x"));
  EXPECT_FALSE(parse_duration("-1s"));
}

TEST(Command, ShellQuote) {
  EXPECT_EQ(shell_quote({"/bin/a", "--set", "k=v", "two words", "it's"}),
            "/bin/a --set k=v 'two words' 'it'\\''s'");
}

TEST(Output, SplitsLinesAcrossReads) {
  LineSplitter s;
  EXPECT_EQ(s.feed("ab", 2), std::vector<std::string>{});
  EXPECT_EQ(s.feed("c\r\nd\n\ne", 7), (std::vector<std::string>{"abc", "d", ""}));
  EXPECT_EQ(s.finish(), std::vector<std::string>{"e"});
  EXPECT_EQ(s.finish(), std::vector<std::string>{});
}

TEST(Output, CutsOverlongLines) {
  LineSplitter s(4);
  EXPECT_EQ(s.feed("abcdefghi\n", 10), (std::vector<std::string>{"abcd", "efgh", "i"}));
}

TEST(Output, Prefix) {
  EXPECT_EQ(line_prefix("cam", 6, 0, false), "[cam]    ");
  EXPECT_EQ(line_prefix("cam", 6, 1, true), "\033[32m[cam]   \033[0m ");
}

TEST(StatusTable, ShowsStatePidRestartsAndHealth) {
  Deployment d;
  d.name = "t";
  ProcessSpec a;
  a.name = "counter";
  a.health.enabled = true;
  a.health.node = "counter";
  a.respawn.policy = RespawnPolicy::kOnFailure;
  ProcessSpec b;
  b.name = "camera";
  b.depends_on = {{"counter", Condition::kHealthy}};
  d.processes = {a, b};
  Supervisor sup(d);
  TimePoint t{};
  sup.step(t);
  sup.on_started(0, 4242, t);
  sup.on_exit(0, ExitStatus::killed(9), t + std::chrono::seconds(1));
  sup.step(t + std::chrono::seconds(2));
  sup.on_started(0, 4243, t + std::chrono::seconds(2));
  sup.on_health(0, 0, "ok", t + std::chrono::seconds(3));
  const std::string table = format_status_table(sup, t + std::chrono::milliseconds(3500));
  EXPECT_NE(table.find("NAME     STATE    PID   UPTIME  RESTARTS  HEALTH       DETAIL"), std::string::npos)
      << table;
  EXPECT_NE(table.find("counter  running  4243  1.5s    1         OK 0.5s ago"), std::string::npos) << table;
  EXPECT_NE(table.find("camera   waiting  -     -       0         -            waiting for counter healthy"),
            std::string::npos)
      << table;
}

}  // namespace
}  // namespace msl::launcher
