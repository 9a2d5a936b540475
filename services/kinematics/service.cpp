// vdr-kinematics: HandCommand in, limits and couplings applied, forward
// kinematics of every link, HandState out with the source header carried.

#include "conversions.hpp"

#include <vdr/dds/shutdown.hpp>
#include <vdr/service/common.hpp>
#include <vdr/topics/topics.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

namespace {
constexpr const char* kProgram = "vdr-kinematics";
}

namespace vdr::kinematics_service {

// The whole service; main.cpp calls it, and vdr-compose runs it in a thread
// beside others (docs/performance.md, "Composition").
int run(int argc, char** argv) {
  using namespace vdr;
  CLI::App app{
      "Kinematics service: HandCommand -> limits, couplings, forward kinematics -> "
      "HandState (every link's pose in the world frame).",
      kProgram};
  std::string model_path;
  double report_period_s = 5.0;
  service::DdsOptions dds_options;
  app.add_option("--model", model_path, "Hand URDF")->required()->check(CLI::ExistingFile);
  app.add_option("--report-period", report_period_s, "Seconds between status lines (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  service::add_dds_options(app, dds_options, "kinematics");
  if (const int code = service::parse_command_line(app, argc, argv); code >= 0) return code;

  dds::install_shutdown_handlers();
  try {
    const model::Model hand = model::Model::from_urdf_file(model_path);
    kinematics::Workspace ws(hand);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(hand.num_positions());
    hand.clamp(q);
    Eigen::VectorXd q_clamped = q;
    const Eigen::VectorXd lower = hand.lower_limits();
    const Eigen::VectorXd upper = hand.upper_limits();
    Eigen::Isometry3d T_world_root = Eigen::Isometry3d::Identity();
    std::vector<bool> clamped(static_cast<std::size_t>(hand.num_positions()), false);
    kinematics_service::CommandMapper mapper(hand);

    dds::Participant participant(dds_options.participant_config(kProgram));
    dds::Reader<msg::HandCommand> commands(participant, topics::kHandCommand,
                                           dds_options.stream_class());
    dds::Writer<msg::HandState> states(participant, topics::kHandState, dds_options.stream_class());
    service::log(kProgram, "model " + hand.name() + " (" + std::to_string(hand.links().size()) +
                               " links, " + std::to_string(hand.num_positions()) +
                               " actuated joints), domain " +
                               std::to_string(participant.domain_id()));

    msg::HandCommand command;
    msg::HandState state;
    std::uint64_t processed = 0, rejected = 0, clamped_samples = 0;
    auto last_report = std::chrono::steady_clock::now();
    auto handle = [&](const msg::HandCommand& cmd) {
      if (auto error = mapper.apply(cmd, q, T_world_root)) {
        ++rejected;
        service::log(kProgram, "command " + std::to_string(cmd.header().sequence_number()) +
                                   " from '" + cmd.source_id().to_string() +
                                   "' rejected: " + error->what);
        return;
      }
      q_clamped = q;
      for (Eigen::Index i = 0; i < q.size(); ++i) {
        q_clamped[i] = std::clamp(q[i], lower[i], upper[i]);
        clamped[static_cast<std::size_t>(i)] = q_clamped[i] != q[i];
      }
      kinematics::forward_kinematics(hand, T_world_root, q_clamped, ws);
      state.source_id(dds_options.source_id);
      state.header(cmd.header());
      kinematics_service::to_hand_state(hand, ws, clamped, state);
      if (state.clamped_count() > 0) ++clamped_samples;
      state.header().stages().kinematics_ns(service::now_ns());
      states.write(state);
      ++processed;
    };

    while (!dds::shutdown_requested()) {
      if (commands.take(command, nullptr, std::chrono::milliseconds(50))) handle(command);
      if (report_period_s > 0 && std::chrono::steady_clock::now() - last_report >
                                     std::chrono::duration<double>(report_period_s)) {
        last_report = std::chrono::steady_clock::now();
        std::ostringstream line;
        line << "processed " << processed << ", rejected " << rejected << ", clamped "
             << clamped_samples << ", readers " << states.stats().matched_readers;
        service::log(kProgram, line.str());
      }
    }
    // Finish what already arrived, then let the readers acknowledge it.
    // What already arrived is handled too, within the exit budget: a writer
    // blocked by a reader that never acknowledges must not hold the exit.
    while (dds::exit_ack_budget_left().count() > 0 &&
           commands.take(command, nullptr, std::chrono::nanoseconds::zero())) {
      handle(command);
    }
    dds::wait_for_acknowledgments_at_exit(states);
    std::ostringstream line;
    line << "summary: processed=" << processed << " rejected=" << rejected
         << " clamped=" << clamped_samples;
    service::log(kProgram, line.str());
  } catch (const std::exception& e) {
    service::log(kProgram, std::string("error: ") + e.what());
    return 1;
  }
  return 0;
}

}  // namespace vdr::kinematics_service
