#include "verbs.hpp"

#include "yaml.hpp"

#include <vdr/dds/discovery.hpp>
#include <vdr/dds/shutdown.hpp>
#include <vdr/msg_json/msg_json.hpp>
#include <vdr/stats/stats.hpp>
#include <vdr/topics/topics.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <deque>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <type_traits>
#include <vector>

namespace vdr::monitor {

using json = nlohmann::ordered_json;

namespace {

constexpr std::array<const char*, 5> kStageNames{"glove", "kinematics", "collision", "force",
                                                 "grasp"};

template <class T>
struct Tag {
  using type = T;
};

// Calls f(Tag<T>, reader QoS class, pipeline stage of the writer) for the
// topic's type. The reader classes are those the summary uses: they match
// every writer of the system (docs/tools.md).
template <class F>
void with_topic(const std::string& topic, F&& f) {
  using dds::QosClass;
  namespace t = topics;
  if (topic == t::kHandCommand) return f(Tag<msg::HandCommand>{}, QosClass::kMonitor, 0);
  if (topic == t::kHandState) return f(Tag<msg::HandState>{}, QosClass::kMonitor, 1);
  if (topic == t::kContactSet) return f(Tag<msg::ContactSet>{}, QosClass::kMonitor, 2);
  if (topic == t::kContactForces) return f(Tag<msg::ContactForces>{}, QosClass::kMonitor, 3);
  if (topic == t::kGraspStatus) return f(Tag<msg::GraspStatus>{}, QosClass::kMonitor, 4);
  if (topic == t::kGraspEvent) return f(Tag<msg::GraspEvent>{}, QosClass::kEvent, 4);
  if (topic == t::kObjectState) return f(Tag<msg::ObjectState>{}, QosClass::kState, 4);
  // The robot is no pipeline stage: its headers carry the command's glove stamp.
  if (topic == t::kRobotState) return f(Tag<msg::RobotState>{}, QosClass::kMonitor, 0);
  if (topic == t::kCommandAck) return f(Tag<msg::CommandAck>{}, QosClass::kMonitor, 0);
  throw std::invalid_argument("unknown topic '" + topic + "'");
}

std::uint64_t stage_stamp(const msg::StageStamps& s, std::size_t stage) {
  const std::uint64_t all[] = {s.glove_ns(), s.kinematics_ns(), s.collision_ns(), s.force_ns(),
                               s.grasp_ns()};
  return stage < 5 ? all[stage] : 0;
}

// The CDR size the writer put on the wire: payload plus the 4-byte
// encapsulation header, as the generated type support computes it.
template <class T>
std::size_t serialized_size(const T& sample) {
  return T::getCdrSerializedSize(sample) + 4;
}

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

json optional_seconds(const std::optional<double>& s) {
  return s ? json(*s) : json(nullptr);  // null: infinite
}

json qos_json(const dds::Endpoint& e) {
  const auto& q = e.qos;
  json j = {{"reliability", q.reliability},
            {"durability", q.durability},
            {"deadline_s", optional_seconds(q.deadline_s)},
            {"ownership", q.ownership}};
  if (q.ownership_strength) j["ownership_strength"] = *q.ownership_strength;
  j["liveliness"] = q.liveliness;
  j["liveliness_lease_s"] = optional_seconds(q.liveliness_lease_s);
  j["lifespan_s"] = optional_seconds(q.lifespan_s);
  j["destination_order"] = q.destination_order;
  j["partitions"] = q.partitions;
  // Not in RTPS discovery data: only the endpoint's own process knows it.
  j["history"] = "not announced";
  return j;
}

json endpoint_json(const dds::Endpoint& e) {
  return {{"kind", std::string(dds::to_string(e.kind))},
          {"participant", e.participant_name},
          {"participant_guid", e.participant_guid},
          {"vendor", e.vendor},
          {"guid", e.guid},
          {"type", e.type},
          {"qos", qos_json(e)}};
}

std::string seconds_text(const std::optional<double>& s) {
  if (!s) return "inf";
  std::ostringstream out;
  out << *s << "s";
  return out.str();
}

std::string qos_line(const dds::Endpoint& e) {
  const auto& q = e.qos;
  std::ostringstream out;
  out << q.reliability << " " << q.durability << " deadline " << seconds_text(q.deadline_s) << " "
      << q.ownership;
  if (q.ownership_strength && q.ownership == "EXCLUSIVE")
    out << "(" << *q.ownership_strength << ")";
  out << " liveliness " << q.liveliness << " " << seconds_text(q.liveliness_lease_s);
  return out.str();
}

std::string participant_label(const dds::Endpoint& e) {
  if (!e.participant_name.empty()) return e.participant_name;
  // Participants need not announce a name (Cyclone DDS's tools do not).
  return e.vendor.empty() ? "(participant not discovered)" : "(unnamed)";
}

// Discovery for `wait_s` seconds (or until a signal), then its endpoints.
std::vector<dds::Endpoint> discover(const dds::ParticipantConfig& config, double wait_s,
                                    std::vector<dds::DiscoveredParticipant>* participants) {
  dds::Participant participant(config);
  dds::Discovery discovery(participant, config.name);
  dds::sleep_or_shutdown(std::chrono::milliseconds(static_cast<long>(wait_s * 1000)));
  if (participants != nullptr) *participants = discovery.participants();
  return discovery.endpoints();
}

}  // namespace

std::optional<std::string> resolve_topic(const std::string& name) {
  for (const topics::Topic& t : topics::kAll) {
    if (name == t.name || "vdr/" + name == t.name) return std::string(t.name);
  }
  return std::nullopt;
}

std::string known_topics() {
  std::string out;
  for (const topics::Topic& t : topics::kAll)
    out += (out.empty() ? "" : ", ") + std::string(t.name);
  return out;
}

// ---------------------------------------------------------------------- list

int run_list(const dds::ParticipantConfig& config, const DiscoveryOptions& options) {
  std::vector<dds::DiscoveredParticipant> participants;
  const auto endpoints = discover(config, options.wait_s, &participants);
  std::map<std::string, std::vector<const dds::Endpoint*>> by_topic;
  for (const auto& e : endpoints) by_topic[e.topic].push_back(&e);
  if (options.json) {
    json j = {{"domain", dds::resolve_domain_id(config.domain_id)}};
    json ps = json::array();
    for (const auto& p : participants) {
      ps.push_back({{"name", p.name}, {"vendor", p.vendor}, {"guid", p.guid}});
    }
    j["participants"] = std::move(ps);
    json topics = json::array();
    for (const auto& [topic, list] : by_topic) {
      json t = {{"name", topic},
                {"types", json::array()},
                {"writers", json::array()},
                {"readers", json::array()}};
      for (const auto* e : list) {
        if (std::find(t["types"].begin(), t["types"].end(), e->type) == t["types"].end()) {
          t["types"].push_back(e->type);
        }
        t[e->kind == dds::EndpointKind::kWriter ? "writers" : "readers"].push_back(
            endpoint_json(*e));
      }
      topics.push_back(std::move(t));
    }
    j["topics"] = std::move(topics);
    std::cout << j.dump(2) << std::endl;
    return 0;
  }
  if (by_topic.empty()) std::cout << "no topics discovered\n";
  std::size_t name_width = 0;
  for (const auto& e : endpoints) name_width = std::max(name_width, participant_label(e).size());
  for (const auto& [topic, list] : by_topic) {
    std::cout << topic << "  [" << list.front()->type << "]\n";
    for (const auto* e : list) {
      std::cout << "  " << std::left << std::setw(7) << dds::to_string(e->kind)
                << std::setw(static_cast<int>(name_width + 2)) << participant_label(*e)
                << std::right << qos_line(*e);
      if (e->vendor != "eProsima Fast DDS") std::cout << "  (" << e->vendor << ")";
      if (e->type != list.front()->type) std::cout << "  type " << e->type;
      std::cout << "\n";
    }
  }
  std::cout << std::flush;
  return 0;
}

// ---------------------------------------------------------------------- info

int run_info(const dds::ParticipantConfig& config, const std::string& topic,
             const DiscoveryOptions& options) {
  std::vector<dds::Endpoint> endpoints;
  for (auto& e : discover(config, options.wait_s, nullptr)) {
    if (e.topic == topic) endpoints.push_back(std::move(e));
  }
  if (endpoints.empty()) {
    std::cerr << "vdr-monitor info: topic '" << topic << "': no writer or reader discovered on "
              << "domain " << dds::resolve_domain_id(config.domain_id) << " within "
              << options.wait_s << " s (project topics: " << known_topics() << ")\n";
    return 1;
  }
  json problems = json::array();
  for (const auto& w : endpoints) {
    if (w.kind != dds::EndpointKind::kWriter) continue;
    for (const auto& r : endpoints) {
      if (r.kind != dds::EndpointKind::kReader) continue;
      auto list = dds::incompatibilities(w.qos, r.qos);
      // Not a QoS policy, but it keeps the pair from matching just the same.
      if (w.type != r.type) list.push_back({"TYPE_NAME", w.type, r.type});
      for (const auto& i : list) {
        problems.push_back({{"policy", i.policy},
                            {"offered", i.offered},
                            {"requested", i.requested},
                            {"writer", {{"participant", w.participant_name}, {"guid", w.guid}}},
                            {"reader", {{"participant", r.participant_name}, {"guid", r.guid}}}});
      }
    }
  }
  if (options.json) {
    json j = {{"topic", topic}, {"endpoints", json::array()}, {"incompatibilities", problems}};
    for (const auto& e : endpoints) j["endpoints"].push_back(endpoint_json(e));
    std::cout << j.dump(2) << std::endl;
    return 0;
  }
  std::size_t writers = 0;
  for (const auto& e : endpoints) writers += e.kind == dds::EndpointKind::kWriter ? 1 : 0;
  std::cout << "topic: " << topic << "\nwriters: " << writers
            << "\nreaders: " << endpoints.size() - writers << "\n";
  for (const auto& e : endpoints) {
    const auto& q = e.qos;
    std::cout << "\n"
              << dds::to_string(e.kind) << " of " << participant_label(e) << " (" << e.vendor
              << ")\n  guid: " << e.guid << "\n  type: " << e.type
              << "\n  reliability: " << q.reliability << "\n  durability: " << q.durability
              << "\n  deadline: " << seconds_text(q.deadline_s) << "\n  ownership: " << q.ownership;
    if (q.ownership_strength && q.ownership == "EXCLUSIVE") {
      std::cout << " (strength " << *q.ownership_strength << ")";
    }
    std::cout << "\n  liveliness: " << q.liveliness << ", lease "
              << seconds_text(q.liveliness_lease_s)
              << "\n  lifespan: " << seconds_text(q.lifespan_s)
              << "\n  destination order: " << q.destination_order << "\n  partitions:";
    for (const auto& p : q.partitions) std::cout << " " << p;
    if (q.partitions.empty()) std::cout << " (default)";
    std::cout << "\n  history: not announced in discovery\n";
  }
  std::cout << "\nincompatibilities:";
  if (problems.empty()) std::cout << " none";
  std::cout << "\n";
  for (const auto& p : problems) {
    std::cout << "  " << p["policy"].get<std::string>() << ": writer of "
              << p["writer"]["participant"].get<std::string>() << " offers "
              << p["offered"].get<std::string>() << ", reader of "
              << p["reader"]["participant"].get<std::string>() << " requests "
              << p["requested"].get<std::string>() << "\n";
  }
  std::cout << std::flush;
  return 0;
}

// ---------------------------------------------------------------------- echo

namespace {

// Stops once `limit` items were counted (0: never), at --duration, or at a signal.
class StopRule {
 public:
  StopRule(std::size_t limit, double duration_s) : limit_(limit), duration_s_(duration_s) {}
  bool done(std::size_t counted) const {
    if (dds::shutdown_requested()) return true;
    if (limit_ > 0 && counted >= limit_) return true;
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start_;
    return duration_s_ > 0 && elapsed.count() >= duration_s_;
  }

