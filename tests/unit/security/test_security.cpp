// The SROS2-style keystore: creating it and its enclaves, and the start-up checks that name the bad file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "msl/security/keystore.hpp"
#include "msl/security/security.hpp"

namespace fs = std::filesystem;
namespace sec = msl::security;

namespace {

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The error check_enclave gives, "" when the enclave is usable.
std::string problem(const fs::path& keystore, const std::string& enclave,
                    std::time_t now = std::time(nullptr)) {
  try {
    sec::check_enclave(sec::enclave_files(keystore.string(), enclave), now);
  } catch (const sec::SecurityError& e) {
    return e.what();
  }
  return "";
}

const sec::EnclavePermissions kCamera{{"rt/robot7/camera/image_raw", "rt/robot7/diagnostics"}, {}};

}  // namespace

TEST(Keystore, Sros2LayoutAndAUsableEnclave) {
  // GIVEN a new keystore and one enclave.
  const fs::path ks = fresh("msl_keystore_layout");
  sec::create_keystore(ks.string());
  sec::create_enclave(ks.string(), "/robot7/camera_driver", kCamera);
  // THEN it has SROS2's layout: one CA as identity and permissions CA, the governance, the enclave's files.
  for (const char* f : {"public/ca.cert.pem", "public/identity_ca.cert.pem", "public/permissions_ca.cert.pem",
                        "private/ca.key.pem", "private/identity_ca.key.pem", "private/permissions_ca.key.pem",
                        "enclaves/governance.xml", "enclaves/governance.p7s"})
    EXPECT_TRUE(fs::exists(ks / f)) << f;
  EXPECT_TRUE(fs::is_symlink(ks / "public/identity_ca.cert.pem"));
  const fs::path e = ks / "enclaves/robot7/camera_driver";
  for (const char* f : {"cert.pem", "key.pem", "identity_ca.cert.pem", "permissions_ca.cert.pem",
                        "governance.p7s", "permissions.xml", "permissions.p7s"})
    EXPECT_TRUE(fs::exists(e / f)) << f;
  EXPECT_EQ(fs::status(e / "key.pem").permissions() & fs::perms::others_read, fs::perms::none);
  // AND the grant names the enclave's subject and only its topics, denying the rest.
  const std::string xml = read(e / "permissions.xml");
  EXPECT_NE(xml.find("<subject_name>CN=/robot7/camera_driver</subject_name>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<topic>rt/robot7/camera/image_raw</topic>"), std::string::npos);
  EXPECT_EQ(xml.find("<subscribe>"), std::string::npos);
  EXPECT_NE(xml.find("<default>DENY</default>"), std::string::npos);
  EXPECT_NE(read(e / "permissions.p7s").find("pkcs7-signature"), std::string::npos);
  // AND the start-up check accepts it; a second create_keystore keeps the CA, so the enclave stays valid.
  EXPECT_EQ(problem(ks, "/robot7/camera_driver"), "");
  const std::string ca = read(ks / "public/ca.cert.pem");
  sec::create_keystore(ks.string());
  EXPECT_EQ(read(ks / "public/ca.cert.pem"), ca);
  EXPECT_EQ(problem(ks, "/robot7/camera_driver"), "");
}

