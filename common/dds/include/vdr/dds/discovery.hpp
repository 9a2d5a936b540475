#pragma once
// What builtin discovery tells about a domain: every participant, writer and
// reader with its topic, type and announced QoS, whatever vendor made it, and
// the QoS incompatibilities between the writers and readers of a topic
// (docs/tools.md). Tools use it (vdr-monitor list, info); services do not.

#include <vdr/dds/dds.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace vdr::dds {

// The QoS an endpoint announces in its discovery data. HISTORY and resource
// limits are local policies that RTPS discovery does not carry, so they are
// not here. Durations in seconds; nullopt means infinite.
struct EndpointQos {
  std::string reliability;  // BEST_EFFORT, RELIABLE
  std::string durability;   // VOLATILE, TRANSIENT_LOCAL, TRANSIENT, PERSISTENT
  std::optional<double> deadline_s;
  std::string ownership;                            // SHARED, EXCLUSIVE
  std::optional<std::uint32_t> ownership_strength;  // writers only
  std::string liveliness;  // AUTOMATIC, MANUAL_BY_PARTICIPANT, MANUAL_BY_TOPIC
  std::optional<double> liveliness_lease_s;
  std::optional<double> lifespan_s;
  std::string destination_order;  // BY_RECEPTION_TIMESTAMP, BY_SOURCE_TIMESTAMP
  std::vector<std::string> partitions;
};

enum class EndpointKind { kWriter, kReader };

struct Endpoint {
  EndpointKind kind{EndpointKind::kWriter};
  std::string guid;              // e.g. "01.0f.a3.5c.2b.1c.00.00.01.00.00.00|0.0.1.3"
  std::string participant_guid;  // the GUID prefix's participant
  std::string participant_name;  // empty when its participant was not (yet) discovered
  std::string vendor;            // "eProsima Fast DDS", "Eclipse Cyclone DDS", ... or "vendor 1.x"
  std::string topic;
  std::string type;
  EndpointQos qos;
};

struct DiscoveredParticipant {
  std::string guid;
  std::string name;
  std::string vendor;
};

// One reason a writer and a reader of the same topic do not match: the
// request/offered rules of the DDS specification (2.2.3), evaluated on the
// announced QoS of the request/offered policies that decide matching.
struct Incompatibility {
  std::string policy;  // RELIABILITY, DURABILITY, DEADLINE, OWNERSHIP, LIVELINESS
  std::string offered;
  std::string requested;
};
std::vector<Incompatibility> incompatibilities(const EndpointQos& writer,
                                               const EndpointQos& reader);

// Joins `participant`'s domain with a participant of its own (named
// `name`, from the profile `participant_profile` of the participant's file)
// whose listener records builtin discovery. `participant` is only used for
// its domain and its loaded profiles and may be destroyed afterwards.
class Discovery {
 public:
  Discovery(const Participant& participant, const std::string& name,
            const std::string& participant_profile = "vdr.participant");
  ~Discovery();
  Discovery(const Discovery&) = delete;
  Discovery& operator=(const Discovery&) = delete;

  // The endpoints and participants alive now, sorted by topic, then kind,
  // then participant name; the discovery participant itself is left out.
  std::vector<Endpoint> endpoints() const;
  std::vector<DiscoveredParticipant> participants() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

std::string_view to_string(EndpointKind kind);

}  // namespace vdr::dds
