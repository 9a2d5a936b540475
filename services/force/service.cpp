// vdr-force: ContactSet in; per contact the paper's virtual force (eq. 1-6),
// friction angle and cone (eq. 7-8); ContactForces out.

#include "conversions.hpp"

#include <vdr/cli/checks.hpp>
#include <vdr/force/force_model.hpp>
#include <vdr/force/parameters.hpp>
#include <vdr/force/stamp_guard.hpp>
#include <vdr/service/package_path_option.hpp>
#include <vdr/service/service.hpp>
#include <vdr/topics/topics.hpp>

#include <iomanip>
#include <sstream>

namespace vdr::force_service {

// The whole service; main.cpp calls it, and vdr-compose runs it in a thread
// beside others (docs/performance.md, "Composition").
int run(int argc, char** argv) {
  service::Service svc(
      "force", "Force service: ContactSet -> contact forces, friction (eq. 1-8) -> ContactForces.");
  std::string config_path;
  std::string mode;
  std::vector<std::string> object_paths;
  std::string hand_path = std::string(VDR_SOURCE_DIR) + "/deploy/models/vdr_hand.urdf";
  force::StampGuardOptions guard_options;
  svc.cli()
      .add_option("--config", config_path,
                  "Force parameters (YAML, deploy/config/force.yaml); absent: the paper's values")
      ->check(CLI::ExistingFile);
  svc.cli()
      .add_option("--mode", mode,
                  "Deformation mode, overrides the file: paper, paper_radial, exact")
      ->check(CLI::IsMember({"paper", "paper_radial", "exact"}));
  svc.cli()
      .add_option("--object", object_paths,
                  "URDF of a graspable object (repeatable); its link name is the object name in "
                  "ContactSet")
      ->required()
      ->check(CLI::ExistingFile);
  svc.cli()
      .add_option("--hand", hand_path,
                  "Hand URDF; its description (<hand>.hand.yaml beside it) names the fingertips "
                  "and the way each pushes")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  svc.cli()
      .add_option("--max-clock-skew", guard_options.max_future_s,
                  "Seconds a ContactSet's source stamp may lie ahead of this host's clock; "
                  "later-stamped sets are rejected (one of them would make every later one stale)")
      ->check(cli::finite_range(0.0, cli::kMaxSeconds))
      ->capture_default_str();
  service::add_package_path_option(svc.cli());
  if (const int code = svc.parse(argc, argv); code >= 0) return code;

  return svc.run([&] {
    force::Parameters parameters =
        config_path.empty() ? force::Parameters{} : force::load_parameters(config_path);
    if (!mode.empty()) parameters.mode = *force::deformation_mode_from_string(mode);
    force::validate_parameters(parameters, config_path.empty() ? "defaults" : config_path);
    const SurfaceDistances surface_distances = load_surface_distances(object_paths);
    const model::HandDescription hand =
        model::find_hand_description(model::Model::from_urdf_file(hand_path));
    for (const std::string& warning : hand.warnings) svc.log("warning: " + warning);
    const Fingertips fingertips = fingertips_of(hand);
    force::ForceModel dut(parameters);
    force::StampGuard guard(dut, guard_options);

    msg::ContactForces out;
    std::vector<force::ContactSample> samples;
    std::vector<force::ContactForceResult> results;
    std::uint64_t processed = 0, stale = 0, invalid = 0, future = 0, restarts = 0, too_deep = 0;

    service::Output<msg::ContactForces> writer(svc, topics::kContactForces);
    service::Input<msg::ContactSet> sets(svc, topics::kContactSet, [&](const msg::ContactSet& s) {
      try {
        to_samples(s, surface_distances, fingertips, samples);
        const double time_s = static_cast<double>(s.header().source_stamp_ns()) * 1e-9;
        const double now_s = static_cast<double>(service::now_ns()) * 1e-9;
        switch (guard.update(time_s, now_s, samples, results)) {
          case force::CycleVerdict::kComputed:
            break;
          case force::CycleVerdict::kStale:
            ++stale;
            return;
          case force::CycleVerdict::kFuture:
            if (future++ % 100 == 0) {
              std::ostringstream line;
              line << "ContactSet " << s.header().sequence_number() << " rejected: source stamp "
                   << std::fixed << std::setprecision(3) << time_s << " s is " << time_s - now_s
                   << " s ahead of this host's clock (--max-clock-skew "
                   << guard_options.max_future_s << " s; logged once per 100 such sets)";
              svc.log(line.str());
            }
            return;
          case force::CycleVerdict::kRestarted:
            if (restarts++ % 100 == 0) {
              svc.log("ContactSet " + std::to_string(s.header().sequence_number()) + ": " +
                      std::to_string(guard_options.restart_after_stale) +
                      " stale sets in a row, the source's time went back: contact histories "
                      "restarted (logged once per 100 restarts)");
            }
            break;
        }
      } catch (const force::DeformationError& e) {
        if (too_deep++ % 100 == 0) {
          svc.log("ContactSet " + std::to_string(s.header().sequence_number()) +
                  " rejected: " + e.what() + " (logged once per 100 such sets)");
        }
        return;
      } catch (const force::SampleError& e) {
        ++invalid;
        svc.log("ContactSet " + std::to_string(s.header().sequence_number()) +
                " rejected: " + e.what());
        return;
      }
      to_contact_forces(s, samples, results, svc.source_id(), out);
      out.header().stages().force_ns(service::now_ns());
      writer.write(out);
      ++processed;
    });
    svc.log("mode " + std::string(force::to_string(parameters.mode)) + ", " +
            std::to_string(surface_distances.size()) + " objects, " +
            std::to_string(fingertips.size()) + " fingertips (" + hand.source + "), domain " +
            std::to_string(svc.participant().domain_id()));
    svc.summary([&] {
      std::ostringstream line;
      line << "processed=" << processed << " stale=" << stale << " invalid=" << invalid
           << " future=" << future << " restarted=" << restarts << " too_deep=" << too_deep;
      return line.str();
    });
    svc.spin();
  });
}

}  // namespace vdr::force_service
