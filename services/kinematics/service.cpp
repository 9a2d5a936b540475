// vdr-kinematics: HandCommand in, limits and couplings applied, forward
// kinematics of every link, HandState out with the source header carried.

#include "conversions.hpp"

#include <vdr/cli/checks.hpp>
#include <vdr/service/service.hpp>
#include <vdr/topics/topics.hpp>

#include <sstream>

namespace vdr::kinematics_service {

// The whole service; main.cpp calls it, and vdr-compose runs it in a thread
// beside others (docs/performance.md, "Composition").
int run(int argc, char** argv) {
  service::Service svc("kinematics",
                       "Kinematics service: HandCommand -> forward kinematics -> HandState.");
  std::string model_path;
  double report_period_s = 5.0;
  svc.cli().add_option("--model", model_path, "Hand URDF")->required()->check(CLI::ExistingFile);
  svc.cli()
      .add_option("--report-period", report_period_s, "Seconds between status lines (0: none)")
      ->check(cli::finite_range(0.0, cli::kMaxSeconds))
      ->capture_default_str();
  if (const int code = svc.parse(argc, argv); code >= 0) return code;

  return svc.run([&] {
    const model::Model hand = model::Model::from_urdf_file(model_path);
    Stage stage(hand);
    msg::HandState state;
    std::uint64_t processed = 0, rejected = 0, clamped_samples = 0;

    service::Output<msg::HandState> states(svc, topics::kHandState);
    service::Input<msg::HandCommand> commands(
        svc, topics::kHandCommand, [&](const msg::HandCommand& cmd) {
          if (auto error = stage.process(cmd, svc.source_id(), state)) {
            ++rejected;
            svc.log("command " + std::to_string(cmd.header().sequence_number()) + " from '" +
                    cmd.source_id().to_string() + "' rejected: " + error->what);
            return;
          }
          if (state.clamped_count() > 0) ++clamped_samples;
          state.header().stages().kinematics_ns(service::now_ns());
          states.write(state);
          ++processed;
        });
    svc.log("model " + hand.name() + " (" + std::to_string(hand.links().size()) + " links, " +
            std::to_string(hand.num_positions()) + " actuated joints), domain " +
            std::to_string(svc.participant().domain_id()));
    svc.report_every(report_period_s, [&] {
      std::ostringstream line;
      line << "processed " << processed << ", rejected " << rejected << ", clamped "
           << clamped_samples << ", readers " << states.stats().matched_readers;
      return line.str();
    });
    svc.summary([&] {
      std::ostringstream line;
      line << "processed=" << processed << " rejected=" << rejected
           << " clamped=" << clamped_samples;
      return line.str();
    });
    svc.spin();
  });
}

}  // namespace vdr::kinematics_service
