// Deployment parsing and validation: every error names file, line and key.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "msl/launcher/command.hpp"
#include "msl/launcher/deployment.hpp"
#include "msl/launcher/variables.hpp"

namespace msl::launcher {
namespace {

LoadResult parse(const std::string& yaml, LoadOptions options = {}) {
  return parse_deployment(yaml, "dep.yaml", "/deploy", options);
}

std::string all(const std::vector<Diagnostic>& errors) {
  std::string out;
  for (const auto& e : errors) out += e.text() + "\n";
  return out;
}

TEST(Deployment, ParsesEveryField) {
  const auto r = parse(R"(name: sim
namespace: /robot1
domain_id: 7
dds_profile: ../dds/profile.xml
environment: {A: "1"}
log_dir: /tmp/logs
processes:
  - name: cam
    executable: msl_camera_driver
    args: [--verbose]
    config: ../camera_driver.yaml
    params: {rate_hz: 30, roi: {width: 640}, list: [1, 2]}
    env: {B: two}
    working_dir: /tmp
    respawn: {policy: on-failure, max_retries: 3, delay_s: 0.2, backoff: 3, max_delay_s: 5, reset_after_s: 9}
    required: true
    stop_timeout_s: 2
    kill_timeout_s: 1
    health: {node: camera_driver, timeout_s: 12}
  - name: det
    executable: ./bin/det
    depends_on: [{name: cam, condition: healthy}]
    node_options: false
)");
  ASSERT_TRUE(r.errors.empty()) << all(r.errors);
  const Deployment& d = r.deployment;
  EXPECT_EQ(d.name, "sim");
  EXPECT_EQ(d.ns, "/robot1");
  EXPECT_EQ(d.domain_id, 7);
  EXPECT_EQ(d.dds_profile, "/dds/profile.xml");
  EXPECT_EQ(d.env.at("A"), "1");
  ASSERT_EQ(d.processes.size(), 2u);
  const ProcessSpec& cam = d.processes[0];
  EXPECT_EQ(cam.line, 8);
  EXPECT_EQ(cam.key_lines.at("executable"), 9);
  EXPECT_EQ(cam.config, "/camera_driver.yaml");
  ASSERT_EQ(cam.params.size(), 3u);
  EXPECT_EQ(cam.params[0], std::make_pair(std::string("rate_hz"), std::string("30")));
  EXPECT_EQ(cam.params[1], std::make_pair(std::string("roi.width"), std::string("640")));
  EXPECT_EQ(cam.params[2], std::make_pair(std::string("list"), std::string("[1, 2]")));
  EXPECT_EQ(cam.respawn.policy, RespawnPolicy::kOnFailure);
  EXPECT_EQ(cam.respawn.max_retries, 3);
  EXPECT_DOUBLE_EQ(cam.respawn.delay_s, 0.2);
  EXPECT_DOUBLE_EQ(cam.respawn.backoff, 3);
  EXPECT_DOUBLE_EQ(cam.respawn.max_delay_s, 5);
  EXPECT_DOUBLE_EQ(cam.respawn.reset_after_s, 9);
  EXPECT_TRUE(cam.required);
  EXPECT_DOUBLE_EQ(cam.stop_timeout_s, 2);
  EXPECT_DOUBLE_EQ(cam.kill_timeout_s, 1);
  EXPECT_TRUE(cam.health.enabled);
  EXPECT_EQ(cam.health.node, "camera_driver");
  const ProcessSpec& det = d.processes[1];
  EXPECT_EQ(det.executable, "/deploy/bin/det");  // paths are relative to the deployment file
  ASSERT_EQ(det.depends_on.size(), 1u);
  EXPECT_EQ(det.depends_on[0].condition, Condition::kHealthy);
  EXPECT_FALSE(det.node_options);
  EXPECT_FALSE(det.health.enabled);
}

TEST(Deployment, HealthyDependencyEnablesHealthCheckWithProcessName) {
  const auto r = parse(R"(name: x
processes:
  - {name: a, executable: a}
  - {name: b, executable: b, depends_on: {a: healthy}}
)");
  ASSERT_TRUE(r.errors.empty()) << all(r.errors);
  EXPECT_TRUE(r.deployment.processes[0].health.enabled);
  EXPECT_EQ(r.deployment.processes[0].health.node, "a");
}

TEST(Deployment, UnknownKeyHasLineAndSuggestion) {
  const auto r = parse(R"(name: x
processes:
  - name: a
    executable: a
    depend_on: [b]
)");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].line, 5);
  EXPECT_EQ(r.errors[0].text(),
            "dep.yaml:5: key 'processes.a.depend_on': unknown key; did you mean 'depends_on'?");
}

TEST(Deployment, DuplicateNameNamesBothLines) {
  const auto r = parse(R"(name: x
processes:
  - name: a
    executable: a
  - name: a
    executable: b
)");
  ASSERT_EQ(r.errors.size(), 1u) << all(r.errors);
  EXPECT_EQ(r.errors[0].text(),
            "dep.yaml:5: key 'processes.a.name': duplicate process name 'a' (first defined at line 3)");
}

TEST(Deployment, CycleIsReportedWithItsPath) {
  const auto r = parse(R"(name: x
processes:
  - name: a
    executable: a
    depends_on: [c]
  - name: b
    executable: b
    depends_on: [a]
  - name: c
    executable: c
    depends_on: [b]
)");
  ASSERT_EQ(r.errors.size(), 1u) << all(r.errors);
  EXPECT_EQ(r.errors[0].line, 8);  // the edge that closes the cycle
  EXPECT_NE(r.errors[0].message.find("dependency cycle: a -> c -> b -> a"), std::string::npos)
      << r.errors[0].text();
}

TEST(Deployment, UnknownDependencySelfDependencyAndBadCondition) {
  const auto r = parse(R"(name: x
processes:
  - name: camera
    executable: a
    depends_on: [camera]
  - name: b
    executable: b
    depends_on: [{name: camra}, {name: camera, condition: ready}]
)");
  ASSERT_EQ(r.errors.size(), 3u) << all(r.errors);
  EXPECT_EQ(r.errors[0].line, 5);
  EXPECT_NE(r.errors[0].message.find("depends on itself"), std::string::npos);
  EXPECT_NE(all(r.errors).find("unknown process 'camra'; did you mean 'camera'?"), std::string::npos)
      << all(r.errors);
  EXPECT_NE(all(r.errors).find("condition 'ready' is not one of"), std::string::npos);
}

TEST(Deployment, WrongTypesAndRangesAndMissingKeys) {
  const auto r = parse(R"(name: x
domain_id: 300
processes:
  - name: a
    stop_timeout_s: soon
    respawn: sometimes
    required: maybe
    args: --x
)");
  const std::string text = all(r.errors);
  EXPECT_EQ(r.errors.size(), 6u) << text;
  EXPECT_NE(text.find("dep.yaml:2: key 'domain_id': value 300 outside [0, 232]"), std::string::npos) << text;
  EXPECT_NE(text.find("dep.yaml:4: key 'processes.a.executable': missing (required)"), std::string::npos)
      << text;
  EXPECT_NE(text.find("dep.yaml:5: key 'processes.a.stop_timeout_s': expected a number, got 'soon'"),
            std::string::npos);
  EXPECT_NE(text.find("dep.yaml:6: key 'processes.a.respawn': 'sometimes' is not one of"), std::string::npos);
  EXPECT_NE(text.find("dep.yaml:7: key 'processes.a.required': expected true or false"), std::string::npos);
  EXPECT_NE(text.find("dep.yaml:8: key 'processes.a.args': expected a sequence"), std::string::npos);
}

TEST(Deployment, YamlSyntaxErrorHasLine) {
  const auto r = parse("name: x\nprocesses:\n  - name: [a\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_GE(r.errors[0].line, 3);
  EXPECT_NE(r.errors[0].message.find("YAML syntax error"), std::string::npos);
}

TEST(Deployment, VariablesFromSetEnvironmentAndDefaults) {
  LoadOptions o;
  o.overrides = {{"DATA", "/set"}, {"domain_id", "72"}, {"namespace", "/r2"}};
  o.getenv = [](const std::string& n) -> std::optional<std::string> {
    if (n == "DATA" || n == "RATE") return "env-" + n;
    return std::nullopt;
  };
  const auto r = parse(R"(name: x
domain_id: 3
variables: {RATE: "10", MODE: fast}
processes:
  - name: a
    executable: a
    args: ["${DATA}", "${RATE}", "${MODE}", "${MISSING:-dflt}", "$$HOME", "${DEPLOYMENT_DIR}"]
)",
                       o);
  ASSERT_TRUE(r.errors.empty()) << all(r.errors);
  EXPECT_EQ(r.deployment.domain_id, 72);  // --set of a global key overrides the file
  EXPECT_EQ(r.deployment.ns, "/r2");
  EXPECT_EQ(r.deployment.processes[0].args,
            (std::vector<std::string>{"/set", "env-RATE", "fast", "dflt", "$HOME", "/deploy"}));
  EXPECT_EQ(r.deployment.variables.at("RATE"), "env-RATE");
}

TEST(Deployment, UndefinedAndRequiredVariablesAreErrorsWithLine) {
  const auto r = parse(R"(name: x
processes:
  - name: a
    executable: a
    args: ["${NOPE}"]
    working_dir: ${DATASET:?give --set DATASET=/path}
)");
  ASSERT_EQ(r.errors.size(), 2u) << all(r.errors);
  EXPECT_EQ(r.errors[0].line, 5);
  EXPECT_NE(r.errors[0].message.find("undefined variable ${NOPE}"), std::string::npos);
  EXPECT_EQ(r.errors[1].line, 6);
  EXPECT_NE(r.errors[1].message.find("give --set DATASET=/path"), std::string::npos);
}

TEST(Deployment, BadSetOverrideNamesTheCommandLine) {
  LoadOptions o;
  o.overrides = {{"domain_id", "abc"}};
  const auto r = parse("name: x\nprocesses: [{name: a, executable: a}]\n", o);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].text(), "--set: key 'domain_id': expected a number, got 'abc'");
}