 private:
  std::size_t limit_;
  double duration_s_;
  std::chrono::steady_clock::time_point start_{std::chrono::steady_clock::now()};
};

}  // namespace

int run_echo(const dds::ParticipantConfig& config, const std::string& topic,
             const StreamOptions& options) {
  const std::size_t limit = options.once ? 1 : options.count;
  if (!options.object_id.empty() && topic != topics::kObjectState) {
    std::cerr << "vdr-monitor echo: --object-id filters " << topics::kObjectState << " only, not '"
              << topic << "'\n";
    return 2;
  }
  int code = 0;
  with_topic(topic, [&](auto tag, dds::QosClass qos, int) {
    using T = typename decltype(tag)::type;
    std::mutex mutex;
    std::size_t printed = 0;
    StopRule stop(limit, options.duration_s);
    dds::Participant participant(config);
    dds::Reader<T> reader(participant, topic, qos, [&](const T& s, const dds::SampleInfo&) {
      if (!options.source_id.empty() && s.source_id().to_string() != options.source_id) return;
      if constexpr (std::is_same_v<T, msg::ObjectState>) {
        if (!options.object_id.empty() && s.object_id().to_string() != options.object_id) return;
      }
      const json j = msg_json::to_json(s);
      std::lock_guard<std::mutex> lock(mutex);
      if (limit > 0 && printed >= limit) return;
      if (options.yaml) {
        std::cout << to_yaml(j) << "---" << std::endl;
      } else {
        std::cout << j.dump() << std::endl;
      }
      ++printed;
    });
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (stop.done(printed)) break;
      }
      dds::sleep_or_shutdown(std::chrono::milliseconds(20));
    }
    std::lock_guard<std::mutex> lock(mutex);
    if (limit > 0 && printed < limit && !dds::shutdown_requested()) code = 1;
  });
  if (code != 0) std::cerr << "vdr-monitor echo: fewer samples than asked for before --duration\n";
  return code;
}