TEST(Keystore, BadFilesAreNamedWithWhatIsWrong) {
  const fs::path ks = fresh("msl_keystore_bad");
  sec::create_keystore(ks.string());
  for (const char* e : {"/a", "/b", "/c", "/d", "/e"}) sec::create_enclave(ks.string(), e, kCamera);
  // A missing file.
  fs::remove(ks / "enclaves/a/cert.pem");
  EXPECT_NE(problem(ks, "/a").find("enclaves/a/cert.pem: missing"), std::string::npos) << problem(ks, "/a");
  // A key that belongs to another enclave.
  fs::copy_file(ks / "enclaves/c/key.pem", ks / "enclaves/b/key.pem", fs::copy_options::overwrite_existing);
  EXPECT_NE(problem(ks, "/b").find("enclaves/b/key.pem: does not match"), std::string::npos)
      << problem(ks, "/b");
  // Permissions edited after signing.
  std::string p7s = read(ks / "enclaves/c/permissions.p7s");
  p7s.replace(p7s.find("DENY"), 4, "ALOW");
  std::ofstream(ks / "enclaves/c/permissions.p7s") << p7s;
  EXPECT_NE(problem(ks, "/c").find("enclaves/c/permissions.p7s: signature does not verify"),
            std::string::npos)
      << problem(ks, "/c");
  // Permissions of another enclave (a grant for CN=/e, not /d).
  fs::copy_file(ks / "enclaves/e/permissions.p7s", ks / "enclaves/d/permissions.p7s",
                fs::copy_options::overwrite_existing);
  EXPECT_NE(problem(ks, "/d").find("no grant for the certificate's subject CN=/d"), std::string::npos)
      << problem(ks, "/d");
  // Expired: checked 11 years on; not yet valid: checked a day before.
  EXPECT_NE(problem(ks, "/e", std::time(nullptr) + 11 * 365 * 86400L).find("cert.pem: expired on"),
            std::string::npos);
  EXPECT_NE(problem(ks, "/e", std::time(nullptr) - 86400).find("not valid before"), std::string::npos);
  // No such enclave.
  EXPECT_NE(problem(ks, "/nobody").find("no such enclave"), std::string::npos);
  // A certificate from another keystore's CA.
  const fs::path other = fresh("msl_keystore_other");
  sec::create_keystore(other.string());
  sec::create_enclave(other.string(), "/e", kCamera);
  fs::copy_file(other / "enclaves/e/cert.pem", ks / "enclaves/e/cert.pem",
                fs::copy_options::overwrite_existing);
  EXPECT_NE(problem(ks, "/e").find("cert.pem: not issued by"), std::string::npos) << problem(ks, "/e");
}

TEST(Settings, Sros2EnvironmentAndStrategies) {
  const auto env = [](std::map<std::string, std::string> m) {
    return [m](const std::string& k) -> std::optional<std::string> {
      auto it = m.find(k);
      if (it == m.end()) return std::nullopt;
      return it->second;
    };
  };
  EXPECT_FALSE(sec::settings_from_environment(env({})).enabled);
  const auto s = sec::settings_from_environment(env({{"ROS_SECURITY_ENABLE", "true"},
                                                     {"ROS_SECURITY_STRATEGY", "Enforce"},
                                                     {"ROS_SECURITY_KEYSTORE", "/ks"},
                                                     {"ROS_SECURITY_ENCLAVE_OVERRIDE", "/x"}}));
  EXPECT_TRUE(s.enabled);
  EXPECT_EQ(s.strategy, sec::Strategy::kEnforce);
  EXPECT_EQ(s.keystore, "/ks");
  EXPECT_THROW(sec::settings_from_environment(env({{"ROS_SECURITY_STRATEGY", "enforce"}})),
               sec::SecurityError);
  EXPECT_THROW(sec::settings_from_environment(env({{"ROS_SECURITY_ENABLE", "yes"}})), sec::SecurityError);

  // GIVEN a keystore without the node's enclave: Enforce refuses, Permissive warns and runs unsecured.
  const fs::path ks = fresh("msl_keystore_resolve");
  sec::create_keystore(ks.string());
  sec::create_enclave(ks.string(), "/robot7/camera_driver", kCamera);
  sec::Settings enforce{true, sec::Strategy::kEnforce, ks.string(), ""};
  const auto secured = sec::resolve(enforce, "/robot7/camera_driver", std::time(nullptr));
  ASSERT_TRUE(secured.files);
  EXPECT_EQ(secured.files->certificate, (ks / "enclaves/robot7/camera_driver/cert.pem").string());
  try {
    sec::resolve(enforce, "/robot7/nav_fuser", std::time(nullptr));
    FAIL() << "Enforce ran without the enclave";
  } catch (const sec::SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find("has no enclave /robot7/nav_fuser"), std::string::npos) << e.what();
  }
  sec::Settings permissive = enforce;
  permissive.strategy = sec::Strategy::kPermissive;
  const auto open = sec::resolve(permissive, "/robot7/nav_fuser", std::time(nullptr));
  EXPECT_FALSE(open.files);
  EXPECT_NE(open.warning.find("running without security"), std::string::npos);
  // The override replaces the node's enclave; security off announces the enclave and uses no files.
  permissive.enclave_override = "/robot7/camera_driver";
  EXPECT_TRUE(sec::resolve(permissive, "/robot7/nav_fuser", std::time(nullptr)).files);
  EXPECT_EQ(sec::resolve(sec::Settings{}, "/n", 0).enclave, "/n");
  EXPECT_FALSE(sec::resolve(sec::Settings{}, "/n", 0).files);
}
