#include <vdr/glove/operator_source.hpp>

#include <vdr/core/enum_names.hpp>
#include <vdr/glove/error.hpp>

#include "pose.hpp"
#include "scenario_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace vdr::glove {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Largest closure the model may command: twice the closed hand is far past
// every joint limit of a real hand; more is a typing error.
constexpr double kMaxClosureLimit = 2.0;
constexpr double kMaxReactionTimeS = 10.0;

std::string format(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

double positive(const yaml::Reader& r, const YAML::Node& node, const std::string& path,
                const char* what) {
  const double v = r.number(node, path);
  if (!(v > 0.0)) r.fail(node, path, std::string(what) + " " + format(v) + " must be > 0");
  return v;
}

WristMotion read_motion(const yaml::Reader& r, const YAML::Node& root, const char* key,
                        bool with_offset) {
  WristMotion m;
  const YAML::Node node = r.require(root, "", key);
  if (with_offset) {
    r.check_keys(node, key, {"offset_m", "duration_s"});
    m.offset_m = r.vector3(r.require(node, key, "offset_m"), std::string(key) + ".offset_m");
  } else {
    r.check_keys(node, key, {"duration_s"});
  }
  m.duration_s = detail::read_duration(r, r.require(node, key, "duration_s"),
                                       std::string(key) + ".duration_s", "duration");
  return m;
}

}  // namespace

std::string_view to_string(OperatorPhase phase) {
  static constexpr auto kNames = core::enum_names<OperatorPhase>(
      "reach", "close", "hold", "lift", "carry", "place", "release", "retreat", "give_up_open",
      "give_up_retreat", "await_feedback", "done");
  static_assert(kNames.size() == static_cast<std::size_t>(OperatorPhase::kDone) + 1);
  return kNames(phase);
}

std::string_view to_string(OperatorOutcome outcome) {
  static constexpr auto kNames =
      core::enum_names<OperatorOutcome>("running", "completed", "gave_up");
  static_assert(kNames.size() == static_cast<std::size_t>(OperatorOutcome::kGaveUp) + 1);
  return kNames(outcome);
}

// --- Configuration ----------------------------------------------------------

OperatorConfig OperatorConfig::from_yaml_file(const std::string& path) {
  return from_yaml_string(yaml::read_file(path, detail::kRaise), path);
}

