#include <vdr/dds/discovery.hpp>

#include "security_properties.hpp"

#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <algorithm>
#include <iomanip>
#include <map>
#include <mutex>
#include <sstream>
#include <tuple>

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::types::ReturnCode_t;

namespace vdr::dds {

namespace {

std::optional<double> seconds(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return std::nullopt;
  return static_cast<double>(d.seconds) + static_cast<double>(d.nanosec) * 1e-9;
}

std::string guid_text(const rtps::GUID_t& guid) {
  std::ostringstream out;
  out << guid;
  return out.str();
}

std::string prefix_text(const rtps::GuidPrefix_t& prefix) {
  std::ostringstream out;
  out << prefix;
  return out.str();
}

// The vendor ids of the OMG's DDS-RTPS vendor list.
std::string vendor_text(const rtps::VendorId_t& id) {
  if (id[0] == 0x01) {
    switch (id[1]) {
      case 0x01:
        return "RTI Connext DDS";
      case 0x02:
        return "ADLINK OpenSplice DDS";
      case 0x03:
        return "OCI OpenDDS";
      case 0x0F:
        return "eProsima Fast DDS";
      case 0x10:
        return "Eclipse Cyclone DDS";
      default:
        break;
    }
  }
  return "vendor " + std::to_string(id[0]) + "." + std::to_string(id[1]);
}

const char* reliability_text(fdds::ReliabilityQosPolicyKind k) {
  return k == fdds::RELIABLE_RELIABILITY_QOS ? "RELIABLE" : "BEST_EFFORT";
}

const char* durability_text(fdds::DurabilityQosPolicyKind k) {
  switch (k) {
    case fdds::TRANSIENT_LOCAL_DURABILITY_QOS:
      return "TRANSIENT_LOCAL";
    case fdds::TRANSIENT_DURABILITY_QOS:
      return "TRANSIENT";
    case fdds::PERSISTENT_DURABILITY_QOS:
      return "PERSISTENT";
    default:
      return "VOLATILE";
  }
}

const char* liveliness_text(fdds::LivelinessQosPolicyKind k) {
  switch (k) {
    case fdds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS:
      return "MANUAL_BY_PARTICIPANT";
    case fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS:
      return "MANUAL_BY_TOPIC";
    default:
      return "AUTOMATIC";
  }
}

// Both WriterQos and ReaderQos name these members alike.
template <class Qos>
EndpointQos common_qos(const Qos& q) {
  EndpointQos out;
  out.reliability = reliability_text(q.m_reliability.kind);
  out.durability = durability_text(q.m_durability.kind);
  out.deadline_s = seconds(q.m_deadline.period);
  out.ownership = q.m_ownership.kind == fdds::EXCLUSIVE_OWNERSHIP_QOS ? "EXCLUSIVE" : "SHARED";
  out.liveliness = liveliness_text(q.m_liveliness.kind);
  out.liveliness_lease_s = seconds(q.m_liveliness.lease_duration);
  out.lifespan_s = seconds(q.m_lifespan.duration);
  out.destination_order =
      q.m_destinationOrder.kind == fdds::BY_SOURCE_TIMESTAMP_DESTINATIONORDER_QOS
          ? "BY_SOURCE_TIMESTAMP"
          : "BY_RECEPTION_TIMESTAMP";
  out.partitions = q.m_partition.names();
  return out;
}

int rank(const std::string& value, std::initializer_list<const char*> order) {
  int i = 0;
  for (const char* v : order) {
    if (value == v) return i;
    ++i;
  }
  return -1;
}

std::string duration_text(const std::optional<double>& s) {
  if (!s) return "infinite";
  std::ostringstream out;
  out << *s << " s";
  return out.str();
}

}  // namespace

std::string_view to_string(EndpointKind kind) {
  return kind == EndpointKind::kWriter ? "writer" : "reader";
}

std::vector<Incompatibility> incompatibilities(const EndpointQos& w, const EndpointQos& r) {
  std::vector<Incompatibility> out;
  if (rank(w.reliability, {"BEST_EFFORT", "RELIABLE"}) <
      rank(r.reliability, {"BEST_EFFORT", "RELIABLE"})) {
    out.push_back({"RELIABILITY", w.reliability, r.reliability});
  }
  const auto durability = {"VOLATILE", "TRANSIENT_LOCAL", "TRANSIENT", "PERSISTENT"};
  if (rank(w.durability, durability) < rank(r.durability, durability)) {
    out.push_back({"DURABILITY", w.durability, r.durability});
  }
  // Offered period <= requested period; infinite is the longest.
  if (r.deadline_s && (!w.deadline_s || *w.deadline_s > *r.deadline_s)) {
    out.push_back({"DEADLINE", duration_text(w.deadline_s), duration_text(r.deadline_s)});
  }
  if (w.ownership != r.ownership) out.push_back({"OWNERSHIP", w.ownership, r.ownership});
  const auto liveliness = {"AUTOMATIC", "MANUAL_BY_PARTICIPANT", "MANUAL_BY_TOPIC"};
  const bool kind_ok = rank(w.liveliness, liveliness) >= rank(r.liveliness, liveliness);
  const bool lease_ok = !r.liveliness_lease_s ||
                        (w.liveliness_lease_s && *w.liveliness_lease_s <= *r.liveliness_lease_s);
  if (!kind_ok || !lease_ok) {
    out.push_back({"LIVELINESS", w.liveliness + " lease " + duration_text(w.liveliness_lease_s),
                   r.liveliness + " lease " + duration_text(r.liveliness_lease_s)});
  }
  return out;
}

// ------------------------------------------------------------------ Discovery

struct Discovery::Impl : public fdds::DomainParticipantListener {
  fdds::DomainParticipant* participant{nullptr};
  std::string own_prefix;
  mutable std::mutex mutex;
  std::map<std::string, DiscoveredParticipant> participants;  // by GUID prefix
  std::map<std::string, Endpoint> endpoints;                  // by GUID

