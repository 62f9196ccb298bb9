// ParameterSet: defaults kept, values applied, every bad input rejected with source, line and key.
#include <gtest/gtest.h>

#include "msl/common/params.hpp"

namespace {

struct Example {
  double rate_hz = 30.0;
  int count = 3;
  bool enabled = false;
  std::string mode = "fast";
  std::vector<double> intrinsics{554.0, 554.0, 320.0, 240.0};
  std::uint32_t depth = 10;
  std::string name = "camera";
};

class ParamsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    set.declare("rate_hz", &e.rate_hz, "rate [Hz]").range(0.1, 1000);
    set.declare("count", &e.count, "count").range(0, 10);
    set.declare("enabled", &e.enabled, "switch");
    set.declare("mode", &e.mode, "mode").choices({"fast", "slow"});
    set.declare("camera.intrinsics", &e.intrinsics, "fx fy cx cy [px]").size(4);
    set.declare("queue.depth", &e.depth, "history depth").range(1, 1000);
    set.declare("name", &e.name, "a free text");
  }
  std::string error_of(const std::string& yaml) {
    try {
      set.load_string(yaml, "cfg.yaml");
    } catch (const msl::params::ParameterError& err) {
      return err.what();
    }
    return "";
  }
  Example e;
  msl::params::ParameterSet set{"example"};
};

TEST_F(ParamsTest, DefaultsStayWhenNothingIsSet) {
  set.load_string("", "empty.yaml");
  EXPECT_DOUBLE_EQ(e.rate_hz, 30.0);
  EXPECT_EQ(e.count, 3);
  EXPECT_EQ(e.mode, "fast");
}

TEST_F(ParamsTest, NestedMapsAndOverridesApply) {
  set.load_string("rate_hz: 60\ncamera:\n  intrinsics: [500, 501, 319.5, 239.5]\nqueue:\n  depth: 5\n",
                  "cfg.yaml");
  set.apply_override("count=7");
  set.apply_override("enabled=true");
  EXPECT_DOUBLE_EQ(e.rate_hz, 60.0);
  EXPECT_DOUBLE_EQ(e.intrinsics[1], 501.0);
  EXPECT_EQ(e.depth, 5u);
  EXPECT_EQ(e.count, 7);
  EXPECT_TRUE(e.enabled);
}

TEST_F(ParamsTest, ErrorsNameSourceLineAndKey) {
  EXPECT_EQ(error_of("rate_hz: 1\ncount: 2\nbogus: 3\n"),
            "cfg.yaml:3: example: key 'bogus': unknown key (see --help for the parameters of example)");
  EXPECT_EQ(error_of("rate_hz: 1\ncount: many\n"),
            "cfg.yaml:2: example: key 'count': expected int, got 'many'");
  EXPECT_EQ(error_of("count: 2.5\n"), "cfg.yaml:1: example: key 'count': expected int, got '2.5'");
  EXPECT_EQ(error_of("queue:\n  depth: 0\n"),
            "cfg.yaml:2: example: key 'queue.depth': value 0 outside [1, 1000]");
  EXPECT_EQ(error_of("mode: medium\n"),
            "cfg.yaml:1: example: key 'mode': 'medium' is not one of: fast, slow");
  EXPECT_EQ(error_of("camera:\n  intrinsics: [1, 2, 3]\n"),
            "cfg.yaml:2: example: key 'camera.intrinsics': expected 4 elements, got 3");
  EXPECT_EQ(error_of("rate_hz: .nan\n"), "cfg.yaml:1: example: key 'rate_hz': value is not finite");
  EXPECT_NE(error_of("rate_hz: [1, 2\n").find("cfg.yaml:2: example: malformed YAML"), std::string::npos);
  EXPECT_EQ(error_of("- 1\n- 2\n"), "cfg.yaml:1: example: expected a map of parameters");
}

TEST_F(ParamsTest, EmptyOverrideIsTheEmptyString) {
  set.apply_override("name=");  // a launcher variable left empty
  EXPECT_EQ(e.name, "");
  EXPECT_THROW(set.apply_override("count="), msl::params::ParameterError);  // not a number
}

TEST_F(ParamsTest, LargeIntegersAreExact) {
  std::int64_t time_zero_ns = 0;
  set.declare("time_zero_ns", &time_zero_ns, "time zero [ns]");
  set.apply_override("time_zero_ns=1765700000123456789");
  EXPECT_EQ(time_zero_ns, 1765700000123456789LL);
  EXPECT_NE(set.dump().find("time_zero_ns: 1765700000123456789"), std::string::npos) << set.dump();
  EXPECT_EQ(error_of("queue:\n  depth: -1\n"),
            "cfg.yaml:2: example: key 'queue.depth': value -1 does not fit uint32");
  EXPECT_EQ(error_of("count: 1e3\n"), "cfg.yaml:1: example: key 'count': expected int, got '1e3'");
}

TEST_F(ParamsTest, RequiredParameterMustBeSet) {
  std::string calibration;
  set.declare("calibration_file", &calibration, "camera calibration").required();
  EXPECT_THROW(set.check_required(), msl::params::ParameterError);
  set.apply_override("calibration_file=/tmp/cam.yaml");
  EXPECT_NO_THROW(set.check_required());
}

TEST_F(ParamsTest, OverrideErrorsNameTheOverride) {
  try {
    set.apply_override("rate_hz=0");
    FAIL() << "accepted";
  } catch (const msl::params::ParameterError& err) {
    EXPECT_STREQ(err.what(), "--set rate_hz=0: example: key 'rate_hz': value 0 outside [0.1, 1000]");
  }
  EXPECT_THROW(set.apply_override("nokey"), msl::params::ParameterError);
  EXPECT_THROW(set.apply_override("unknown=1"), msl::params::ParameterError);
}

TEST_F(ParamsTest, HelpListsEveryParameterWithDefault) {
  const std::string help = set.help();
  EXPECT_NE(help.find("rate_hz (double, default 30, range [0.1, 1000])"), std::string::npos) << help;
  EXPECT_NE(help.find("camera.intrinsics (list of double, default [554, 554, 320, 240], 4 elements)"),
            std::string::npos)
      << help;
  EXPECT_NE(help.find("mode (string, default \"fast\", one of: fast, slow)"), std::string::npos) << help;
}

}  // namespace