// ------------------------------------------------------------ hz, delay, bw

namespace {

struct Observation {
  std::int64_t arrival_ns{0};  // steady clock, for periods
  std::size_t bytes{0};
  std::int64_t e2e_ns{0};       // glove sample -> reception here (system clock); 0: no stamp
  std::int64_t delivery_ns{0};  // this stage's publish -> reception here
  std::vector<std::pair<std::string, std::int64_t>> hops;  // consecutive stage stamps
};

// An empty window reads as zeros, as before any sample.
vdr::stats::Summary summarize(const std::vector<double>& v) {
  if (v.empty()) return {};
  return vdr::stats::summarize(v);
}

json summary_json(const vdr::stats::Summary& s) {
  return {{"mean", s.mean}, {"min", s.min}, {"max", s.max}, {"std_dev", s.std_dev}, {"n", s.count}};
}

// A report of the window, or nullopt while it holds too few samples.
std::optional<json> report(const std::string& verb, const std::string& topic,
                           const std::deque<Observation>& w) {
  json j = {{"topic", topic}, {"verb", verb}, {"window", w.size()}};
  if (verb == "hz" || verb == "bw") {
    if (w.size() < 2) return std::nullopt;
    const double span_s = static_cast<double>(w.back().arrival_ns - w.front().arrival_ns) * 1e-9;
    if (span_s <= 0) return std::nullopt;
    if (verb == "hz") {
      std::vector<double> periods;
      for (std::size_t i = 1; i < w.size(); ++i) {
        periods.push_back(static_cast<double>(w[i].arrival_ns - w[i - 1].arrival_ns) * 1e-9);
      }
      const vdr::stats::Summary p = summarize(periods);
      j["rate_hz"] = 1.0 / p.mean;
      j["period_s"] = summary_json(p);
    } else {
      std::vector<double> sizes;
      double after_first = 0;
      for (std::size_t i = 0; i < w.size(); ++i) {
        sizes.push_back(static_cast<double>(w[i].bytes));
        if (i > 0) after_first += static_cast<double>(w[i].bytes);
      }
      // Bytes that arrived over the span between the first and the last sample.
      j["bytes_per_s"] = after_first / span_s;
      j["size_bytes"] = summary_json(summarize(sizes));
    }
    return j;
  }
  // delay
  std::vector<double> e2e, delivery;
  std::map<std::string, std::vector<double>> hops;
  std::vector<std::string> hop_order;
  for (const auto& o : w) {
    if (o.e2e_ns != 0) e2e.push_back(static_cast<double>(o.e2e_ns) * 1e-9);
    if (o.delivery_ns != 0) delivery.push_back(static_cast<double>(o.delivery_ns) * 1e-9);
    for (const auto& [name, ns] : o.hops) {
      auto [it, fresh] = hops.try_emplace(name);
      if (fresh) hop_order.push_back(name);
      it->second.push_back(static_cast<double>(ns) * 1e-9);
    }
  }
  if (e2e.empty() && delivery.empty()) return std::nullopt;
  j["e2e_s"] = summary_json(summarize(e2e));
  json h = json::object();
  for (const auto& name : hop_order) h[name] = summary_json(summarize(hops[name]));
  j["hops_s"] = std::move(h);
  j["delivery_s"] = summary_json(summarize(delivery));
  return j;
}

std::string ms(double s) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3) << s * 1e3 << " ms";
  return out.str();
}