  void on_participant_discovery(fdds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    const std::string prefix = prefix_text(info.info.m_guid.guidPrefix);
    std::lock_guard<std::mutex> lock(mutex);
    using S = rtps::ParticipantDiscoveryInfo;
    if (info.status == S::REMOVED_PARTICIPANT || info.status == S::DROPPED_PARTICIPANT) {
      participants.erase(prefix);
      // Its endpoints go with it even when their own removal was never announced.
      for (auto it = endpoints.begin(); it != endpoints.end();) {
        it = it->second.participant_guid == prefix ? endpoints.erase(it) : std::next(it);
      }
      return;
    }
    participants[prefix] = {prefix, info.info.m_participantName.to_string(),
                            vendor_text(info.info.m_VendorId)};
  }

  void on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    const auto& d = info.info;
    if (info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
      remove(guid_text(d.guid()));
      return;
    }
    Endpoint e;
    e.kind = EndpointKind::kWriter;
    e.qos = common_qos(d.m_qos);
    e.qos.ownership_strength = d.m_qos.m_ownershipStrength.value;
    store(std::move(e), d.guid(), d.topicName().to_string(), d.typeName().to_string());
  }

  void on_subscriber_discovery(fdds::DomainParticipant*,
                               rtps::ReaderDiscoveryInfo&& info) override {
    const auto& d = info.info;
    if (info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER) {
      remove(guid_text(d.guid()));
      return;
    }
    Endpoint e;
    e.kind = EndpointKind::kReader;
    e.qos = common_qos(d.m_qos);
    store(std::move(e), d.guid(), d.topicName().to_string(), d.typeName().to_string());
  }

  void store(Endpoint e, const rtps::GUID_t& guid, std::string topic, std::string type) {
    e.guid = guid_text(guid);
    e.participant_guid = prefix_text(guid.guidPrefix);
    e.topic = std::move(topic);
    e.type = std::move(type);
    std::lock_guard<std::mutex> lock(mutex);
    endpoints[e.guid] = std::move(e);
  }

  void remove(const std::string& guid) {
    std::lock_guard<std::mutex> lock(mutex);
    endpoints.erase(guid);
  }
};

Discovery::Discovery(const Participant& participant, const std::string& name,
                     const std::string& participant_profile)
    : impl_(std::make_unique<Impl>()) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(participant_profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError("participant profile '" + participant_profile + "' not found in '" +
                   participant.profiles_file() + "'");
  }
  qos.name(name);
  // The same identity as the participant it watches with.
  if (participant.security()) detail::apply_security(*participant.security(), qos);
  // Discovery callbacks only; a participant listener that also took
  // data_on_readers would keep data from any reader of this participant.
  const fdds::StatusMask mask = fdds::StatusMask::all() >> fdds::StatusMask::data_on_readers();
  impl_->participant = factory->create_participant(participant.domain_id(), qos, impl_.get(), mask);
  if (impl_->participant == nullptr) {
    throw DdsError("cannot create a discovery participant on domain " +
                   std::to_string(participant.domain_id()));
  }
  impl_->own_prefix = prefix_text(impl_->participant->guid().guidPrefix);
}

Discovery::~Discovery() {
  if (impl_->participant == nullptr) return;
  // No callback may run while the listener goes away.
  impl_->participant->set_listener(nullptr);
  fdds::DomainParticipantFactory::get_instance()->delete_participant(impl_->participant);
}

std::vector<Endpoint> Discovery::endpoints() const {
  std::vector<Endpoint> out;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    for (const auto& [guid, e] : impl_->endpoints) {
      if (e.participant_guid == impl_->own_prefix) continue;
      Endpoint copy = e;
      if (auto it = impl_->participants.find(e.participant_guid); it != impl_->participants.end()) {
        copy.participant_name = it->second.name;
        copy.vendor = it->second.vendor;
      }
      out.push_back(std::move(copy));
    }
  }
  std::sort(out.begin(), out.end(), [](const Endpoint& a, const Endpoint& b) {
    return std::tie(a.topic, a.kind, a.participant_name, a.guid) <
           std::tie(b.topic, b.kind, b.participant_name, b.guid);
  });
  return out;
}

std::vector<DiscoveredParticipant> Discovery::participants() const {
  std::vector<DiscoveredParticipant> out;
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (const auto& [prefix, p] : impl_->participants) {
    if (prefix != impl_->own_prefix) out.push_back(p);
  }
  return out;
}

}  // namespace vdr::dds
