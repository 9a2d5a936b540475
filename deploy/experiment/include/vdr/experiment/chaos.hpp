#pragma once
// The chaos sweep of the space-link experiment (docs/experiments.md, "Chaos"):
// which services may be killed, when each kill of a run falls and which
// service it hits, from a seed; what a kill did. Pure: vdr-experiment reads
// the launcher's state.json and sends the signals.

#include <vdr/experiment/topology.hpp>
#include <vdr/glove/operator_source.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vdr::experiment {

// Most kills one run may ask for: the launcher's default budget is 5 restarts
// of a service within 60 s, and a run lasts about 20 s.
inline constexpr int kMaxChaosKills = 20;
// The stages that come back from a kill -9 without changing the run: the grasp
// service from its checkpoint, the others from what their inputs still hold.
// The glove is left out: the closed-loop operator model cannot resume (its
// perception and phase die with it) and ends the run instead.
inline constexpr const char* kDefaultChaosServices = "grasp,force,collision,kinematics";
// Least time between two kills of a run, s: a killed service is running
// again within 1 s, so each kill hits a pipeline that had come back.
inline constexpr double kChaosMinGapS = 1.0;
// How long after its planned time a kill may wait for its service to be
// running (between an exit and its restart it has no process), s.
inline constexpr double kChaosRetryS = 2.0;

// The seed of run `run_index`'s kill schedule: base + run_index, so that a
// sweep is reproducible and each run differs (base 0: the run's index, as
// its link's seed).
std::uint64_t chaos_seed(std::uint64_t base, int run_index);

// "--chaos-seed 42": a decimal integer in [0, 2^64). Throws OptionError
// naming `option` (a sign, blanks or anything but digits included).
std::uint64_t parse_seed(const std::string& text, const std::string& option);

// Where a run's chaos window opens, as the recorder (beside the grasp
// service) sees it.
enum class ChaosFrom {
  kAttach,   // the first ATTACHED GraspEvent: the window covers the carry
  kContact,  // the first fingertip contact: the closing, the attach, the lift
};
// "attach", "contact"; nullopt for anything else.
std::optional<ChaosFrom> chaos_from_string(const std::string& text);

// How long the chaos window of a run lasts, s: the operator's perception
// round trip (`loop_round_trip_s`: twice the one-way delay when the glove and
// the grasp service are in different segments, else 0), its reaction time,
// then the lift, the carry and the place of the operator file. Counted from
// the attach it ends when the object has been put down: every kill hits the
// object on the palm. Counted from the first contact it ends no later (the
// attach comes after the first contact).
double chaos_window_s(const glove::OperatorConfig& op, double loop_round_trip_s);

struct PlannedKill {
  double at_s{0.0};  // after the window opened
  std::string service;
};

// `count` kills in [0, window_s): sorted times drawn uniformly with at least
// min_gap_s between two (less when the window is too short for that: then
// window_s / count), each hitting one of `services` drawn uniformly. The same
// arguments give the same schedule on every platform (its own generator, no
// std distribution). Throws std::invalid_argument for a negative count, no
// services with count > 0, or a window or gap that is negative or not finite.
std::vector<PlannedKill> plan_kills(int count, const std::vector<std::string>& services,
                                    double window_s, double min_gap_s, std::uint64_t seed);

// Refuses chaos on a topology that lacks one of `services`, or where one has
// no restart policy (a killed service would stay down and the run would end
// as a failure of the deployment, not of the system). Throws OptionError
// naming --chaos-services, the file and the service.
void check_chaos_services(const Topology& topology, const std::vector<std::string>& services);

}  // namespace vdr::experiment
