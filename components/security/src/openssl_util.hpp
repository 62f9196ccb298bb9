// RAII and reading helpers over OpenSSL 3 for the security library (not installed, not included elsewhere).
#pragma once

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>

#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "msl/security/security.hpp"

namespace msl::security::detail {

struct BioFree {
  void operator()(BIO* b) const { BIO_free_all(b); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct Pkcs7Free {
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
struct StoreFree {
  void operator()(X509_STORE* s) const { X509_STORE_free(s); }
};
using Bio = std::unique_ptr<BIO, BioFree>;
using Cert = std::unique_ptr<X509, X509Free>;
using Key = std::unique_ptr<EVP_PKEY, KeyFree>;
using Pkcs7 = std::unique_ptr<PKCS7, Pkcs7Free>;
using Store = std::unique_ptr<X509_STORE, StoreFree>;

/// The last OpenSSL error as text ("" when none), clearing the queue.
inline std::string openssl_error() {
  std::string out;
  while (unsigned long e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    if (!out.empty()) out += "; ";
    out += buf;
  }
  return out;
}

inline Bio memory_bio(const std::string& data) {
  return Bio(BIO_new_mem_buf(data.data(), static_cast<int>(data.size())));
}

inline std::string bio_text(BIO* b) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(b, &data);
  return std::string(data, static_cast<std::size_t>(n > 0 ? n : 0));
}

/// The whole file; throws SecurityError "<path>: missing" / "cannot read".
inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SecurityError(path + ": missing or unreadable");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline Cert parse_certificate(const std::string& pem, const std::string& what) {
  auto bio = memory_bio(pem);
  Cert c(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!c) throw SecurityError(what + ": not a PEM certificate (" + openssl_error() + ")");
  return c;
}

inline Key parse_private_key(const std::string& pem, const std::string& what) {
  auto bio = memory_bio(pem);
  Key k(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!k) throw SecurityError(what + ": not a PEM private key (" + openssl_error() + ")");
  return k;
}

inline std::string certificate_pem(X509* c) {
  Bio out(BIO_new(BIO_s_mem()));
  PEM_write_bio_X509(out.get(), c);
  return bio_text(out.get());
}

inline std::string private_key_pem(EVP_PKEY* k) {
  Bio out(BIO_new(BIO_s_mem()));
  PEM_write_bio_PrivateKey(out.get(), k, nullptr, nullptr, 0, nullptr, nullptr);
  return bio_text(out.get());
}

/// Subject in the form DDS Security grants use ("CN=/robot7/camera_driver").
inline std::string subject_name(X509* c) {
  Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(c), 0, XN_FLAG_RFC2253);
  return bio_text(out.get());
}

}  // namespace msl::security::detail
