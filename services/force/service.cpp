// vdr-force: ContactSet in; per contact the paper's virtual force (eq. 1-6),
// friction angle and cone (eq. 7-8); ContactForces out.

#include "conversions.hpp"

#include <vdr/dds/shutdown.hpp>
#include <vdr/force/force_model.hpp>
#include <vdr/force/parameters.hpp>
#include <vdr/model/model.hpp>
#include <vdr/service/common.hpp>
#include <vdr/topics/topics.hpp>

#include <sstream>

namespace {
constexpr const char* kProgram = "vdr-force";

// D_o of an object model: the distance from its origin to its surface along
// the approach direction, from its first collision primitive (sphere or
// cylinder: the radius; box: half its x edge).
double surface_distance_m(const vdr::model::Model& object) {
  using Kind = vdr::model::Geometry::Kind;
  for (const auto& link : object.links()) {
    for (const auto& shape : link.collisions) {
      const auto& g = shape.geometry;
      if (g.kind == Kind::kSphere || g.kind == Kind::kCylinder) return g.radius_m;
      if (g.kind == Kind::kBox) return 0.5 * g.box_size_m.x();
    }
  }
  throw std::invalid_argument(object.source() +
                              ": no sphere, cylinder or box collision element "
                              "to take D_o (eq. 2) from");
}
}  // namespace

namespace vdr::force_service {

// The whole service; main.cpp calls it, and vdr-compose runs it in a thread
// beside others (docs/performance.md, "Composition").
int run(int argc, char** argv) {
  using namespace vdr;
  CLI::App app{
      "Force service: ContactSet -> virtual contact force, friction angle and friction "
      "cone per contact (paper eq. 1-8) -> ContactForces.",
      kProgram};
  std::string config_path;
  std::string mode;
  std::vector<std::string> object_paths;
  service::DdsOptions dds_options;
  app.add_option("--config", config_path,
                 "Force parameters (YAML, deploy/config/force.yaml); "
                 "absent: the paper's values")
      ->check(CLI::ExistingFile);
  app.add_option("--mode", mode, "Deformation mode, overrides the file: paper, paper_radial, exact")
      ->check(CLI::IsMember({"paper", "paper_radial", "exact"}));
  app.add_option("--object", object_paths,
                 "URDF of a graspable object (repeatable); its link "
                 "name is the object name in ContactSet")
      ->required()
      ->check(CLI::ExistingFile);
  service::add_dds_options(app, dds_options, "force");
  if (const int code = service::parse_command_line(app, argc, argv); code >= 0) return code;

  dds::install_shutdown_handlers();
  try {
    force::Parameters parameters =
        config_path.empty() ? force::Parameters{} : force::load_parameters(config_path);
    if (!mode.empty()) parameters.mode = *force::deformation_mode_from_string(mode);
    force::validate_parameters(parameters, config_path.empty() ? "defaults" : config_path);
    force_service::SurfaceDistances surface_distances;
    for (const auto& path : object_paths) {
      const auto object = model::Model::from_urdf_file(path);
      surface_distances[object.root().name] = surface_distance_m(object);
    }
    force::ForceModel dut(parameters);

    dds::Participant participant(dds_options.participant_config(kProgram));
    dds::Reader<msg::ContactSet> sets(participant, topics::kContactSet, dds_options.stream_class());
    dds::Writer<msg::ContactForces> writer(participant, topics::kContactForces,
                                           dds_options.stream_class());
    service::log(kProgram, "mode " + std::string(force::to_string(parameters.mode)) + ", " +
                               std::to_string(surface_distances.size()) + " objects, domain " +
                               std::to_string(participant.domain_id()));

    msg::ContactSet set;
    msg::ContactForces out;
    std::vector<force::ContactSample> samples;
    std::vector<force::ContactForceResult> results;
    std::uint64_t processed = 0, stale = 0, invalid = 0;
    auto handle = [&](const msg::ContactSet& s) {
      try {
        force_service::to_samples(s, surface_distances, samples);
        const double time_s = static_cast<double>(s.header().source_stamp_ns()) * 1e-9;
        if (!dut.update(time_s, samples, results)) {
          ++stale;
          return;
        }
      } catch (const force::SampleError& e) {
        ++invalid;
        service::log(kProgram, "ContactSet " + std::to_string(s.header().sequence_number()) +
                                   " rejected: " + e.what());
        return;
      }
      force_service::to_contact_forces(s, samples, results, dds_options.source_id, out);
      out.header().stages().force_ns(service::now_ns());
      writer.write(out);
      ++processed;
    };
    while (!dds::shutdown_requested()) {
      if (sets.take(set, nullptr, std::chrono::milliseconds(50))) handle(set);
    }
    // What already arrived is handled too, within the exit budget: a writer
    // blocked by a reader that never acknowledges must not hold the exit.
    while (dds::exit_ack_budget_left().count() > 0 &&
           sets.take(set, nullptr, std::chrono::nanoseconds::zero())) {
      handle(set);
    }
    dds::wait_for_acknowledgments_at_exit(writer);
    std::ostringstream line;
    line << "summary: processed=" << processed << " stale=" << stale << " invalid=" << invalid;
    service::log(kProgram, line.str());
  } catch (const std::exception& e) {
    service::log(kProgram, std::string("error: ") + e.what());
    return 1;
  }
  return 0;
}

}  // namespace vdr::force_service