OperatorConfig OperatorConfig::from_yaml_string(const std::string& yaml,
                                                const std::string& source_name) {
  const auto [r, root] = yaml::parse_document(yaml, source_name, detail::kRaise);
  r.check_keys(root, "",
               {"profile", "hand", "initial", "reach", "reaction_time_s", "perception", "close",
                "hold", "lift", "carry", "place", "release", "retreat", "finish"});
  OperatorConfig c;
  c.source = source_name;

  c.profile = detail::read_profile(r, root, c.profile);
  // Hand poses, as in a scenario file.
  detail::read_hand_poses(r, root, c.joints, c.open_rad, c.closed_rad);

  c.initial_closure = detail::read_initial(r, root, c.initial_position_m, c.initial_orientation);

  // The reach: scripted steps from the initial state to the pre-grasp pose.
  const YAML::Node reach = r.require(root, "", "reach");
  r.require_sequence(reach, "reach");
  if (reach.size() == 0) r.fail(reach, "reach", "at least one step is required");
  Eigen::Vector3d position_m = c.initial_position_m;
  Eigen::Quaterniond orientation = c.initial_orientation;
  double closure = c.initial_closure;
  for (std::size_t i = 0; i < reach.size(); ++i) {
    const YAML::Node item = reach[i];
    const std::string path = yaml::index_path("reach", i);
    r.check_keys(item, path, {"segment", "duration_s", "wrist", "closure"});
    ReachStep step;
    const YAML::Node name_node = r.require(item, path, "segment");
    const std::string name = r.text(name_node, path + ".segment");
    const auto segment = core::segment_from_string(name);
    if (!segment || (*segment != core::Segment::kMove && *segment != core::Segment::kApproach)) {
      r.fail(name_node, path + ".segment",
             "segment '" + name + "' cannot be part of the reach (expected move or approach)");
    }
    step.segment = *segment;
    step.duration_s = detail::read_duration(r, r.require(item, path, "duration_s"),
                                            path + ".duration_s", "duration");
    if (const YAML::Node w = item["wrist"]; w) {
      detail::read_wrist(r, w, path + ".wrist", false, position_m, orientation);
    }
    if (const YAML::Node cl = item["closure"]; cl) {
      closure = detail::read_closure(r, cl, path + ".closure");
    }
    step.position_m = position_m;
    step.orientation = orientation;
    step.closure = closure;
    c.reach.push_back(step);
  }

  if (const YAML::Node rt = root["reaction_time_s"]; rt) {
    c.reaction_time_s = r.number(rt, "reaction_time_s");
    if (c.reaction_time_s < 0.0 || c.reaction_time_s > kMaxReactionTimeS) {
      r.fail(rt, "reaction_time_s",
             "reaction time " + format(c.reaction_time_s) + " s outside [0, " +
                 format(kMaxReactionTimeS) + "]");
    }
  }

  const YAML::Node perception = r.require(root, "", "perception");
  r.check_keys(perception, "perception", {"object", "fingertip_links"});
  c.object = r.text(r.require(perception, "perception", "object"), "perception.object");
  const YAML::Node tips = r.require(perception, "perception", "fingertip_links");
  r.require_sequence(tips, "perception.fingertip_links");
  if (tips.size() == 0) r.fail(tips, "perception.fingertip_links", "at least one link is required");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < tips.size(); ++i) {
    const std::string path = yaml::index_path("perception.fingertip_links", i);
    const std::string link = r.text(tips[i], path);
    if (!seen.insert(link).second) r.fail(tips[i], path, "link '" + link + "' listed twice");
    c.fingertip_links.push_back(link);
  }

  const YAML::Node close = r.require(root, "", "close");
  r.check_keys(close, "close", {"rate_per_s", "target_force_n", "max_closure"});
  c.close_rate_per_s = positive(r, r.require(close, "close", "rate_per_s"), "close.rate_per_s",
                                "closing rate (closure per s)");
  c.target_force_n = positive(r, r.require(close, "close", "target_force_n"),
                              "close.target_force_n", "target force (N)");
  const YAML::Node max_node = r.require(close, "close", "max_closure");
  c.max_closure = r.number(max_node, "close.max_closure");
  const double reach_closure = c.reach.back().closure;
  if (!(c.max_closure > reach_closure) || c.max_closure > kMaxClosureLimit) {
    r.fail(max_node, "close.max_closure",
           "closure " + format(c.max_closure) + " must be above the reach's last closure " +
               format(reach_closure) + " and at most " + format(kMaxClosureLimit));
  }

  const YAML::Node hold = r.require(root, "", "hold");
  r.check_keys(hold, "hold", {"timeout_s"});
  c.hold_timeout_s =
      detail::read_duration(r, r.require(hold, "hold", "timeout_s"), "hold.timeout_s", "timeout");

  c.lift = read_motion(r, root, "lift", true);
  c.carry = read_motion(r, root, "carry", true);
  c.place_duration_s = read_motion(r, root, "place", false).duration_s;
  c.release_duration_s = read_motion(r, root, "release", false).duration_s;
  c.retreat = read_motion(r, root, "retreat", true);

  const YAML::Node finish = r.require(root, "", "finish");
  r.check_keys(finish, "finish", {"feedback_timeout_s"});
  c.feedback_timeout_s = detail::read_duration(r, r.require(finish, "finish", "feedback_timeout_s"),
                                               "finish.feedback_timeout_s", "timeout");
  return c;
}

double OperatorConfig::reach_duration_s() const {
  double sum = 0.0;
  for (const auto& s : reach) sum += s.duration_s;
  return sum;
}

// --- The model --------------------------------------------------------------

OperatorSource::OperatorSource(OperatorConfig config)
    : config_(std::move(config)),
      start_position_m_(config_.initial_position_m),
      start_orientation_(config_.initial_orientation),
      start_closure_(config_.initial_closure),
      stop_closure_(kNaN),
      force_command_time_s_(-kInf),
      status_command_time_s_(-kInf),
      feedback_command_time_s_(-kInf),
      await_from_s_(kInf),
      duration_s_(kInf) {
  if (config_.reach.empty()) throw std::invalid_argument("OperatorSource: the reach is empty");
  history_.push_back({0.0, OperatorPhase::kReach, "start"});
}

