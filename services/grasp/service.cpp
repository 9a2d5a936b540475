// vdr-grasp: ContactForces and HandState in; the stable grasping conditions
// (paper section 5), the grasp cycle (section 6), and the one writer of the
// object's parent frame and pose. GraspStatus every cycle, GraspEvent on each
// transition, ObjectState (exclusive owner) every cycle.

#include "conversions.hpp"
#include "world.hpp"

#include <vdr/cli/checks.hpp>
#include <vdr/grasp/parameters.hpp>
#include <vdr/model/model.hpp>
#include <vdr/scene/scene.hpp>
#include <vdr/service/service.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/hand.h>

#include <cstdint>
#include <optional>
#include <sstream>

namespace vdr::grasp_service {

// The whole service; main.cpp calls it, and vdr-compose runs it in a thread
// beside others (docs/performance.md, "Composition").
int run(int argc, char** argv) {
  service::Service svc("grasp",
                       "Grasp service: ContactForces + HandState -> grasp cycle -> GraspStatus, "
                       "GraspEvent, ObjectState.");
  std::string scene_path;
  std::string config_path;
  std::string models_dir = std::string(VDR_SOURCE_DIR) + "/deploy/models";
  double floor_z_m = -1.0;
  std::optional<double> mu;
  svc.cli()
      .add_option("--scene", scene_path, "Scene file (YAML); the first object is grasped")
      ->required()
      ->check(CLI::ExistingFile);
  svc.cli()
      .add_option("--config", config_path, "Grasp parameters (YAML, deploy/config/grasp.yaml)")
      ->check(CLI::ExistingFile);
  svc.cli()
      .add_option("--models-dir", models_dir, "Folder that relative model paths refer to")
      ->capture_default_str();
  svc.cli()
      .add_option("--floor-z", floor_z_m, "Height of the floor where no support is below, m")
      ->check(cli::finite_range(-1000.0, 1000.0))
      ->capture_default_str();
  svc.cli()
      .add_option("--mu", mu, "Friction coefficient for every contact, overrides the force stage's")
      ->check(cli::finite_range(0.0, 10.0));
  if (const int code = svc.parse(argc, argv); code >= 0) return code;

  return svc.run([&] {
    const scene::Scene world = scene::load_scene(scene_path, models_dir);
    if (world.objects.empty()) throw std::invalid_argument(scene_path + ": no object to grasp");
    const scene::Body& target = world.objects.front();
    const grasp::Parameters parameters =
        config_path.empty() ? grasp::Parameters{} : grasp::load_parameters(config_path);
    // A palm the hand lacks would never be seen in a HandState: say so now.
    const model::Model hand = model::Model::from_urdf_file(world.hand_model_path);
    if (hand.link_index(parameters.palm_link) < 0) {
      throw std::invalid_argument(
          (config_path.empty() ? "the default grasp parameters" : config_path) + ": palm_link '" +
          parameters.palm_link + "' is not a link of " + world.hand_model_path);
    }
    const Supports supports(world, floor_z_m);
    grasp::GraspController dut(parameters, object_model(target), target.T_world_body);
    // Under lockstep the HandState of every sample is sure to arrive; a cycle
    // whose HandState is not in yet (it normally comes first: one hop against
    // three) waits for it this long rather than use an older palm.
    const auto palm_wait = svc.stream_class() == dds::QosClass::kLockstep
                               ? std::chrono::milliseconds(1000)
                               : std::chrono::milliseconds(0);
    PalmHistory palms;

    msg::ObjectState object_msg;
    msg::GraspStatus status_msg;
    msg::GraspEvent event_msg;
    std::vector<grasp::ContactInput> contacts;
    std::uint64_t processed = 0, rejected = 0, events = 0;
    // The controller's clock: s since the first sample's source stamp. (Epoch
    // nanoseconds as a double would keep only ~0.24 us at today's epoch, and
    // the landing event reports times on this clock.)
    std::optional<std::uint64_t> first_stamp_ns;

    service::Listener<msg::HandState> hand_states(
        svc, topics::kHandState, [&](const msg::HandState& s, const dds::SampleInfo&) {
          for (const auto& l : s.links()) {
            if (l.link() == parameters.palm_link) {
              palms.add(s.header().sequence_number(), service::from_msg(l.T_world_link()));
            }
          }
        });
    service::Output<msg::GraspStatus> status_writer(svc, topics::kGraspStatus);
    service::Output<msg::GraspEvent> event_writer(svc, topics::kGraspEvent);
    service::Output<msg::ObjectState> object_writer(svc, topics::kObjectState);
    service::Input<msg::ContactForces> forces(
        svc, topics::kContactForces, [&](const msg::ContactForces& f) {
          const auto T_world_palm = palms.palm_for(f.header().sequence_number(), palm_wait);
          if (!T_world_palm) return;  // no HandState yet: nothing to attach to
          to_contact_inputs(f, contacts);
          if (mu) {
            for (auto& c : contacts) c.mu = *mu;
          }
          const std::uint64_t stamp_ns = f.header().source_stamp_ns();
          if (!first_stamp_ns) first_stamp_ns = stamp_ns;
          // Signed: a sample stamped before the first one is the controller's to refuse.
          const double time_s =
              static_cast<double>(static_cast<std::int64_t>(stamp_ns - *first_stamp_ns)) * 1e-9;
          const auto support = supports.below(dut.object_frame().T_world_object().translation());
          const grasp::GraspOutput* out = nullptr;
          try {
            out = &dut.update(time_s, contacts, *T_world_palm, support);
          } catch (const grasp::InputError& e) {
            ++rejected;
            svc.log("ContactForces " + std::to_string(f.header().sequence_number()) +
                    " rejected: " + e.what());
            return;
          }
          msg::Header header = f.header();
          header.stages().grasp_ns(service::now_ns());
          for (const auto& e : out->events) {
            to_grasp_event(e, svc.source_id(), target.name, header, event_msg);
            event_writer.write(event_msg);
            ++events;
            svc.log(std::string(core::to_string(e.from)) + " -> " +
                    std::string(core::to_string(e.to)) + ": " + e.reason);
          }
          to_object_state(out->object, svc.source_id(), target.name, header, object_msg);
          object_writer.write(object_msg);
          to_grasp_status(*out, svc.source_id(), target.name, header, status_msg);
          status_writer.write(status_msg);
          ++processed;
        });

    const msg::Header initial;
    const auto initial_state =
        dut.object_frame().state(supports.below(target.T_world_body.translation()));
    to_object_state(initial_state, svc.source_id(), target.name, initial, object_msg);
    object_writer.write(object_msg);
    svc.log("object '" + target.name + "' at world, domain " +
            std::to_string(svc.participant().domain_id()));
    svc.summary([&] {
      std::ostringstream line;
      line << "processed=" << processed << " rejected=" << rejected << " events=" << events
           << " segment=" << core::to_string(dut.segment());
      return line.str();
    });
    svc.spin();
  });
}

}  // namespace vdr::grasp_service
