#include <vdr/dds/security.hpp>

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <openssl/x509v3.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>

namespace vdr::dds {
namespace {

namespace fs = std::filesystem;

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

[[noreturn]] void fail(const std::string& file, const std::string& reason) {
  throw SecurityError("security file " + file + ": " + reason);
}

// The oldest OpenSSL error of this thread, emptied.
std::string openssl_error() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return "no detail from OpenSSL";
  char text[256];
  ERR_error_string_n(code, text, sizeof text);
  return text;
}

void require_readable(const std::string& file, const char* what) {
  std::error_code ec;
  if (!fs::exists(file, ec)) fail(file, std::string("missing (") + what + ")");
  if (!fs::is_regular_file(file, ec)) fail(file, std::string("not a regular file (") + what + ")");
  if (::access(file.c_str(), R_OK) != 0) fail(file, std::string("cannot be read (") + what + ")");
}

Bio open_file(const std::string& file) {
  Bio bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) fail(file, "cannot be opened: " + openssl_error());
  return bio;
}

Cert read_certificate(const std::string& file, const char* what) {
  require_readable(file, what);
  Bio bio = open_file(file);
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) fail(file, std::string("not a PEM certificate (") + what + "): " + openssl_error());
  return cert;
}

std::string name_text(const X509_NAME* name) {
  Bio bio(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(bio.get(), name, 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio.get(), &data);
  return std::string(data, static_cast<std::size_t>(size));
}

std::string time_text(const ASN1_TIME* time) {
  Bio bio(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(bio.get(), time);
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio.get(), &data);
  return std::string(data, static_cast<std::size_t>(size));
}

void check_dates(const std::string& file, const X509* cert) {
  if (X509_cmp_current_time(X509_get0_notBefore(cert)) >= 0) {
    fail(file, "certificate not valid yet (from " + time_text(X509_get0_notBefore(cert)) + ")");
  }
  if (X509_cmp_current_time(X509_get0_notAfter(cert)) <= 0) {
    fail(file, "certificate expired on " + time_text(X509_get0_notAfter(cert)) +
                   " (run deploy/security/vdr-pki again)");
  }
}

Store store_of(X509* ca) {
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  return store;
}

// The signed text of an S/MIME document signed by `ca`.
std::string verified_document(const std::string& file, X509* ca, const std::string& ca_file,
                              const char* what) {
  require_readable(file, what);
  Bio bio = open_file(file);
  BIO* content_raw = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(bio.get(), &content_raw));
  Bio content(content_raw);
  if (!p7)
    fail(file, std::string("not an S/MIME signed document (") + what + "): " + openssl_error());
  Store store = store_of(ca);
  // Any purpose: the permissions CA signs the documents itself (as Fast DDS accepts).
  X509_STORE_set_purpose(store.get(), X509_PURPOSE_ANY);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1) {
    fail(file, std::string("signature does not verify against the permissions CA ") + ca_file +
                   " (altered, or signed by another CA): " + openssl_error());
  }
  char* data = nullptr;
  const long size = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(size));
}

bool is_plain_name(const std::string& name) {
  if (name.empty() || name == "." || name == "..") return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
  });
}

const char* env_or_null(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? v : nullptr;
}

}  // namespace

std::optional<SecurityConfig> resolve_security(const std::optional<SecurityConfig>& config) {
  SecurityConfig out;
  if (config) {
    if (config->dir.empty()) return std::nullopt;
    out = *config;
  } else {
    const char* dir = env_or_null("VDR_SECURITY_DIR");
    if (dir == nullptr) return std::nullopt;
    const char* identity = env_or_null("VDR_SECURITY_IDENTITY");
    if (identity == nullptr) {
      throw SecurityError(std::string("VDR_SECURITY_DIR is set (") + dir +
                          ") but VDR_SECURITY_IDENTITY is not: which identity of the directory "
                          "is this program's?");
    }
    out = {dir, identity};
  }
  if (!is_plain_name(out.identity)) {
    throw SecurityError("security identity '" + out.identity +
                        "' is not a plain name (letters, digits, '_', '-', '.')");
  }
  return out;
}

SecurityFiles security_files(const SecurityConfig& config) {
  const fs::path dir = fs::absolute(config.dir).lexically_normal();
  const fs::path id = dir / "identities" / config.identity;
  return {(dir / "ca" / "identity_ca.pem").string(),
          (dir / "ca" / "permissions_ca.pem").string(),
          (dir / "governance.p7s").string(),
          (id / "cert.pem").string(),
          (id / "key.pem").string(),
          (id / "permissions.p7s").string()};
}

void check_security_files(const SecurityFiles& f) {
  ERR_clear_error();
  Cert identity_ca = read_certificate(f.identity_ca, "identity CA");
  check_dates(f.identity_ca, identity_ca.get());
  Cert permissions_ca = read_certificate(f.permissions_ca, "permissions CA");
  check_dates(f.permissions_ca, permissions_ca.get());

  Cert cert = read_certificate(f.certificate, "identity certificate");
  check_dates(f.certificate, cert.get());
  {
    Store store = store_of(identity_ca.get());
    StoreCtx ctx(X509_STORE_CTX_new());
    X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
    if (X509_verify_cert(ctx.get()) != 1) {
      fail(f.certificate, std::string("not issued by the identity CA ") + f.identity_ca + ": " +
                              X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())));
    }
  }

  require_readable(f.private_key, "private key");
  {
    Bio bio = open_file(f.private_key);
    Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
    if (!key) fail(f.private_key, "not a PEM private key: " + openssl_error());
    if (EVP_PKEY_eq(key.get(), X509_get0_pubkey(cert.get())) != 1) {
      fail(f.private_key, "does not match the certificate " + f.certificate);
    }
  }

  verified_document(f.governance, permissions_ca.get(), f.permissions_ca, "governance");
  const std::string permissions =
      verified_document(f.permissions, permissions_ca.get(), f.permissions_ca, "permissions");
  // Fast DDS grants by subject name, compared in RFC 2253 form.
  const std::string subject = name_text(X509_get_subject_name(cert.get()));
  const std::string needle = "<subject_name>" + subject + "</subject_name>";
  if (permissions.find(needle) == std::string::npos) {
    fail(f.permissions, "grants nothing to the subject '" + subject + "' of " + f.certificate);
  }
}

}  // namespace vdr::dds
