#include <vdr/experiment/chaos.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace vdr::experiment {
namespace {

// splitmix64 (Steele, Lea, Flood 2014): small, and the same on every platform.
class Generator {
 public:
  explicit Generator(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1), 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

}  // namespace

std::uint64_t chaos_seed(std::uint64_t base, int run_index) {
  return base + static_cast<std::uint64_t>(run_index);
}

std::uint64_t parse_seed(const std::string& text, const std::string& option) {
  std::uint64_t v = 0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  const auto [end, ec] = std::from_chars(first, last, v);
  // from_chars takes no sign, blank or base prefix for an unsigned type.
  if (ec == std::errc::invalid_argument || end != last) {
    throw OptionError(option + " '" + text + "': not a non-negative integer");
  }
  if (ec == std::errc::result_out_of_range) {
    throw OptionError(option + " '" + text + "': beyond 18446744073709551615");
  }
  return v;
}

std::optional<ChaosFrom> chaos_from_string(const std::string& text) {
  if (text == "attach") return ChaosFrom::kAttach;
  if (text == "contact") return ChaosFrom::kContact;
  return std::nullopt;
}

double chaos_window_s(const glove::OperatorConfig& op, double loop_round_trip_s) {
  return loop_round_trip_s + op.reaction_time_s + op.lift.duration_s + op.carry.duration_s +
         op.place_duration_s;
}

std::vector<PlannedKill> plan_kills(int count, const std::vector<std::string>& services,
                                    double window_s, double min_gap_s, std::uint64_t seed) {
  if (count < 0) throw std::invalid_argument("plan_kills: negative count");
  if (count == 0) return {};
  if (services.empty()) throw std::invalid_argument("plan_kills: no services to kill");
  if (!std::isfinite(window_s) || window_s < 0.0 || !std::isfinite(min_gap_s) || min_gap_s < 0.0) {
    throw std::invalid_argument("plan_kills: the window and the gap must be finite and >= 0");
  }
  // Sorted uniform draws in the window less the gaps, then the gaps put back
  // in: uniform over the schedules that keep the gaps.
  const double gap = std::min(min_gap_s, window_s / count);
  const double free_s = window_s - gap * (count - 1);
  Generator g(seed);
  std::vector<double> times(static_cast<std::size_t>(count));
  for (double& t : times) t = g.uniform() * free_s;
  std::sort(times.begin(), times.end());
  std::vector<PlannedKill> out;
  for (int i = 0; i < count; ++i) {
    PlannedKill k;
    k.at_s = times[static_cast<std::size_t>(i)] + gap * i;
    const auto pick = static_cast<std::size_t>(g.uniform() * static_cast<double>(services.size()));
    k.service = services[std::min(pick, services.size() - 1)];
    out.push_back(k);
  }
  return out;
}

void check_chaos_services(const Topology& topology, const std::vector<std::string>& services) {
  for (const auto& name : services) {
    const auto it = std::find_if(topology.services.begin(), topology.services.end(),
                                 [&](const TopologyService& s) { return s.name == name; });
    const std::string where = "--chaos-services: " + topology.file.string() + ": ";
    if (it == topology.services.end()) {
      throw OptionError(where + "no service '" + name + "'");
    }
    if (it->restart == launcher::RestartMode::kNever) {
      throw OptionError(where + "service " + name +
                        " has no restart policy (restart: never); a killed " + name +
                        " would stay down: give it restart: on-failure");
    }
  }
}

}  // namespace vdr::experiment
