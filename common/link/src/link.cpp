#include <vdr/link/link.hpp>

#include <vdr/core/enum_names.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <system_error>

namespace vdr::link {

// ------------------------------------------------------------ segments

namespace {
constexpr auto kSegmentNames = core::enum_names<LinkSegment>("ground", "space");
static_assert(kSegmentNames.size() == static_cast<std::size_t>(LinkSegment::kSpace) + 1);
}  // namespace

std::string_view to_string(LinkSegment segment) { return kSegmentNames(segment); }

std::optional<LinkSegment> link_segment_from_string(std::string_view text) {
  return kSegmentNames.parse(text);
}

// ------------------------------------------------------------ config

namespace {

constexpr auto kPresetNames = core::enum_names<LinkPreset>("none", "geo", "iss", "moon", "etsvii");
static_assert(kPresetNames.size() == static_cast<std::size_t>(LinkPreset::kEtsvii) + 1);

std::string in_quotes(std::string_view text) { return "'" + std::string(text) + "'"; }

std::string number_text(double value) {
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

// The whole of `text` as a finite number, else nullopt.
std::optional<double> parse_number(std::string_view text) {
  const std::string copy(text);
  if (copy.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(copy.c_str(), &end);
  if (end != copy.c_str() + copy.size() || errno == ERANGE || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

std::optional<std::uint64_t> parse_unsigned(std::string_view text) {
  std::uint64_t value = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || result.ec != std::errc() || result.ptr != text.data() + text.size()) {
    return std::nullopt;
  }
  return value;
}

// splitmix64: spreads nearby seeds (1, 2, 3...) over the whole state space.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

LinkModel::Clock::duration seconds(double s) {
  return std::chrono::duration_cast<LinkModel::Clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

bool is_transparent(const LinkConfig& config) {
  return config.one_way_delay_s == 0.0 && config.jitter_s == 0.0 && config.loss == 0.0 &&
         config.bandwidth_bps == 0.0;
}

void validate(const LinkConfig& config, std::string_view origin) {
  const std::string where(origin);
  auto check = [&](double value, const char* field, bool ok, const char* expected) {
    if (!std::isfinite(value)) {
      throw LinkError(where + ": " + field + " is " + number_text(value) + ", not a finite number");
    }
    if (!ok) {
      throw LinkError(where + ": " + field + " = " + number_text(value) + " is out of range, " +
                      expected);
    }
  };
  check(config.one_way_delay_s, "delay", config.one_way_delay_s >= 0.0, "must be >= 0 s");
  check(config.jitter_s, "jitter", config.jitter_s >= 0.0, "must be >= 0 s");
  check(config.loss, "loss", config.loss >= 0.0 && config.loss <= 1.0, "must be in 0..1");
  check(config.bandwidth_bps, "bw", config.bandwidth_bps >= 0.0,
        "must be >= 0 bit/s (0 = unlimited)");
  check(config.max_queue_s, "queue", config.max_queue_s > 0.0, "must be > 0 s");
  if (config.jitter_s > config.one_way_delay_s) {
    throw LinkError(where + ": jitter " + number_text(config.jitter_s) +
                    " s exceeds the one-way delay " + number_text(config.one_way_delay_s) +
                    " s (a datagram cannot arrive before it is sent)");
  }
}

std::string_view to_string(LinkPreset preset) { return kPresetNames(preset); }

std::optional<LinkPreset> link_preset_from_string(std::string_view text) {
  return kPresetNames.parse(text);
}

LinkConfig link_preset(LinkPreset preset) {
  struct Values {
    double one_way_delay_s;
    double jitter_s;
    double loss;
  };
  // In the order of LinkPreset. The reasoning behind each number is in
  // docs/space_link.md, section Presets.
  constexpr std::array<Values, 5> kPresets{{
      {0.0, 0.0, 0.0},      // none
      {0.27, 0.01, 0.005},  // geo
      {0.5, 0.05, 0.01},    // iss
      {1.28, 0.02, 0.01},   // moon
      {3.5, 0.1, 0.02},     // etsvii
  }};
  const Values& v = kPresets[static_cast<std::size_t>(preset)];
  LinkConfig c;
  c.one_way_delay_s = v.one_way_delay_s;
  c.jitter_s = v.jitter_s;
  c.loss = v.loss;
  return c;
}

LinkConfig parse_link_config(std::string_view text) {
  const std::string where = "link " + in_quotes(text);
  const std::string_view body = trim(text);
  if (body.empty()) {
    throw LinkError(where +
                    ": empty (expected a preset such as 'moon' or "
                    "'custom:delay=0.3,jitter=0.02,loss=0.1,bw=1e6')");
  }
  const std::size_t colon = body.find(':');
  const std::string_view name = trim(body.substr(0, colon));
  LinkConfig config;
  if (name != "custom") {
    const auto preset = link_preset_from_string(name);
    if (!preset) {
      throw LinkError(where + ": unknown preset " + in_quotes(name) +
                      " (expected none, geo, iss, moon, etsvii or custom)");
    }
    config = link_preset(*preset);
  }
  if (colon != std::string_view::npos) {
    std::string_view rest = body.substr(colon + 1);
    std::array<bool, 6> seen{};
    constexpr std::array<std::string_view, 6> kKeys{"delay", "jitter", "loss",
                                                    "bw",    "queue",  "seed"};
    if (trim(rest).empty()) throw LinkError(where + ": nothing after ':'");
    while (true) {
      const std::size_t comma = rest.find(',');
      const std::string_view item = trim(rest.substr(0, comma));
      const std::size_t equals = item.find('=');
      if (item.empty()) throw LinkError(where + ": empty item in the key list");
      if (equals == std::string_view::npos) {
        throw LinkError(where + ": " + in_quotes(item) + " is not key=value");
      }
      const std::string_view key = trim(item.substr(0, equals));
      const std::string_view value = trim(item.substr(equals + 1));
      const auto k = std::find(kKeys.begin(), kKeys.end(), key);
      if (k == kKeys.end()) {
        throw LinkError(where + ": unknown key " + in_quotes(key) +
                        " (expected delay, jitter, loss, bw, queue or seed)");
      }
      const auto index = static_cast<std::size_t>(k - kKeys.begin());
      if (seen[index]) throw LinkError(where + ": key " + in_quotes(key) + " given twice");
      seen[index] = true;
      if (key == "seed") {
        const auto seed = parse_unsigned(value);
        if (!seed) {
          throw LinkError(where + ": seed expects an unsigned integer, got " + in_quotes(value));
        }
        config.seed = *seed;
      } else {
        const auto number = parse_number(value);
        if (!number) {
          throw LinkError(where + ": " + std::string(key) + " expects a number, got " +
                          in_quotes(value));
        }
        double* fields[] = {&config.one_way_delay_s, &config.jitter_s, &config.loss,
                            &config.bandwidth_bps, &config.max_queue_s};
        *fields[index] = *number;
      }
      if (comma == std::string_view::npos) break;
      rest = rest.substr(comma + 1);
    }
  }
  validate(config, where);
  return config;
}

std::string to_string(const LinkConfig& config) {
  return "custom:delay=" + number_text(config.one_way_delay_s) +
         ",jitter=" + number_text(config.jitter_s) + ",loss=" + number_text(config.loss) +
         ",bw=" + number_text(config.bandwidth_bps) + ",queue=" + number_text(config.max_queue_s) +
         ",seed=" + std::to_string(config.seed);
}

const std::vector<QosTier>& qos_tiers() {
  // Each bound is its preset's delay + jitter with some room: GEO 0.28 s,
  // ISS 0.55 s, Moon 1.30 s, ETS-VII 3.6 s (docs/qos.md).
  static const std::vector<QosTier> tiers{
      {"geo", 0.30}, {"iss", 0.60}, {"moon", 1.50}, {"etsvii", 4.00}};
  return tiers;
}

const QosTier& qos_tier(const LinkConfig& config, std::string_view origin) {
  const double arrival_s = config.one_way_delay_s + config.jitter_s;
  for (const auto& tier : qos_tiers()) {
    if (arrival_s <= tier.max_arrival_s) return tier;
  }
  throw LinkError(std::string(origin) + ": one-way delay + jitter " + number_text(arrival_s) +
                  " s is beyond the slowest QoS tier (" + std::string(qos_tiers().back().name) +
                  ", " + number_text(qos_tiers().back().max_arrival_s) +
                  " s); deploy/qos/vdr_profiles.xml has no profiles for such a link");
}

LinkSetup resolve_link_setup(const std::optional<LinkConfig>& link, const std::string& segment) {
  LinkSetup setup;
  std::string segment_text = segment;
  std::string segment_origin = "ParticipantConfig.segment";
  if (segment_text.empty()) {
    if (const char* env = std::getenv("VDR_SEGMENT"); env != nullptr && *env != '\0') {
      segment_text = env;
      segment_origin = "VDR_SEGMENT";
    }
  }
  if (!segment_text.empty()) {
    setup.segment = link_segment_from_string(segment_text);
    if (!setup.segment) {
      throw LinkError(segment_origin + "=" + in_quotes(segment_text) +
                      ": expected ground or space");
    }
  }

  std::optional<LinkConfig> config;
  if (link) {
    validate(*link, "ParticipantConfig.link");
    if (!setup.segment && !is_transparent(*link)) {
      throw LinkError("ParticipantConfig.link is set (" + to_string(*link) +
                      ") but the participant has no segment: set ParticipantConfig.segment or "
                      "VDR_SEGMENT to ground or space");
    }
    config = link;
  } else if (const char* env = std::getenv("VDR_LINK"); env != nullptr && *env != '\0') {
    try {
      config = parse_link_config(env);
    } catch (const LinkError& e) {
      throw LinkError(std::string("VDR_LINK: ") + e.what());
    }
  }
  if (setup.segment && config && !is_transparent(*config)) setup.link = config;
  return setup;
}

// ------------------------------------------------------------ model

LinkModel::LinkModel(const LinkConfig& config, std::uint64_t stream_seed)
    : config_(config), rng_(mix(config.seed ^ mix(stream_seed))) {}

std::optional<LinkModel::Clock::time_point> LinkModel::admit(Clock::time_point now,
                                                             std::size_t size_bytes) {
  // Both draws are made for every datagram, so that the sequence of losses
  // does not depend on the jitter setting and vice versa.
  const double loss_draw = unit_(rng_);
  const double jitter_draw = (2.0 * unit_(rng_) - 1.0) * config_.jitter_s;

  Clock::time_point departure = now;
  if (config_.bandwidth_bps > 0.0) {
    constexpr double kIpUdpHeaderBytes = 28.0;
    const Clock::time_point start = std::max(now, transmitter_free_);
    if (start - now > seconds(config_.max_queue_s)) {
      ++stats_.overflowed;
      return std::nullopt;
    }
    transmitter_free_ = start + seconds((static_cast<double>(size_bytes) + kIpUdpHeaderBytes) *
                                        8.0 / config_.bandwidth_bps);
    departure = transmitter_free_;
  }
  // Lost on the way: the datagram did take its turn on the transmitter.
  if (loss_draw < config_.loss) {
    ++stats_.lost;
    return std::nullopt;
  }
  const Clock::time_point due =
      std::max(departure + seconds(config_.one_way_delay_s + jitter_draw), last_due_);
  last_due_ = due;
  ++stats_.delivered;
  return due;
}

}  // namespace vdr::link