std::string bytes_text(double b) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2);
  if (b >= 1e6) {
    out << b / 1e6 << " MB";
  } else if (b >= 1e3) {
    out << b / 1e3 << " KB";
  } else {
    out << b << " B";
  }
  return out.str();
}

void print_human(const json& j) {
  const std::string verb = j["verb"];
  const auto n = j["window"].get<std::size_t>();
  std::ostringstream out;
  out << std::fixed;
  if (verb == "hz") {
    const auto& p = j["period_s"];
    out << std::setprecision(3) << "average rate: " << j["rate_hz"].get<double>() << " Hz\n"
        << "\tmin: " << ms(p["min"]) << " max: " << ms(p["max"]) << " std dev: " << ms(p["std_dev"])
        << " window: " << n << "\n";
  } else if (verb == "bw") {
    const auto& s = j["size_bytes"];
    out << bytes_text(j["bytes_per_s"].get<double>()) << "/s from " << n << " messages\n"
        << "\tmessage size mean: " << bytes_text(s["mean"]) << " min: " << bytes_text(s["min"])
        << " max: " << bytes_text(s["max"]) << "\n";
  } else {
    auto line = [&](const std::string& label, const json& s) {
      if (s["n"].get<std::size_t>() == 0) return;
      out << "\t" << std::left << std::setw(26) << label << std::right << "mean " << ms(s["mean"])
          << "  min " << ms(s["min"]) << "  max " << ms(s["max"]) << "  std dev "
          << ms(s["std_dev"]) << "\n";
    };
    out << "window: " << n << "\n";
    line("end to end (glove sample)", j["e2e_s"]);
    for (const auto& [name, s] : j["hops_s"].items()) line(name, s);
    line("delivery (to here)", j["delivery_s"]);
  }
  std::cout << out.str() << std::flush;
}

}  // namespace

