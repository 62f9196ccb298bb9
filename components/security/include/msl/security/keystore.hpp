// Creating an SROS2 keystore and its enclaves with OpenSSL, as sros2's create_keystore / create_enclave do:
// one ECDSA P-256 CA that is both the identity and the permissions CA (public/ca.cert.pem with
// identity_ca.cert.pem and permissions_ca.cert.pem beside it, private/ca.key.pem likewise), a signed
// governance for every domain, and per enclave a certificate CN=<enclave>, its key, the CAs, the governance
// and its own signed permissions. DDS-free.
#pragma once

#include <ctime>
#include <string>
#include <vector>

namespace msl::security {

/// What an enclave may do: DDS topic names (ROS names with "rt" in front, e.g. "rt/robot7/odom"; fnmatch
/// patterns such as "*" allowed) it publishes and subscribes.
struct EnclavePermissions {
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};

struct KeystoreOptions {
  int validity_days = 3650;  ///< of the CA, every certificate and every grant
  std::time_t now = 0;       ///< start of validity (0: the current time)
};

/// Creates the keystore's CA, governance and folders at `root`. An existing CA is kept (its enclaves stay
/// valid) unless it does not parse, which throws SecurityError.
void create_keystore(const std::string& root, const KeystoreOptions& options = {});

/// Creates (or replaces) the enclave: key, certificate, CAs, governance and signed permissions. Throws
/// SecurityError when the keystore has no CA.
void create_enclave(const std::string& root, const std::string& enclave,
                    const EnclavePermissions& permissions, const KeystoreOptions& options = {});

/// The governance document: every domain, authentication required, discovery, liveliness and data encrypted.
std::string governance_xml();
/// The permissions document of an enclave: one grant for CN=<enclave>, allowing the topics on every domain.
std::string permissions_xml(const std::string& enclave, const EnclavePermissions& permissions,
                            std::time_t not_before, std::time_t not_after);

/// S/MIME signature of `document` by `certificate_pem`'s holder (`key_pem`), as `openssl smime -sign -text`
/// writes it (detached, text) and Fast DDS reads it.
std::string sign_smime(const std::string& document, const std::string& certificate_pem,
                       const std::string& key_pem);

}  // namespace msl::security
