#pragma once
// DDS Security of a participant (docs/security.md): which files of a
// deploy/security/vdr-pki directory it uses, and the checks they pass before
// Fast DDS sees them. No Fast DDS here; the checks use OpenSSL.

#include <optional>
#include <stdexcept>
#include <string>

namespace vdr::dds {

// The identity of one participant inside a vdr-pki directory.
struct SecurityConfig {
  std::string dir;       // the directory vdr-pki wrote; empty: security off
  std::string identity;  // <dir>/identities/<identity>/, a service name
};

// Absolute paths of the files a secured participant needs.
struct SecurityFiles {
  std::string identity_ca;     // <dir>/ca/identity_ca.pem
  std::string permissions_ca;  // <dir>/ca/permissions_ca.pem
  std::string governance;      // <dir>/governance.p7s
  std::string certificate;     // <dir>/identities/<identity>/cert.pem
  std::string private_key;     // <dir>/identities/<identity>/key.pem
  std::string permissions;     // <dir>/identities/<identity>/permissions.p7s
};

// A file that is missing or fails a check; what() names the file and the reason.
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `config` if given (an empty dir: off), else $VDR_SECURITY_DIR with
// $VDR_SECURITY_IDENTITY (both set by vdr-launch for a deployment with
// `security:`), else nullopt. Throws SecurityError when the directory is set
// without an identity, or the identity is not a plain name.
std::optional<SecurityConfig> resolve_security(const std::optional<SecurityConfig>& config);

// The file names of `config` (the directory made absolute); nothing is read.
SecurityFiles security_files(const SecurityConfig& config);

// Everything Fast DDS would otherwise refuse with a vague message, checked up
// front: every file exists and is readable; both CA certificates parse and are
// within their validity; the identity certificate is within its validity and
// was issued by the identity CA; the private key is the certificate's; the
// governance and permissions documents are S/MIME signed by the permissions
// CA, unaltered; the permissions grant the certificate's subject (RFC 2253).
// Throws SecurityError naming the first file that fails and why.
void check_security_files(const SecurityFiles& files);

}  // namespace vdr::dds
