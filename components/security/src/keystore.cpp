#include "msl/security/keystore.hpp"

#include <openssl/rand.h>
#include <openssl/x509v3.h>

#include <filesystem>
#include <fstream>

#include "msl/security/security.hpp"
#include "openssl_util.hpp"

namespace msl::security {

namespace fs = std::filesystem;
using namespace detail;

namespace {

constexpr const char* kCaSubject = "sros2CA";

Key make_key() {
  Key k(EVP_PKEY_Q_keygen(nullptr, nullptr, "EC", "P-256"));
  if (!k) throw SecurityError("cannot create an EC P-256 key (" + openssl_error() + ")");
  return k;
}

Cert make_certificate(const std::string& common_name, EVP_PKEY* subject_key, X509* issuer,
                      EVP_PKEY* issuer_key, bool ca, const KeystoreOptions& o) {
  Cert x(X509_new());
  X509_set_version(x.get(), 2);
  std::uint64_t serial = 0;
  RAND_bytes(reinterpret_cast<unsigned char*>(&serial), sizeof serial);
  ASN1_INTEGER_set_uint64(X509_get_serialNumber(x.get()), serial >> 1);
  std::time_t now = o.now ? o.now : std::time(nullptr);
  X509_time_adj_ex(X509_getm_notBefore(x.get()), 0, 0, &now);
  X509_time_adj_ex(X509_getm_notAfter(x.get()), o.validity_days, 0, &now);
  X509_NAME* name = X509_get_subject_name(x.get());
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8,
                             reinterpret_cast<const unsigned char*>(common_name.c_str()), -1, -1, 0);
  X509_set_issuer_name(x.get(), issuer ? X509_get_subject_name(issuer) : name);
  X509_set_pubkey(x.get(), subject_key);
  X509V3_CTX ctx;
  X509V3_set_ctx(&ctx, issuer ? issuer : x.get(), x.get(), nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, NID_basic_constraints,
                                            ca ? "critical,CA:TRUE" : "critical,CA:FALSE");
  X509_add_ext(x.get(), ext, -1);
  X509_EXTENSION_free(ext);
  if (X509_sign(x.get(), issuer_key, EVP_sha256()) <= 0)
    throw SecurityError("cannot sign the certificate of " + common_name + " (" + openssl_error() + ")");
  return x;
}

void write_file(const fs::path& path, const std::string& data, bool secret = false) {
  fs::create_directories(path.parent_path());
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << data;
    if (!out.flush()) throw SecurityError(path.string() + ": cannot write");
  }
  if (secret)
    fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
}

void link_to(const fs::path& link, const std::string& target) {
  std::error_code ec;
  fs::remove(link, ec);
  fs::create_symlink(target, link);
}

std::string iso_time(std::time_t t) {
  char buf[32];
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else
      out += c;
  }
  return out;
}

constexpr const char* kDomains = "<domains><id_range><min>0</min><max>232</max></id_range></domains>";

}  // namespace

std::string governance_xml() {
  return std::string(
             "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
             "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
             "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-Security/20170801/"
             "omg_shared_ca_governance.xsd\">\n"
             "  <domain_access_rules>\n"
             "    <domain_rule>\n      ") +
         kDomains +
         "\n"
         "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
         "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
         "      <topic_access_rules>\n"
         "        <topic_rule>\n"
         "          <topic_expression>*</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
         "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
         "        </topic_rule>\n"
         "      </topic_access_rules>\n"
         "    </domain_rule>\n"
         "  </domain_access_rules>\n"
         "</dds>\n";
}

std::string permissions_xml(const std::string& enclave, const EnclavePermissions& p, std::time_t not_before,
                            std::time_t not_after) {
  const auto topics = [](const char* kind, const std::vector<std::string>& list) {
    if (list.empty()) return std::string();
    std::string out = std::string("        <") + kind + ">\n          <topics>\n";
    for (const auto& t : list) out += "            <topic>" + xml_escape(t) + "</topic>\n";
    return out + "          </topics>\n        </" + kind + ">\n";
  };
  return std::string(
             "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
             "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
             "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-Security/20170801/"
             "omg_shared_ca_permissions.xsd\">\n"
             "  <permissions>\n"
             "    <grant name=\"") +
         xml_escape(enclave) + "\">\n      <subject_name>CN=" + xml_escape(enclave) +
         "</subject_name>\n      <validity>\n        <not_before>" + iso_time(not_before) +
         "</not_before>\n        <not_after>" + iso_time(not_after) +
         "</not_after>\n      </validity>\n      <allow_rule>\n        " + kDomains + "\n" +
         topics("publish", p.publish) + topics("subscribe", p.subscribe) +
         "      </allow_rule>\n      <default>DENY</default>\n    </grant>\n  </permissions>\n</dds>\n";
}

