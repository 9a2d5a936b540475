// vdr-robot: the robot hand across the link. HandCommand in; each command
// checked by the gate (common/robot, CommandGate) and acknowledged; the
// physics (RobotSim, MuJoCo) stepped in real time at its time step, its
// targets the gate's; RobotState out at the telemetry rate. With
// --operator-feedback (the direct topology, no VE) also ContactForces and
// GraspStatus from the robot's own contacts, for the glove's operator model.

#include "robot/conversions.hpp"

#include <vdr/cli/checks.hpp>
#include <vdr/model/hand_description.hpp>
#include <vdr/robot/robot_config.hpp>
#include <vdr/scene/scene.hpp>
#include <vdr/service/package_path_option.hpp>
#include <vdr/service/service.hpp>
#include <vdr/topics/topics.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <optional>
#include <sstream>
#include <vector>

namespace vdr::robot_service {

namespace {

// kB of VmRSS and VmHWM (peak) from /proc/self/status; 0 where unknown.
std::pair<long, long> rss_kb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  long rss = 0, peak = 0;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) rss = std::atol(line.c_str() + 6);
    if (line.rfind("VmHWM:", 0) == 0) peak = std::atol(line.c_str() + 6);
  }
  return {rss, peak};
}

timespec add_ns(timespec t, std::int64_t ns) {
  const std::int64_t total = t.tv_nsec + ns;
  t.tv_sec += static_cast<time_t>(total / 1'000'000'000);
  t.tv_nsec = static_cast<long>(total % 1'000'000'000);
  return t;
}

std::int64_t diff_ns(const timespec& a, const timespec& b) {
  return (static_cast<std::int64_t>(a.tv_sec) - b.tv_sec) * 1'000'000'000 + (a.tv_nsec - b.tv_nsec);
}

// Per physics step, µs: mean and maximum over the run, p50/p99 over the
// last kWindow steps.
class StepCost {
 public:
  void add(double us) {
    ++count_;
    sum_us_ += us;
    max_us_ = std::max(max_us_, us);
    window_[next_] = us;
    next_ = (next_ + 1) % kWindow;
  }
  std::string text() const {
    if (count_ == 0) return "step_us_mean=nan";
    std::vector<double> w(window_.begin(),
                          window_.begin() + static_cast<long>(std::min(count_, kWindow)));
    std::sort(w.begin(), w.end());
    const auto at = [&](double p) {
      return w[static_cast<std::size_t>(p * static_cast<double>(w.size() - 1))];
    };
    std::ostringstream out;
    out << std::fixed << std::setprecision(1) << "step_us_mean=" << sum_us_ / count_
        << " step_us_p50=" << at(0.5) << " step_us_p99=" << at(0.99) << " step_us_max=" << max_us_;
    return out.str();
  }

 private:
  static constexpr std::size_t kWindow = 10000;
  std::size_t count_{0};
  double sum_us_{0.0}, max_us_{0.0};
  std::array<double, kWindow> window_{};
  std::size_t next_{0};
};

Eigen::Isometry3d pose_of(const Eigen::Vector3d& p, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = p;
  return T;
}

}  // namespace

int run(int argc, char** argv) {
  service::Service svc("robot",
                       "Robot service: HandCommand -> command gate -> MuJoCo physics in real time "
                       "-> RobotState, CommandAck (docs/robot.md).");
  std::string scene_path, hand_path, config_path;
  std::string models_dir = std::string(VDR_SOURCE_DIR) + "/deploy/models";
  std::optional<double> telemetry_rate_hz;
  bool operator_feedback = false;
  double report_period_s = 5.0;
  svc.cli()
      .add_option("--scene", scene_path,
                  "Scene file (YAML): the same objects, supports and initial poses as the VE's")
      ->required()
      ->check(CLI::ExistingFile);
  svc.cli()
      .add_option("--hand,--model", hand_path, "Hand URDF (default: the scene's hand)")
      ->check(CLI::ExistingFile);
  svc.cli()
      .add_option("--models-dir", models_dir, "Folder that relative model paths refer to")
      ->capture_default_str();
  svc.cli()
      .add_option("--config", config_path,
                  "Robot parameters (YAML, deploy/config/robot.yaml): physics, safety, rates")
      ->check(CLI::ExistingFile);
  svc.cli()
      .add_option("--telemetry-rate", telemetry_rate_hz,
                  "RobotState samples per second (overrides the config's telemetry.rate_hz)")
      ->check(cli::finite_range(0.1, 1000.0));
  svc.cli().add_flag("--operator-feedback", operator_feedback,
                     "Also publish ContactForces and GraspStatus from the robot's own contacts, "
                     "for the glove's operator model (the direct topology: no VE may run)");
  svc.cli()
      .add_option("--report-period", report_period_s, "Seconds between status lines (0: none)")
      ->check(cli::finite_range(0.0, cli::kMaxSeconds))
      ->capture_default_str();
  service::add_package_path_option(svc.cli());
  if (const int code = svc.parse(argc, argv); code >= 0) return code;

  return svc.run([&] {
    robot::RobotConfig config =
        config_path.empty() ? robot::RobotConfig{} : robot::load_robot_config(config_path);
    if (telemetry_rate_hz) config.telemetry_rate_hz = *telemetry_rate_hz;
    const scene::Scene world = scene::load_scene(scene_path, models_dir);
    if (hand_path.empty()) hand_path = world.hand_model_path;
    const model::Model hand = model::Model::from_urdf_file(hand_path);
    const model::HandDescription description = model::find_hand_description(hand);

    // The bodies' models must outlive the world's construction only; kept for the run.
    std::vector<model::Model> body_models;
    body_models.reserve(world.objects.size() + world.supports.size());
    std::vector<robot::SimBody> bodies;
    std::vector<std::string> objects;
    for (const scene::Body& b : world.objects) {
      body_models.push_back(model::Model::from_urdf_file(b.model_path));
      objects.push_back(b.name);
    }
    for (const scene::Body& b : world.supports) {
      body_models.push_back(model::Model::from_urdf_file(b.model_path));
    }
    for (std::size_t i = 0; i < world.objects.size(); ++i) {
      bodies.push_back(
          {world.objects[i].name, &body_models[i], world.objects[i].T_world_body, false});
    }
    for (std::size_t i = 0; i < world.supports.size(); ++i) {
      bodies.push_back({world.supports[i].name, &body_models[world.objects.size() + i],
                        world.supports[i].T_world_body, true});
    }
    if (operator_feedback && objects.empty()) {
      throw std::invalid_argument(scene_path + ": --operator-feedback needs an object to grasp");
    }

    const Eigen::Isometry3d T_home = pose_of(config.home_position_m, config.home_rpy_rad);
    Eigen::VectorXd q_home = Eigen::VectorXd::Zero(hand.num_positions());
    hand.clamp(q_home);
    robot::RobotSim sim(hand, T_home, bodies, config.physics);
    sim.set_joint_targets(q_home);
    robot::CommandGate gate(hand, config.safety, q_home, T_home);
    const double dt_s = config.physics.timestep_s;
    const auto step_ns = static_cast<std::int64_t>(std::llround(dt_s * 1e9));
    const auto telemetry_ns =
        static_cast<std::int64_t>(std::llround(1e9 / config.telemetry_rate_hz));

    // Commands arrive on the middleware's thread and wait here for the loop.
    std::mutex inbox_mutex;
    std::vector<msg::HandCommand> inbox, taken;

    service::Output<msg::RobotState> states(svc, topics::kRobotState);
    service::Output<msg::CommandAck> acks(svc, topics::kCommandAck);
    std::unique_ptr<service::Output<msg::ContactForces>> feedback_forces;
    std::unique_ptr<service::Output<msg::GraspStatus>> feedback_status;
    if (operator_feedback) {
      feedback_forces =
          std::make_unique<service::Output<msg::ContactForces>>(svc, topics::kContactForces);
      feedback_status =
          std::make_unique<service::Output<msg::GraspStatus>>(svc, topics::kGraspStatus);
    }
    service::Listener<msg::HandCommand> commands(
        svc, topics::kHandCommand, [&](const msg::HandCommand& c, const dds::SampleInfo&) {
          std::lock_guard<std::mutex> lock(inbox_mutex);
          inbox.push_back(c);
        });

    svc.log("hand " + hand.name() + " (" + std::to_string(hand.links().size()) + " links, " +
            std::to_string(hand.num_positions()) + " actuated joints), " +
            std::to_string(objects.size()) + " objects, " + std::to_string(world.supports.size()) +
            " supports; physics step " + std::to_string(dt_s * 1e3) + " ms, telemetry " +
            std::to_string(config.telemetry_rate_hz) + " Hz" +
            (operator_feedback ? ", operator feedback on" : "") + ", domain " +
            std::to_string(svc.participant().domain_id()));

    msg::RobotState state;
    msg::CommandAck ack;
    msg::ContactForces forces;
    msg::GraspStatus status;
    robot::RobotCommand command;
    AckCounts counts;
    std::optional<msg::Header> last_header;
    msg::Segment last_segment = msg::SEGMENT_IDLE;
    GraspDetector detector(config.attach_min_links, config.attach_force_n, config.release_force_n);
    StepCost cost;
    std::uint64_t steps = 0, telemetry = 0, late_steps = 0, received = 0;
    std::uint64_t holds_logged = 0;
    const std::string object = objects.empty() ? std::string() : objects.front();

    timespec start{};
    clock_gettime(CLOCK_MONOTONIC, &start);
    // Step k is due at start + k * step on the monotonic clock, and stands
    // for system time start_system + k * step: the gate moves its targets on
    // the steps' own times, so that steps made up late move the hand as they
    // would have on time.
    const auto start_system = static_cast<std::int64_t>(service::now_ns());
    const auto wall_start = std::chrono::steady_clock::now();
    std::int64_t tick = 0;
    std::int64_t next_telemetry_ns = 0;
    auto last_report = wall_start;
    // Steps behind schedule that are made up at once (0.5 s at 1 kHz: a
    // process the machine did not run for that long, at some 60 us a step);
    // beyond them the schedule is moved on (the physics runs slower than the
    // wall clock, and the skipped steps are counted).
    const std::int64_t max_catch_up_steps = std::max<std::int64_t>(50, 500'000'000 / step_ns);
    while (!svc.stopping()) {
      const timespec due = add_ns(start, tick * step_ns);
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &due, nullptr) == EINTR) {
        if (dds::shutdown_requested()) break;
      }
      {
        std::lock_guard<std::mutex> lock(inbox_mutex);
        taken.swap(inbox);
      }
      const auto now_system = static_cast<std::int64_t>(service::now_ns());
      for (const msg::HandCommand& c : taken) {
        ++received;
        to_command(c, command);
        const bool was_holding = gate.holding();
        const robot::CommandVerdict verdict = gate.submit(command, now_system);
        if (verdict.accepted) {
          ++counts.accepted;
          last_header = c.header();
          last_segment = c.segment();
        } else {
          if (counts.rejected % 100 == 0) {
            svc.log("command " + std::to_string(c.header().sequence_number()) +
                    " rejected: " + verdict.reason + " (logged once per 100)");
          }
          ++counts.rejected;
          counts.last_rejected_sequence = c.header().sequence_number();
          counts.last_rejected_reason = verdict.reason;
        }
        to_ack(c, verdict, was_holding, svc.source_id(), service::now_ns(), counts, ack);
        acks.write(ack);
      }
      taken.clear();

      // Commands are judged on their arrival (now), the motion on the step's time.
      gate.advance(start_system + tick * step_ns, dt_s);
      if (gate.holds() != holds_logged) {
        holds_logged = gate.holds();
        svc.log("no command accepted within " + std::to_string(config.safety.deadline_s) +
                " s: holding (hold " + std::to_string(holds_logged) + ")");
      }
      sim.set_joint_targets(gate.joint_targets());
      sim.set_wrist_target(gate.wrist_target());
      const auto t0 = std::chrono::steady_clock::now();
      sim.step(1);
      cost.add(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      ++steps;

      const std::int64_t sim_ns = tick * step_ns;
      if (sim_ns >= next_telemetry_ns) {
        next_telemetry_ns += telemetry_ns;
        TelemetryContext context;
        context.source_id = svc.source_id();
        context.last_command = last_header ? &*last_header : nullptr;
        context.last_command_sequence = gate.last_accepted().value_or(0);
        context.telemetry_sequence = ++telemetry;
        context.measured_ns = service::now_ns();
        context.holding = gate.holding();
        to_robot_state(sim, objects, context, state);
        states.write(state);
        if (operator_feedback && last_header) {
          const std::vector<robot::LinkContact> contacts = sim.link_contacts();
          msg::Header h = *last_header;
          h.stages().force_ns(service::now_ns());
          to_contact_forces(hand, contacts, object, config.physics.friction, svc.source_id(), h,
                            forces);
          feedback_forces->write(forces);
          const bool attached = detector.update(contacts, object);
          h.stages().grasp_ns(service::now_ns());
          to_grasp_status(attached, object, description.palm,
                          static_cast<int>(forces.forces().size()), last_segment, svc.source_id(),
                          h, status);
          feedback_status->write(status);
        }
      }

      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      const std::int64_t behind = diff_ns(now, start) / step_ns - tick;
      if (behind > max_catch_up_steps) {
        late_steps += static_cast<std::uint64_t>(behind);
        tick += behind;  // sim time no longer equals wall time; counted
        next_telemetry_ns = std::max(next_telemetry_ns, (tick + 1) * step_ns);
      }
      ++tick;

      const auto wall = std::chrono::steady_clock::now();
      if (report_period_s > 0 &&
          std::chrono::duration<double>(wall - last_report).count() >= report_period_s) {
        last_report = wall;
        std::ostringstream line;
        line << std::fixed << std::setprecision(2) << "t=" << sim.time_s() << " s, commands "
             << received << " (accepted " << counts.accepted << ", rejected " << counts.rejected
             << "), " << (gate.holding() ? "holding" : "following") << ", contacts "
             << sim.link_contacts().size() << ", " << cost.text();
        svc.log(line.str());
      }
    }
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    svc.summary([&] {
      const auto [rss, peak] = rss_kb();
      std::ostringstream line;
      line << "commands=" << received << " accepted=" << counts.accepted
           << " rejected=" << counts.rejected << " clamped=" << gate.clamped()
           << " late=" << gate.late() << " holds=" << gate.holds() << " steps=" << steps
           << " skipped_steps=" << late_steps << " telemetry=" << telemetry << " " << cost.text()
           << std::fixed << std::setprecision(3) << " sim_s=" << sim.time_s()
           << " wall_s=" << wall_s << " rss_kb=" << rss << " peak_rss_kb=" << peak;
      if (!objects.empty()) {
        const Eigen::Vector3d p = sim.body_pose(objects.front()).translation();
        line << std::setprecision(4) << " " << objects.front() << "_m=" << p.x() << "," << p.y()
             << "," << p.z();
      }
      return line.str();
    });
    svc.finish();
  });
}

}  // namespace vdr::robot_service