TEST(Deployment, StartOrderPutsDependenciesFirstAndKeepsFileOrder) {
  const auto r = parse(R"(name: x
processes:
  - {name: estimator, executable: e, depends_on: [detector, fuser]}
  - {name: detector, executable: d, depends_on: [camera]}
  - {name: camera, executable: c}
  - {name: fuser, executable: f}
  - {name: recorder, executable: r}
)");
  ASSERT_TRUE(r.errors.empty()) << all(r.errors);
  std::vector<std::string> names;
  for (auto i : start_order(r.deployment)) names.push_back(r.deployment.processes[i].name);
  EXPECT_EQ(names, (std::vector<std::string>{"camera", "detector", "fuser", "estimator", "recorder"}));
}

class ValidateEnvironment : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("msl_launch_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_ / "bin");
    std::ofstream(dir_ / "bin" / "tool") << "#!/bin/sh\n";
    ::chmod((dir_ / "bin" / "tool").c_str(), 0755);
    std::ofstream(dir_ / "bin" / "not_executable") << "x";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(ValidateEnvironment, ResolvesNamesAndReportsMissingFilesWithLines) {
  auto r = parse_deployment(R"(name: x
processes:
  - name: ok
    executable: tool
  - name: missing
    executable: msl_ball_detector
  - name: path
    executable: bin/not_executable
    config: nothere.yaml
    working_dir: nodir
)",
                            "dep.yaml", dir_.string(), {});
  ASSERT_TRUE(r.errors.empty()) << all(r.errors);
  ExecutableSearch search;
  search.dirs = {(dir_ / "bin").string()};
  search.use_path = false;
  const auto errors = validate_environment(r.deployment, search);
  EXPECT_EQ(r.deployment.processes[0].resolved_executable, (dir_ / "bin" / "tool").string());
  ASSERT_EQ(errors.size(), 4u) << all(errors);
  EXPECT_EQ(errors[0].text(),
            "dep.yaml:6: key 'processes.missing.executable': executable 'msl_ball_detector' not "
            "found (looked in " +
                (dir_ / "bin").string() + ")");
  EXPECT_EQ(errors[1].line, 8);
  EXPECT_NE(errors[1].message.find("is not an executable file"), std::string::npos);
  EXPECT_EQ(errors[2].line, 9);
  EXPECT_EQ(errors[3].line, 10);
}

