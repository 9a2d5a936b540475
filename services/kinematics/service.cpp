// vdr-kinematics: HandCommand in, limits and couplings applied, forward
// kinematics of every link, HandState out with the source header carried.

#include "conversions.hpp"

#include <vdr/cli/checks.hpp>
#include <vdr/service/package_path_option.hpp>
#include <vdr/service/service.hpp>
#include <vdr/topics/topics.hpp>

#include <chrono>
#include <sstream>

namespace vdr::kinematics_service {

// The whole service; main.cpp calls it, and vdr-compose runs it in a thread
// beside others (docs/performance.md, "Composition").
int run(int argc, char** argv) {
  service::Service svc("kinematics",
                       "Kinematics service: HandCommand -> forward kinematics -> HandState.");
  std::string model_path;
  double report_period_s = 5.0;
  double source_timeout_s = 0.5;
  svc.cli().add_option("--model", model_path, "Hand URDF")->required()->check(CLI::ExistingFile);
  svc.cli()
      .add_option("--report-period", report_period_s, "Seconds between status lines (0: none)")
      ->check(cli::finite_range(0.0, cli::kMaxSeconds))
      ->capture_default_str();
  svc.cli()
      .add_option("--source-timeout", source_timeout_s,
                  "Seconds the followed HandCommand writer may be silent before another writer "
                  "is followed; until then other writers' commands are rejected")
      ->check(cli::finite_positive(cli::kMaxSeconds))
      ->capture_default_str();
  service::add_package_path_option(svc.cli());
  if (const int code = svc.parse(argc, argv); code >= 0) return code;

  return svc.run([&] {
    const model::Model hand = model::Model::from_urdf_file(model_path);
    Stage stage(hand);
    msg::HandState state;
    std::uint64_t processed = 0, rejected = 0, clamped_samples = 0;
    CommandSourceGate gate(source_timeout_s);
    std::uint64_t foreign = 0, out_of_order = 0;
    const auto steady_s = [] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
          .count();
    };

    service::Output<msg::HandState> states(svc, topics::kHandState);
    service::Input<msg::HandCommand> commands(
        svc, topics::kHandCommand, [&](const msg::HandCommand& cmd, const dds::SampleInfo& info) {
          const std::uint64_t followed = gate.writers_followed();
          switch (gate.admit(info.writer, cmd.header().sequence_number(), steady_s())) {
            case CommandSourceGate::Verdict::kAccepted:
              if (gate.writers_followed() > 1 && gate.writers_followed() != followed) {
                svc.log("the followed HandCommand writer was silent for " +
                        std::to_string(source_timeout_s) + " s: following writer " +
                        dds::to_hex(info.writer) + " ('" + cmd.source_id().to_string() + "')");
              }
              break;
            case CommandSourceGate::Verdict::kOtherWriter:
              if (foreign++ % 100 == 0) {
                svc.log("command " + std::to_string(cmd.header().sequence_number()) + " from '" +
                        cmd.source_id().to_string() + "' rejected: writer " +
                        dds::to_hex(info.writer) +
                        " is not the one followed (one commanding source; logged once per 100)");
              }
              return;
            case CommandSourceGate::Verdict::kSequenceNotAfter:
              if (out_of_order++ % 100 == 0) {
                svc.log("command " + std::to_string(cmd.header().sequence_number()) + " from '" +
                        cmd.source_id().to_string() +
                        "' rejected: its sequence number does not increase (logged once per 100)");
              }
              return;
          }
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
           << clamped_samples << ", other writers " << foreign << ", out of order " << out_of_order
           << ", readers " << states.stats().matched_readers;
      return line.str();
    });
    svc.summary([&] {
      std::ostringstream line;
      line << "processed=" << processed << " rejected=" << rejected
           << " clamped=" << clamped_samples << " other_writers=" << foreign
           << " out_of_order=" << out_of_order << " writers_followed=" << gate.writers_followed();
      return line.str();
    });
    svc.spin();
  });
}

}  // namespace vdr::kinematics_service