std::string sign_smime(const std::string& document, const std::string& certificate_pem,
                       const std::string& key_pem) {
  ERR_clear_error();
  const Cert cert = parse_certificate(certificate_pem, "signing certificate");
  const Key key = parse_private_key(key_pem, "signing key");
  auto in = memory_bio(document);
  const int flags = PKCS7_DETACHED | PKCS7_TEXT;
  Pkcs7 p7(PKCS7_sign(cert.get(), key.get(), nullptr, in.get(), flags));
  if (!p7) throw SecurityError("cannot sign (" + openssl_error() + ")");
  auto again = memory_bio(document);
  Bio out(BIO_new(BIO_s_mem()));
  if (SMIME_write_PKCS7(out.get(), p7.get(), again.get(), flags) != 1)
    throw SecurityError("cannot write the S/MIME signature (" + openssl_error() + ")");
  return bio_text(out.get());
}

void create_keystore(const std::string& root_dir, const KeystoreOptions& o) {
  ERR_clear_error();
  const fs::path root(root_dir);
  const fs::path ca_cert = root / "public" / "ca.cert.pem", ca_key = root / "private" / "ca.key.pem";
  std::string cert_pem, key_pem;
  if (fs::exists(ca_cert) && fs::exists(ca_key)) {
    cert_pem = read_file(ca_cert.string());
    key_pem = read_file(ca_key.string());
    const Cert c = parse_certificate(cert_pem, ca_cert.string());
    const Key k = parse_private_key(key_pem, ca_key.string());
    if (X509_check_private_key(c.get(), k.get()) != 1)
      throw SecurityError(ca_key.string() + ": does not match " + ca_cert.string());
  } else {
    const Key k = make_key();
    const Cert c = make_certificate(kCaSubject, k.get(), nullptr, k.get(), true, o);
    cert_pem = certificate_pem(c.get());
    key_pem = private_key_pem(k.get());
    write_file(ca_cert, cert_pem);
    write_file(ca_key, key_pem, true);
  }
  for (const char* role : {"identity_ca", "permissions_ca"}) {
    link_to(root / "public" / (std::string(role) + ".cert.pem"), "ca.cert.pem");
    link_to(root / "private" / (std::string(role) + ".key.pem"), "ca.key.pem");
  }
  const std::string governance = governance_xml();
  write_file(root / "enclaves" / "governance.xml", governance);
  write_file(root / "enclaves" / "governance.p7s", sign_smime(governance, cert_pem, key_pem));
}

void create_enclave(const std::string& root_dir, const std::string& enclave,
                    const EnclavePermissions& permissions, const KeystoreOptions& o) {
  ERR_clear_error();
  const fs::path root(root_dir);
  const fs::path identity_cert = root / "public" / "identity_ca.cert.pem";
  const fs::path identity_key = root / "private" / "identity_ca.key.pem";
  const fs::path permissions_cert = root / "public" / "permissions_ca.cert.pem";
  const fs::path permissions_key = root / "private" / "permissions_ca.key.pem";
  const fs::path governance = root / "enclaves" / "governance.p7s";
  for (const fs::path& p : {identity_cert, identity_key, permissions_cert, permissions_key, governance})
    if (!fs::exists(p)) throw SecurityError(p.string() + ": missing (create the keystore first)");
  if (enclave.empty() || enclave.front() != '/' || enclave.find("..") != std::string::npos)
    throw SecurityError("enclave '" + enclave + "': expected an absolute name such as /robot7/camera_driver");
  const std::string ca_pem = read_file(identity_cert.string());
  const Cert ca = parse_certificate(ca_pem, identity_cert.string());
  const Key ca_key = parse_private_key(read_file(identity_key.string()), identity_key.string());
  const Key key = make_key();
  const Cert cert = make_certificate(enclave, key.get(), ca.get(), ca_key.get(), false, o);
  const EnclaveFiles f = enclave_files(root_dir, enclave);
  write_file(f.private_key, private_key_pem(key.get()), true);
  write_file(f.certificate, certificate_pem(cert.get()));
  write_file(f.identity_ca, ca_pem);
  const std::string permissions_ca_pem = read_file(permissions_cert.string());
  write_file(f.permissions_ca, permissions_ca_pem);
  write_file(f.governance, read_file(governance.string()));
  // Fast DDS reads the grant's dates as local time: start a day early so no time zone puts it ahead.
  const std::time_t now = o.now ? o.now : std::time(nullptr);
  const std::string xml = permissions_xml(enclave, permissions, now - 86400,
                                          now + static_cast<std::time_t>(o.validity_days) * 86400);
  write_file(fs::path(f.dir) / "permissions.xml", xml);
  write_file(f.permissions, sign_smime(xml, permissions_ca_pem, read_file(permissions_key.string())));
}

}  // namespace msl::security