TEST(Variables, Syntax) {
  auto lookup = [](const std::string& n) -> std::optional<std::string> {
    if (n == "A") return std::string("1");
    if (n == "EMPTY") return std::string();
    return std::nullopt;
  };
  EXPECT_EQ(substitute("x${A}y", lookup).text, "x1y");
  EXPECT_EQ(substitute("${EMPTY:-d}", lookup).text, "d");
  EXPECT_EQ(substitute("$A and $$ and $", lookup).text, "$A and $ and $");
  EXPECT_NE(substitute("${A", lookup).error, "");
  EXPECT_NE(substitute("${A:+x}", lookup).error, "");
  EXPECT_NE(substitute("${1A}", lookup).error, "");
  EXPECT_NE(substitute("${EMPTY:?needed}", lookup).error.find("needed"), std::string::npos);
  EXPECT_NE(substitute("${A:}", lookup).error.find("unsupported"), std::string::npos);  // was a throw (fuzz)
}

TEST(Deployment, SecuritySectionReachesEveryProcessAsTheSros2Environment) {
  // GIVEN a deployment with a security section (keystore relative to the file).
  const auto r = parse(R"(name: s
security: {keystore: keys, strategy: Enforce}
processes:
  - {name: a, executable: /bin/true}
)");
  ASSERT_TRUE(r.errors.empty()) << r.errors.front().text();
  EXPECT_TRUE(r.deployment.security.enabled);
  EXPECT_EQ(r.deployment.security.keystore, "/deploy/keys");
  // THEN every process gets ROS_SECURITY_ENABLE, _KEYSTORE and _STRATEGY.
  const Command c = build_command(r.deployment, r.deployment.processes[0]);
  EXPECT_EQ(c.env.at("ROS_SECURITY_ENABLE"), "true");
  EXPECT_EQ(c.env.at("ROS_SECURITY_KEYSTORE"), "/deploy/keys");
  EXPECT_EQ(c.env.at("ROS_SECURITY_STRATEGY"), "Enforce");
  // AND `enable: false` turns it off; a bad strategy and a missing keystore are named with their lines.
  const auto off =
      parse("name: s\nsecurity: {enable: false}\nprocesses:\n  - {name: a, executable: /bin/true}\n");
  ASSERT_TRUE(off.errors.empty()) << off.errors.front().text();
  EXPECT_EQ(build_command(off.deployment, off.deployment.processes[0]).env.count("ROS_SECURITY_ENABLE"), 0u);
  const auto bad =
      parse("name: s\nsecurity:\n  strategy: enforce\nprocesses:\n  - {name: a, executable: /bin/true}\n");
  ASSERT_EQ(bad.errors.size(), 2u);
  EXPECT_EQ(bad.errors[0].text(),
            "dep.yaml:2: key 'security.keystore': missing (required): the keystore made by msl-keystore");
  EXPECT_EQ(bad.errors[1].text(),
            "dep.yaml:3: key 'security.strategy': 'enforce': expected Enforce or Permissive");
}

}  // namespace
}  // namespace msl::launcher