OperatorSource OperatorSource::from_yaml_file(const std::string& path) {
  return OperatorSource(OperatorConfig::from_yaml_file(path));
}

void OperatorSource::perceive(const Perception& p) {
  if (!std::isfinite(p.arrival_s) || !std::isfinite(p.command_time_s)) {
    throw std::invalid_argument(
        "OperatorSource::perceive: arrival_s and command_time_s must be "
        "finite");
  }
  if (p.fingertip_force_n) {
    const double f = *p.fingertip_force_n;
    if (std::isnan(f)) {
      rejects_.add(RejectReason::kNotANumber);
      return;
    }
    if (std::isinf(f)) {
      rejects_.add(RejectReason::kInfinite);
      return;
    }
    if (f < 0.0) {
      rejects_.add(RejectReason::kOutOfRange);
      return;
    }
  }
  // Sorted by arrival, ties in feeding order.
  const auto it = std::upper_bound(pending_.begin(), pending_.end(), p.arrival_s,
                                   [](double a, const Perception& q) { return a < q.arrival_s; });
  pending_.insert(it, p);
}

std::optional<GloveSample> OperatorSource::sample_at(double t_s) {
  if (std::isnan(t_s)) throw std::invalid_argument("OperatorSource::sample_at: t_s is NaN");
  if (sampled_ && t_s < now_s_) {
    std::ostringstream m;
    m << "OperatorSource::sample_at: t_s " << t_s << " s is before the previous call's " << now_s_
      << " s";
    throw std::invalid_argument(m.str());
  }
  sampled_ = true;
  advance_to(t_s);
  if (phase_ == OperatorPhase::kDone && !std::isfinite(duration_s_)) duration_s_ = t_s;

  Eigen::Vector3d position_m;
  Eigen::Quaterniond orientation;
  double closure = 0.0;
  state_at(t_s, position_m, orientation, closure);
  GloveSample sample;
  sample.time_s = t_s;
  sample.segment = segment_now();
  sample.closure = closure;
  sample.T_world_wrist = detail::make_pose(position_m, orientation);
  sample.joints.resize(config_.joints.size());
  for (std::size_t j = 0; j < config_.joints.size(); ++j) {
    sample.joints[j].joint = config_.joints[j];
    sample.joints[j].position_rad =
        config_.open_rad[j] + closure * (config_.closed_rad[j] - config_.open_rad[j]);
  }
  return sample;
}

double OperatorSource::phase_end_s() const {
  switch (phase_) {
    case OperatorPhase::kReach:
      return reach_step_start_s_ + config_.reach[reach_step_].duration_s;
    case OperatorPhase::kClose:
      return phase_start_s_ + (config_.max_closure - start_closure_) / config_.close_rate_per_s;
    case OperatorPhase::kHold:
      return phase_start_s_ + config_.hold_timeout_s;
    case OperatorPhase::kLift:
      return phase_start_s_ + config_.lift.duration_s;
    case OperatorPhase::kCarry:
      return phase_start_s_ + config_.carry.duration_s;
    case OperatorPhase::kPlace:
      return phase_start_s_ + config_.place_duration_s;
    case OperatorPhase::kRelease:
    case OperatorPhase::kGiveUpOpen:
      return phase_start_s_ + config_.release_duration_s;
    case OperatorPhase::kRetreat:
    case OperatorPhase::kGiveUpRetreat:
      return phase_start_s_ + config_.retreat.duration_s;
    case OperatorPhase::kAwaitFeedback:
      return phase_start_s_ + config_.feedback_timeout_s;
    case OperatorPhase::kDone:
      break;
  }
  return kInf;
}

void OperatorSource::advance_to(double t_s) {
  for (;;) {
    if (phase_ == OperatorPhase::kDone) break;
    const double phase_end = phase_end_s();
    const double effect =
        pending_.empty() ? kInf
                         : std::max(now_s_, pending_.front().arrival_s + config_.reaction_time_s);
    const double next = std::min(phase_end, effect);
    if (next > t_s) break;
    now_s_ = std::max(now_s_, next);
    // A perception taking effect at the very end of a phase acts first: what
    // the operator has just perceived decides what comes next.
    if (effect <= phase_end) {
      const Perception p = pending_.front();
      pending_.pop_front();
      take_effect(p, now_s_);
    } else {
      end_phase(now_s_);
    }
  }
  // Perceptions after the end change nothing, but stay in order for describe().
  now_s_ = std::max(now_s_, t_s);
}

