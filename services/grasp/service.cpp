// vdr-grasp: ContactForces and HandState in; the stable grasping conditions
// (paper section 5), the grasp cycle (section 6), and the one writer of the
// object's parent frame and pose. GraspStatus every cycle, GraspEvent on each
// transition, ObjectState (exclusive owner) every cycle.

#include "conversions.hpp"

#include <vdr/dds/shutdown.hpp>
#include <vdr/grasp/parameters.hpp>
#include <vdr/model/model.hpp>
#include <vdr/scene/scene.hpp>
#include <vdr/service/common.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/hand.h>

#include <array>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <sstream>

namespace {
constexpr const char* kProgram = "vdr-grasp";

// The grasp library's view of an object model: its first cylinder or sphere
// collision element gives shape, axis and centre; mass from the scene or the model.
vdr::grasp::ObjectModel object_model(const vdr::scene::Body& body) {
  using Kind = vdr::model::Geometry::Kind;
  const auto model = vdr::model::Model::from_urdf_file(body.model_path);
  vdr::grasp::ObjectModel out;
  out.name = body.name;
  out.mass_kg = body.mass_kg > 0 ? body.mass_kg : model.total_mass_kg();
  for (const auto& shape : model.root().collisions) {
    const auto& g = shape.geometry;
    if (g.kind != Kind::kCylinder && g.kind != Kind::kSphere) continue;
    out.shape = g.kind == Kind::kCylinder ? vdr::grasp::ObjectShape::kCylinder
                                          : vdr::grasp::ObjectShape::kSphere;
    out.radius_m = g.radius_m;
    out.half_length_m = 0.5 * g.length_m;
    out.axis_object = shape.T_link_shape.linear() * Eigen::Vector3d::UnitZ();
    out.centre_object = shape.T_link_shape.translation();
    return out;
  }
  throw std::invalid_argument(body.model_path + ": object '" + body.name +
                              "' has no cylinder or sphere collision element");
}

// The support top below a point: the highest support box whose footprint holds it.
class Supports {
 public:
  Supports(const vdr::scene::Scene& scene, double floor_z_m) : floor_z_m_(floor_z_m) {
    using Kind = vdr::model::Geometry::Kind;
    for (const auto& s : scene.supports) {
      const auto model = vdr::model::Model::from_urdf_file(s.model_path);
      for (const auto& shape : model.root().collisions) {
        if (shape.geometry.kind != Kind::kBox) continue;
        const Eigen::Isometry3d T = s.T_world_body * shape.T_link_shape;
        boxes_.push_back({T, 0.5 * shape.geometry.box_size_m});
      }
    }
  }
  vdr::grasp::SupportState below(const Eigen::Vector3d& p_world) const {
    double top = floor_z_m_;
    for (const auto& b : boxes_) {
      const Eigen::Vector3d local = b.T_world_box.inverse() * p_world;
      if (std::abs(local.x()) <= b.half_m.x() && std::abs(local.y()) <= b.half_m.y()) {
        top = std::max(top, (b.T_world_box * Eigen::Vector3d(0, 0, b.half_m.z())).z());
      }
    }
    return {top};
  }

 private:
  struct Box {
    Eigen::Isometry3d T_world_box;
    Eigen::Vector3d half_m;
  };
  std::vector<Box> boxes_;  // axis-aligned-in-z support boxes
  double floor_z_m_;
};
}  // namespace

