#include "msl/security/security.hpp"

#include <cstdlib>
#include <filesystem>

#include "openssl_util.hpp"

namespace msl::security {

namespace fs = std::filesystem;
using namespace detail;

Settings settings_from_environment(
    const std::function<std::optional<std::string>(const std::string&)>& getenv) {
  Settings s;
  const auto get = [&](const std::string& name) { return getenv(name).value_or(""); };
  const std::string enable = get("ROS_SECURITY_ENABLE");
  if (enable == "true")
    s.enabled = true;
  else if (!enable.empty() && enable != "false")
    throw SecurityError("ROS_SECURITY_ENABLE='" + enable + "': expected true or false");
  const std::string strategy = get("ROS_SECURITY_STRATEGY");
  if (strategy == "Enforce")
    s.strategy = Strategy::kEnforce;
  else if (strategy.empty() || strategy == "Permissive")
    s.strategy = Strategy::kPermissive;
  else
    throw SecurityError("ROS_SECURITY_STRATEGY='" + strategy + "': expected Enforce or Permissive");
  s.keystore = get("ROS_SECURITY_KEYSTORE");
  s.enclave_override = get("ROS_SECURITY_ENCLAVE_OVERRIDE");
  return s;
}

Settings settings_from_environment() {
  return settings_from_environment([](const std::string& name) -> std::optional<std::string> {
    const char* v = std::getenv(name.c_str());
    if (!v) return std::nullopt;
    return std::string(v);
  });
}

EnclaveFiles enclave_files(const std::string& keystore, const std::string& enclave) {
  std::string relative = enclave;
  while (!relative.empty() && relative.front() == '/') relative.erase(0, 1);
  const fs::path dir = fs::absolute(fs::path(keystore) / "enclaves" / relative).lexically_normal();
  EnclaveFiles f;
  f.dir = dir.string();
  f.identity_ca = (dir / "identity_ca.cert.pem").string();
  f.certificate = (dir / "cert.pem").string();
  f.private_key = (dir / "key.pem").string();
  f.permissions_ca = (dir / "permissions_ca.cert.pem").string();
  f.governance = (dir / "governance.p7s").string();
  f.permissions = (dir / "permissions.p7s").string();
  return f;
}

namespace {

std::string time_text(const ASN1_TIME* t) {
  Bio out(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(out.get(), t);
  return bio_text(out.get());
}

void check_validity(X509* c, const std::string& path, std::time_t now) {
  std::time_t t = now;
  if (X509_cmp_time(X509_get0_notBefore(c), &t) > 0)
    throw SecurityError(path + ": not valid before " + time_text(X509_get0_notBefore(c)));
  if (X509_cmp_time(X509_get0_notAfter(c), &t) < 0)
    throw SecurityError(path + ": expired on " + time_text(X509_get0_notAfter(c)));
}

// The signed document's text when its S/MIME signature verifies against `ca`.
std::string verified_content(const std::string& path, X509* ca, const std::string& ca_path, std::time_t now) {
  const std::string smime = read_file(path);
  auto in = memory_bio(smime);
  BIO* content_raw = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content_raw));
  Bio content(content_raw);
  if (!p7) throw SecurityError(path + ": not an S/MIME signed document (" + openssl_error() + ")");
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  X509_VERIFY_PARAM_set_time(X509_STORE_get0_param(store.get()), now);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1)
    throw SecurityError(path + ": signature does not verify against " + ca_path + " (" + openssl_error() +
                        ")");
  return bio_text(out.get());
}

std::string trimmed(std::string s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  const auto e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

}  // namespace

void check_enclave(const EnclaveFiles& f, std::time_t now) {
  ERR_clear_error();
  if (!fs::is_directory(f.dir)) throw SecurityError(f.dir + ": no such enclave in the keystore");
  const Cert identity_ca = parse_certificate(read_file(f.identity_ca), f.identity_ca);
  check_validity(identity_ca.get(), f.identity_ca, now);
  const Cert cert = parse_certificate(read_file(f.certificate), f.certificate);
  check_validity(cert.get(), f.certificate, now);
  if (X509_verify(cert.get(), X509_get0_pubkey(identity_ca.get())) != 1)
    throw SecurityError(f.certificate + ": not issued by " + f.identity_ca);
  const Key key = parse_private_key(read_file(f.private_key), f.private_key);
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    throw SecurityError(f.private_key + ": does not match " + f.certificate);
  }
  const Cert permissions_ca = parse_certificate(read_file(f.permissions_ca), f.permissions_ca);
  check_validity(permissions_ca.get(), f.permissions_ca, now);
  verified_content(f.governance, permissions_ca.get(), f.permissions_ca, now);
  const std::string permissions =
      verified_content(f.permissions, permissions_ca.get(), f.permissions_ca, now);
  const std::string subject = subject_name(cert.get());
  bool granted = false;
  for (std::size_t p = permissions.find("<subject_name>"); p != std::string::npos && !granted;
       p = permissions.find("<subject_name>", p + 1)) {
    const std::size_t b = p + std::string("<subject_name>").size();
    const std::size_t e = permissions.find("</subject_name>", b);
    if (e == std::string::npos) break;
    granted = trimmed(permissions.substr(b, e - b)) == subject;
  }
  if (!granted) throw SecurityError(f.permissions + ": no grant for the certificate's subject " + subject);
}

Resolution resolve(const Settings& settings, const std::string& node_enclave, std::time_t now) {
  Resolution r;
  r.enclave = settings.enclave_override.empty() ? node_enclave : settings.enclave_override;
  if (!settings.enabled) return r;
  try {
    if (settings.keystore.empty()) throw SecurityError("ROS_SECURITY_KEYSTORE: not set");
    const EnclaveFiles files = enclave_files(settings.keystore, r.enclave);
    if (!fs::is_directory(files.dir))
      throw SecurityError("keystore " + settings.keystore + " has no enclave " + r.enclave + " (" +
                          files.dir + " missing)");
    check_enclave(files, now);
    r.files = files;
  } catch (const SecurityError& e) {
    if (settings.strategy == Strategy::kEnforce) throw;
    r.warning = std::string(e.what()) + "; ROS_SECURITY_STRATEGY=Permissive: running without security";
  }
  return r;
}

}  // namespace msl::security