void OperatorSource::take_effect(const Perception& p, double t_s) {
  bool changed = false;
  if (p.fingertip_force_n) {
    if (p.command_time_s < force_command_time_s_) {
      rejects_.add(RejectReason::kStale);
    } else {
      perceived_force_n_ = *p.fingertip_force_n;
      force_command_time_s_ = p.command_time_s;
      changed = true;
    }
  }
  if (p.attached) {
    if (p.command_time_s < status_command_time_s_) {
      rejects_.add(RejectReason::kStale);
    } else {
      perceived_attached_ = *p.attached;
      status_command_time_s_ = p.command_time_s;
      changed = true;
    }
  }
  if (!p.fingertip_force_n && !p.attached) changed = true;  // feedback with no content
  if (changed) feedback_command_time_s_ = std::max(feedback_command_time_s_, p.command_time_s);
  check_triggers(t_s);
}

void OperatorSource::check_triggers(double t_s) {
  std::ostringstream why;
  switch (phase_) {
    case OperatorPhase::kClose:
      if (perceived_force_n_ && *perceived_force_n_ >= config_.target_force_n) {
        why << "perceived fingertip force " << *perceived_force_n_ << " N >= target "
            << config_.target_force_n << " N";
        enter(OperatorPhase::kHold, t_s, why.str());
      }
      break;
    case OperatorPhase::kHold:
      if (perceived_attached_.value_or(false)) {
        enter(OperatorPhase::kLift, t_s, "attach perceived");
      }
      break;
    case OperatorPhase::kAwaitFeedback:
      if (feedback_command_time_s_ >= await_from_s_) {
        outcome_ = outcome_ == OperatorOutcome::kRunning ? OperatorOutcome::kCompleted : outcome_;
        why << "feedback of the command at " << feedback_command_time_s_ << " s perceived";
        enter(OperatorPhase::kDone, t_s, why.str());
      }
      break;
    default:
      break;
  }
}

void OperatorSource::end_phase(double t_s) {
  std::ostringstream why;
  switch (phase_) {
    case OperatorPhase::kReach: {
      const ReachStep& step = config_.reach[reach_step_];
      start_position_m_ = step.position_m;
      start_orientation_ = step.orientation;
      start_closure_ = step.closure;
      if (reach_step_ + 1 < config_.reach.size()) {
        ++reach_step_;
        reach_step_start_s_ = t_s;
        return;
      }
      enter(OperatorPhase::kClose, t_s, "pre-grasp pose reached");
      return;
    }
    case OperatorPhase::kClose:
      why << "max closure " << config_.max_closure << " reached without the target force";
      enter(OperatorPhase::kHold, t_s, why.str());
      return;
    case OperatorPhase::kHold:
      why << "no attach perceived within " << config_.hold_timeout_s << " s";
      outcome_ = OperatorOutcome::kGaveUp;
      enter(OperatorPhase::kGiveUpOpen, t_s, why.str());
      return;
    case OperatorPhase::kLift:
      enter(OperatorPhase::kCarry, t_s, "lifted");
      return;
    case OperatorPhase::kCarry:
      enter(OperatorPhase::kPlace, t_s, "carried");
      return;
    case OperatorPhase::kPlace:
      enter(OperatorPhase::kRelease, t_s, "placed");
      return;
    case OperatorPhase::kRelease:
      enter(OperatorPhase::kRetreat, t_s, "opened");
      return;
    case OperatorPhase::kGiveUpOpen:
      enter(OperatorPhase::kGiveUpRetreat, t_s, "opened");
      return;
    case OperatorPhase::kRetreat:
    case OperatorPhase::kGiveUpRetreat:
      enter(OperatorPhase::kAwaitFeedback, t_s, "retreated");
      return;
    case OperatorPhase::kAwaitFeedback:
      why << "no feedback of the last command within " << config_.feedback_timeout_s << " s";
      if (outcome_ == OperatorOutcome::kRunning) outcome_ = OperatorOutcome::kCompleted;
      enter(OperatorPhase::kDone, t_s, why.str());
      return;
    case OperatorPhase::kDone:
      return;
  }
}

