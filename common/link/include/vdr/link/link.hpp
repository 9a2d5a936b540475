#pragma once
// The space link between the ground (operator) segment and the space (robot)
// segment: its parameters, the presets, parsing from text, and the model that
// decides the fate of each datagram. docs/space_link.md describes the whole.
// No middleware here (library vdr_link): the DDS layer (vdr_dds) applies the
// model in its transport, the launcher names the segments with it, and anything
// else (an in-memory bus in tests) can apply the same model.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace vdr::link {

// A link description or segment that cannot be used. what() names the text or
// variable it came from and what is wrong with it.
class LinkError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

enum class LinkSegment { kGround, kSpace };
// "ground", "space".
std::string_view to_string(LinkSegment segment);
// Inverse of to_string(); nullopt for any other text.
std::optional<LinkSegment> link_segment_from_string(std::string_view text);

// One direction of the link as seen by a receiving participant. Both
// directions use the same parameters.
struct LinkConfig {
  // Propagation plus relay and ground-network time, s. >= jitter_s.
  double one_way_delay_s{0.0};
  // Half-width of the uniform jitter, s: each datagram's delay is drawn from
  // [one_way_delay_s - jitter_s, one_way_delay_s + jitter_s]. The link never
  // reorders, so a datagram drawn earlier than its predecessor is held back
  // until that one arrives; delays stay within the same bounds.
  double jitter_s{0.0};
  // Probability that a datagram is lost, independently of the others, 0..1.
  double loss{0.0};
  // Link rate in bit/s, counting each datagram plus 28 octets of IPv4/UDP
  // headers; 0 = unlimited.
  double bandwidth_bps{0.0};
  // Longest time a datagram may wait for the transmitter before the link
  // drops it (tail drop), s. Only used with a bandwidth cap. > 0.
  double max_queue_s{1.0};
  // Seed of the random draws (loss, jitter); the same seed, participant name
  // and traffic give the same draws.
  std::uint64_t seed{1};
};

// True when the link changes nothing: no delay, jitter, loss or bandwidth cap.
bool is_transparent(const LinkConfig& config);
// Throws LinkError naming `origin` and the field when a value is not finite or
// out of range.
void validate(const LinkConfig& config, std::string_view origin);

// Presets (numbers and reasoning in docs/space_link.md).
enum class LinkPreset { kNone, kGeo, kIss, kMoon, kEtsvii };
// "none", "geo", "iss", "moon", "etsvii".
std::string_view to_string(LinkPreset preset);
std::optional<LinkPreset> link_preset_from_string(std::string_view text);
LinkConfig link_preset(LinkPreset preset);

// Parses "<preset>" or "<preset>:key=value,..." where <preset> is one of the
// presets or "custom" (= none), and the keys override the preset's values:
// delay (s), jitter (s), loss (0..1), bw (bit/s, 0 = unlimited), queue (s),
// seed (unsigned integer). E.g. "moon", "moon:loss=0.1",
// "custom:delay=0.3,jitter=0.02,loss=0.1,bw=1e6". Throws LinkError naming
// the text and the offending part.
LinkConfig parse_link_config(std::string_view text);
// "custom:delay=...,jitter=...,loss=...,bw=...,queue=...,seed=..."; parses back
// to the same values.
std::string to_string(const LinkConfig& config);

// The QoS tier of a link: the set of crossing-topic profiles tuned for its
// round trip (deploy/qos/vdr_profiles.xml, docs/qos.md). A link belongs to
// the first tier whose latest arrival covers the link's latest arrival,
// one_way_delay_s + jitter_s (queueing behind a bandwidth cap is left out on
// purpose: a command that waited that long is stale).
struct QosTier {
  std::string_view name;      // "geo", "iss", "moon", "etsvii": profile names' suffix
  double max_arrival_s{0.0};  // latest one-way arrival the tier's profiles are tuned for
};
// The tiers, shortest first.
const std::vector<QosTier>& qos_tiers();
// The tier of `config` (which must not be transparent). Throws LinkError
// naming `origin` when the link is slower than the slowest tier.
const QosTier& qos_tier(const LinkConfig& config, std::string_view origin);

// What a participant does about the link, after the environment fallbacks.
struct LinkSetup {
  // The participant's segment; nullopt: outside the link (tools, tests).
  std::optional<LinkSegment> segment;
  // The link the participant applies to traffic from the other segment;
  // nullopt when it has no segment or the link is transparent.
  std::optional<LinkConfig> link;
};

// Resolves a participant's segment and link:
// - segment: `segment` if not empty, else $VDR_SEGMENT if set and not empty,
//   else none; must be "ground" or "space".
// - link: `link` if set, else $VDR_LINK (parse_link_config) if set and not
//   empty, else none.
// An explicit `link` without any segment is an error (it would silently do
// nothing); $VDR_LINK without a segment means the participant stays outside
// the link. Throws LinkError naming the field or variable.
LinkSetup resolve_link_setup(const std::optional<LinkConfig>& link, const std::string& segment);

struct LinkStats {
  std::uint64_t delivered{0};   // admitted, with a due time
  std::uint64_t lost{0};        // dropped by the loss draw
  std::uint64_t overflowed{0};  // dropped because the transmitter queue was full
};

// The link's decision for each datagram, in the order they enter it. Not
// thread-safe: the caller serialises calls.
class LinkModel {
 public:
  using Clock = std::chrono::steady_clock;

  // `stream_seed` is mixed with config.seed so that several receivers with
  // the same config draw different sequences. `config` must be valid.
  LinkModel(const LinkConfig& config, std::uint64_t stream_seed);

  // A datagram of `size_bytes` octets handed to the link at `now`: the time
  // it reaches the other end, or nullopt if the link drops it. Due times never
  // decrease from one call to the next (no reordering).
  std::optional<Clock::time_point> admit(Clock::time_point now, std::size_t size_bytes);

  const LinkConfig& config() const { return config_; }
  const LinkStats& stats() const { return stats_; }

 private:
  LinkConfig config_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  // When the transmitter finishes the last datagram admitted; only moves forward.
  Clock::time_point transmitter_free_{};
  // Due time of the last datagram admitted; the next one is never due earlier.
  Clock::time_point last_due_{};
  LinkStats stats_;
};

}  // namespace vdr::link