int run_rates(const dds::ParticipantConfig& config, const std::string& verb,
              const std::string& topic, const StreamOptions& options) {
  const std::size_t limit = options.once ? 1 : options.count;
  std::mutex mutex;
  std::deque<Observation> window;
  std::size_t reports = 0;
  with_topic(topic, [&](auto tag, dds::QosClass qos, int stage) {
    using T = typename decltype(tag)::type;
    const auto this_stage = static_cast<std::size_t>(stage);
    StopRule stop(limit, options.duration_s);
    dds::Participant participant(config);
    dds::Reader<T> reader(participant, topic, qos, [&](const T& s, const dds::SampleInfo& info) {
      Observation o;
      o.arrival_ns = steady_ns();
      if (verb == "bw") o.bytes = serialized_size(s);
      if (verb == "delay") {
        const auto& h = s.header();
        const auto signed_ns = [](std::uint64_t a, std::uint64_t b) {
          return static_cast<std::int64_t>(a) - static_cast<std::int64_t>(b);
        };
        if (h.source_stamp_ns() != 0) {
          o.e2e_ns = info.reception_stamp_ns - static_cast<std::int64_t>(h.source_stamp_ns());
        }
        // Each hop is a stage's publish minus the previous stage's (or the
        // glove sample time for the glove itself).
        std::uint64_t previous = h.source_stamp_ns();
        std::string previous_name = "sample";
        for (std::size_t i = 0; i <= this_stage; ++i) {
          const std::uint64_t stamp = stage_stamp(h.stages(), i);
          if (stamp == 0) continue;
          if (previous != 0) {
            o.hops.emplace_back(previous_name + " -> " + kStageNames[i],
                                signed_ns(stamp, previous));
          }
          previous = stamp;
          previous_name = kStageNames[i];
        }
        const std::uint64_t mine = stage_stamp(h.stages(), this_stage);
        if (mine != 0) o.delivery_ns = info.reception_stamp_ns - static_cast<std::int64_t>(mine);
      }
      std::lock_guard<std::mutex> lock(mutex);
      window.push_back(std::move(o));
      while (window.size() > options.window) window.pop_front();
    });
    auto next = std::chrono::steady_clock::now();
    for (;;) {
      next += std::chrono::milliseconds(static_cast<long>(options.interval_s * 1000));
      while (std::chrono::steady_clock::now() < next && !stop.done(reports)) {
        dds::sleep_or_shutdown(std::chrono::milliseconds(20));
      }
      if (stop.done(reports)) break;
      std::optional<json> r;
      {
        std::lock_guard<std::mutex> lock(mutex);
        r = report(verb, topic, window);
      }
      if (!r) {
        if (!options.json) std::cout << "no samples of " << topic << " yet" << std::endl;
        continue;
      }
      ++reports;
      if (options.json) {
        std::cout << r->dump() << std::endl;
      } else {
        print_human(*r);
      }
    }
  });
  if (limit > 0 && reports < limit && !dds::shutdown_requested()) {
    std::cerr << "vdr-monitor " << verb << ": " << reports << " of " << limit
              << " reports before --duration (too few samples of " << topic << ")\n";
    return 1;
  }
  return 0;
}

}  // namespace vdr::monitor
