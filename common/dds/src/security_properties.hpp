#pragma once
// The Fast DDS participant properties of DDS Security (builtin PKI-DH,
// Access-Permissions, AES-GCM-GMAC) for a checked set of files. Private to vdr_dds.

#include <vdr/dds/security.hpp>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <string>

namespace vdr::dds::detail {

inline void apply_security(const SecurityFiles& files,
                           eprosima::fastdds::dds::DomainParticipantQos& qos) {
  auto& p = qos.properties().properties();
  const auto uri = [](const std::string& path) { return "file://" + path; };
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(files.identity_ca));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(files.certificate));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(files.private_key));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca",
                 uri(files.permissions_ca));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(files.governance));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(files.permissions));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace vdr::dds::detail