void OperatorSource::enter(OperatorPhase phase, double t_s, std::string reason) {
  // The state where the previous phase left it becomes the new phase's start.
  state_at(t_s, start_position_m_, start_orientation_, start_closure_);
  if (phase_ == OperatorPhase::kClose) stop_closure_ = start_closure_;
  phase_ = phase;
  phase_start_s_ = t_s;
  if (phase == OperatorPhase::kAwaitFeedback) await_from_s_ = t_s;
  history_.push_back({t_s, phase, std::move(reason)});
  check_triggers(t_s);
}

void OperatorSource::state_at(double t_s, Eigen::Vector3d& position_m,
                              Eigen::Quaterniond& orientation, double& closure) const {
  position_m = start_position_m_;
  orientation = start_orientation_;
  closure = start_closure_;
  const auto progress = [&](double duration_s) {
    return profile_value(config_.profile, (t_s - phase_start_s_) / duration_s);
  };
  const auto move = [&](const Eigen::Vector3d& offset_m, double duration_s) {
    position_m = start_position_m_ + progress(duration_s) * offset_m;
  };
  switch (phase_) {
    case OperatorPhase::kReach: {
      const ReachStep& step = config_.reach[reach_step_];
      const double s =
          profile_value(config_.profile, (t_s - reach_step_start_s_) / step.duration_s);
      position_m = detail::lerp(start_position_m_, step.position_m, s);
      orientation = detail::slerp(start_orientation_, step.orientation, s);
      closure = (1.0 - s) * start_closure_ + s * step.closure;
      return;
    }
    case OperatorPhase::kClose:
      closure = std::min(config_.max_closure,
                         start_closure_ + config_.close_rate_per_s * (t_s - phase_start_s_));
      return;
    case OperatorPhase::kLift:
      move(config_.lift.offset_m, config_.lift.duration_s);
      return;
    case OperatorPhase::kCarry:
      move(config_.carry.offset_m, config_.carry.duration_s);
      return;
    case OperatorPhase::kPlace:
      move(-config_.lift.offset_m, config_.place_duration_s);
      return;
    case OperatorPhase::kRelease:
    case OperatorPhase::kGiveUpOpen:
      closure = (1.0 - progress(config_.release_duration_s)) * start_closure_;
      return;
    case OperatorPhase::kRetreat:
    case OperatorPhase::kGiveUpRetreat:
      move(config_.retreat.offset_m, config_.retreat.duration_s);
      return;
    case OperatorPhase::kHold:
    case OperatorPhase::kAwaitFeedback:
    case OperatorPhase::kDone:
      return;
  }
}

core::Segment OperatorSource::segment_now() const {
  switch (phase_) {
    case OperatorPhase::kReach:
      return config_.reach[reach_step_].segment;
    case OperatorPhase::kClose:
    case OperatorPhase::kHold:
      return core::Segment::kGrasp;
    case OperatorPhase::kLift:
    case OperatorPhase::kCarry:
      return core::Segment::kTranslate;
    case OperatorPhase::kPlace:
      return core::Segment::kPlace;
    case OperatorPhase::kRelease:
    case OperatorPhase::kGiveUpOpen:
      return core::Segment::kRelease;
    case OperatorPhase::kRetreat:
    case OperatorPhase::kGiveUpRetreat:
    case OperatorPhase::kAwaitFeedback:
    case OperatorPhase::kDone:
      return core::Segment::kMove;
  }
  return core::Segment::kIdle;
}

std::string OperatorSource::describe() const {
  std::ostringstream out;
  out.precision(6);
  out << "operator " << config_.source << ": reach " << config_.reach.size() << " steps ("
      << config_.reach_duration_s() << " s), close at " << config_.close_rate_per_s
      << "/s from closure " << config_.reach.back().closure << " to " << config_.target_force_n
      << " N on " << config_.fingertip_links.size() << " fingertips (max closure "
      << config_.max_closure << "), reaction " << config_.reaction_time_s << " s, hold timeout "
      << config_.hold_timeout_s << " s, carry (" << config_.carry.offset_m.x() << ", "
      << config_.carry.offset_m.y() << ", " << config_.carry.offset_m.z() << ") m, "
      << config_.joints.size() << " joints";
  return out.str();
}

}  // namespace vdr::glove