namespace vdr::grasp_service {

// The whole service; main.cpp calls it, and vdr-compose runs it in a thread
// beside others (docs/performance.md, "Composition").
int run(int argc, char** argv) {
  using namespace vdr;
  CLI::App app{
      "Grasp service: ContactForces + HandState -> stable grasping conditions, the grasp "
      "cycle and the object's parent frame -> GraspStatus, GraspEvent, ObjectState.",
      kProgram};
  std::string scene_path;
  std::string config_path;
  std::string models_dir = std::string(VDR_SOURCE_DIR) + "/deploy/models";
  double floor_z_m = -1.0;
  std::optional<double> mu;
  service::DdsOptions dds_options;
  app.add_option("--scene", scene_path, "Scene file (YAML); the first object is grasped")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--config", config_path, "Grasp parameters (YAML, deploy/config/grasp.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--models-dir", models_dir, "Folder that relative model paths refer to")
      ->capture_default_str();
  app.add_option("--floor-z", floor_z_m, "Height of the floor where no support is below, m")
      ->capture_default_str();
  app.add_option("--mu", mu, "Friction coefficient for every contact, overrides the force stage's")
      ->check(CLI::NonNegativeNumber);
  service::add_dds_options(app, dds_options, "grasp");
  if (const int code = service::parse_command_line(app, argc, argv); code >= 0) return code;

  dds::install_shutdown_handlers();
  try {
    const scene::Scene world = scene::load_scene(scene_path, models_dir);
    if (world.objects.empty()) throw std::invalid_argument(scene_path + ": no object to grasp");
    const scene::Body& target = world.objects.front();
    grasp::Parameters parameters =
        config_path.empty() ? grasp::Parameters{} : grasp::load_parameters(config_path);
    const Supports supports(world, floor_z_m);
    grasp::GraspController dut(parameters, object_model(target), target.T_world_body);

    dds::Participant participant(dds_options.participant_config(kProgram));
    // Palm poses by sequence number: the ContactForces of sample n is judged
    // with the palm of sample n (a ring, so a late stage never reads a newer palm).
    constexpr std::size_t kPalmRing = 256;
    // Under lockstep the HandState of every sample is sure to arrive; a cycle
    // whose HandState is not in yet (it normally comes first: one hop against
    // three) waits for it this long rather than use an older palm. (A slot
    // already holding a later sample means it came and went: no wait.)
    constexpr auto kLockstepPalmWait = std::chrono::seconds(1);
    std::mutex palm_mutex;
    std::condition_variable palm_arrived;  // notified after every HandState
    std::array<std::pair<std::uint64_t, Eigen::Isometry3d>, kPalmRing> palms{};
    Eigen::Isometry3d latest_palm = Eigen::Isometry3d::Identity();
    bool have_palm = false;
    dds::Reader<msg::HandState> hand(participant, topics::kHandState, dds_options.stream_class(),
                                     [&](const msg::HandState& s, const dds::SampleInfo&) {
                                       for (const auto& l : s.links()) {
                                         if (l.link() != parameters.palm_link) continue;
                                         std::lock_guard<std::mutex> lock(palm_mutex);
                                         latest_palm = service::from_msg(l.T_world_link());
                                         palms[s.header().sequence_number() % kPalmRing] = {
                                             s.header().sequence_number(), latest_palm};
                                         have_palm = true;
                                       }
                                       palm_arrived.notify_all();
                                     });
    dds::Reader<msg::ContactForces> forces(participant, topics::kContactForces,
                                           dds_options.stream_class());
    dds::Writer<msg::GraspStatus> status_writer(participant, topics::kGraspStatus,
                                                dds_options.stream_class());
    dds::Writer<msg::GraspEvent> event_writer(participant, topics::kGraspEvent,
                                              dds::QosClass::kEvent);
    dds::Writer<msg::ObjectState> object_writer(participant, topics::kObjectState,
                                                dds::QosClass::kState);

    msg::Header initial;
    msg::ObjectState object_msg;
    const auto initial_state =
        dut.object_frame().state(supports.below(target.T_world_body.translation()));
    grasp_service::to_object_state(initial_state, dds_options.source_id, target.name, initial,
                                   object_msg);
    object_writer.write(object_msg);
    service::log(kProgram, "object '" + target.name + "' at world, domain " +
                               std::to_string(participant.domain_id()));

    msg::ContactForces in;
    msg::GraspStatus status_msg;
    msg::GraspEvent event_msg;
    std::vector<grasp::ContactInput> contacts;
    std::uint64_t processed = 0, rejected = 0, events = 0;
    // The controller's clock: s since the first sample's source stamp. (Epoch
    // nanoseconds as a double would keep only ~0.24 us at today's epoch, and
    // the landing event reports times on this clock.)
    std::optional<std::uint64_t> first_stamp_ns;
    auto handle = [&](const msg::ContactForces& f) {
      Eigen::Isometry3d T_world_palm;
      {
        const std::uint64_t seq = f.header().sequence_number();
        std::unique_lock<std::mutex> lock(palm_mutex);
        if (dds_options.stream_class() == dds::QosClass::kLockstep) {
          palm_arrived.wait_for(lock, kLockstepPalmWait,
                                [&] { return palms[seq % kPalmRing].first >= seq; });
        }
        if (!have_palm) return;  // no HandState yet: nothing to attach to
        const auto& slot = palms[seq % kPalmRing];
        T_world_palm = slot.first == seq ? slot.second : latest_palm;
      }
      grasp_service::to_contact_inputs(f, contacts);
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
        out = &dut.update(time_s, contacts, T_world_palm, support);
      } catch (const grasp::InputError& e) {
        ++rejected;
        service::log(kProgram, "ContactForces " + std::to_string(f.header().sequence_number()) +
                                   " rejected: " + e.what());
        return;
      }
      msg::Header header = f.header();
      header.stages().grasp_ns(service::now_ns());
      for (const auto& e : out->events) {
        grasp_service::to_grasp_event(e, dds_options.source_id, target.name, header, event_msg);
        event_writer.write(event_msg);
        ++events;
        service::log(kProgram, std::string(core::to_string(e.from)) + " -> " +
                                   std::string(core::to_string(e.to)) + ": " + e.reason);
      }
      grasp_service::to_object_state(out->object, dds_options.source_id, target.name, header,
                                     object_msg);
      object_writer.write(object_msg);
      grasp_service::to_grasp_status(*out, dds_options.source_id, target.name, header, status_msg);
      status_writer.write(status_msg);
      ++processed;
    };
    while (!dds::shutdown_requested()) {
      if (forces.take(in, nullptr, std::chrono::milliseconds(50))) handle(in);
    }
    // What already arrived is handled too, within the exit budget: a writer
    // blocked by a reader that never acknowledges must not hold the exit.
    while (dds::exit_ack_budget_left().count() > 0 &&
           forces.take(in, nullptr, std::chrono::nanoseconds::zero())) {
      handle(in);
    }
    dds::wait_for_acknowledgments_at_exit(event_writer, object_writer, status_writer);
    std::ostringstream line;
    line << "summary: processed=" << processed << " rejected=" << rejected << " events=" << events
         << " segment=" << core::to_string(dut.segment());
    service::log(kProgram, line.str());
  } catch (const std::exception& e) {
    service::log(kProgram, std::string("error: ") + e.what());
    return 1;
  }
  return 0;
}

}  // namespace vdr::grasp_service
