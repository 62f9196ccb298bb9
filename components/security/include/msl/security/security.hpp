// DDS Security configured the way SROS2 configures it, so a ROS 2 user's keystore works for us and ours for
// them: the ROS_SECURITY_* environment, the keystore layout (public/ and private/ CAs, enclaves/governance.*,
// one folder per enclave) and a check of an enclave's files before a participant uses them (Fast DDS only
// logs a vague line and runs unsecured or not at all when one is wrong). DDS-free.
#pragma once

#include <ctime>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

namespace msl::security {

class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// ROS_SECURITY_STRATEGY: Enforce = no participant without valid security files; Permissive = a warning and
/// an unsecured participant.
enum class Strategy { kEnforce, kPermissive };

/// The ROS_SECURITY_* environment (rmw_fastrtps' names and meaning).
struct Settings {
  bool enabled = false;                       ///< ROS_SECURITY_ENABLE=true
  Strategy strategy = Strategy::kPermissive;  ///< ROS_SECURITY_STRATEGY (unset: Permissive, as rmw)
  std::string keystore;                       ///< ROS_SECURITY_KEYSTORE
  std::string enclave_override;               ///< ROS_SECURITY_ENCLAVE_OVERRIDE (replaces every node's)
};

/// Reads the four variables; throws SecurityError naming a variable with a value it does not understand.
Settings settings_from_environment(
    const std::function<std::optional<std::string>(const std::string&)>& getenv);
/// The same from the process environment.
Settings settings_from_environment();

/// An enclave's files (absolute paths) in an SROS2 keystore: <keystore>/enclaves/<enclave>/...
struct EnclaveFiles {
  std::string dir;
  std::string identity_ca;     ///< identity_ca.cert.pem
  std::string certificate;     ///< cert.pem (subject CN=<enclave>)
  std::string private_key;     ///< key.pem
  std::string permissions_ca;  ///< permissions_ca.cert.pem
  std::string governance;      ///< governance.p7s
  std::string permissions;     ///< permissions.p7s
};
/// Where `enclave` ("/robot7/camera_driver") keeps its files in `keystore`.
EnclaveFiles enclave_files(const std::string& keystore, const std::string& enclave);

/// What Fast DDS would refuse, named with the file: a file missing or unreadable, a certificate that does not
/// parse, is expired or not yet valid, was not issued by its CA, a key that does not match the certificate, a
/// governance or permissions file whose signature does not verify against the permissions CA, permissions
/// without a grant for the certificate's subject. Throws SecurityError.
void check_enclave(const EnclaveFiles& files, std::time_t now);

/// The security of one participant: its enclave, the files when secured, the warning when Permissive fell
/// back to an unsecured participant.
struct Resolution {
  std::string enclave;                ///< announced in USER_DATA "enclave=...;"
  std::optional<EnclaveFiles> files;  ///< set: secured with these
  std::string warning;                ///< Permissive and the files are not usable: why
};
/// Applies the settings to a node's enclave (its default "/<namespace>/<node name>", unless overridden).
/// Enforce with unusable files throws SecurityError naming the file.
Resolution resolve(const Settings& settings, const std::string& node_enclave, std::time_t now);

}  // namespace msl::security
