// vdr-collision: HandState and ObjectState in; every contact between the
// hand's links and the objects, and between the objects and their supports,
// found with FCL; ContactSet out every cycle (empty when nothing touches).

#include "conversions.hpp"

#include <vdr/collision/collision_scene.hpp>
#include <vdr/dds/shutdown.hpp>
#include <vdr/scene/scene.hpp>
#include <vdr/service/common.hpp>
#include <vdr/topics/topics.hpp>

#include <mutex>
#include <sstream>

namespace {
constexpr const char* kProgram = "vdr-collision";
}

namespace vdr::collision_service {

// The whole service; main.cpp calls it, and vdr-compose runs it in a thread
// beside others (docs/performance.md, "Composition").
int run(int argc, char** argv) {
  using namespace vdr;
  CLI::App app{
      "Collision service: HandState + ObjectState -> FCL contacts between hand links, "
      "objects and supports -> ContactSet.",
      kProgram};
  std::string scene_path;
  std::string models_dir = std::string(VDR_SOURCE_DIR) + "/deploy/models";
  service::DdsOptions dds_options;
  app.add_option("--scene", scene_path, "Scene file (YAML): hand, objects, supports")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--models-dir", models_dir, "Folder that relative model paths refer to")
      ->capture_default_str();
  service::add_dds_options(app, dds_options, "collision");
  if (const int code = service::parse_command_line(app, argc, argv); code >= 0) return code;

  dds::install_shutdown_handlers();
  try {
    const scene::Scene world = scene::load_scene(scene_path, models_dir);
    const model::Model hand = model::Model::from_urdf_file(world.hand_model_path);
    std::vector<model::Model> body_models;
    std::vector<std::string> body_names;
    std::vector<Eigen::Isometry3d> T_world_body;  // objects, then supports
    for (const auto* list : {&world.objects, &world.supports}) {
      for (const auto& b : *list) {
        body_models.push_back(model::Model::from_urdf_file(b.model_path));
        body_names.push_back(b.name);
        T_world_body.push_back(b.T_world_body);
      }
    }
    std::vector<collision::ObjectSpec> specs;
    for (std::size_t i = 0; i < body_models.size(); ++i) {
      specs.push_back({body_names[i], &body_models[i],
                       i < world.objects.size() ? collision::ObjectRole::kGraspable
                                                : collision::ObjectRole::kSupport});
    }
    collision::CollisionScene dut(hand, specs);
    kinematics::Workspace ws(hand);
    collision_service::HandStateReader hand_reader(hand);

    // The latest ObjectState of each graspable object (the grasp service owns
    // them). An object attached to a hand link is placed from that link's pose
    // in the HandState being processed and its frozen T_parent_object (the
    // paper's scene tree: the object is a child of the palm), so that it moves
    // with the hand of the same glove sample; the world pose in ObjectState is
    // that of an earlier sample.
    struct ObjectPose {
      Eigen::Isometry3d T_world_object;
      int parent_link{-1};  // index of the hand link it is attached to; -1: the world
      Eigen::Isometry3d T_parent_object{Eigen::Isometry3d::Identity()};
    };
    std::mutex objects_mutex;
    std::vector<ObjectPose> object_poses;
    for (std::size_t i = 0; i < world.objects.size(); ++i) {
      object_poses.push_back({T_world_body[i], -1, Eigen::Isometry3d::Identity()});
    }
    dds::Participant participant(dds_options.participant_config(kProgram));
    dds::Reader<msg::ObjectState> objects(
        participant, topics::kObjectState, dds::QosClass::kState,
        [&](const msg::ObjectState& s, const dds::SampleInfo&) {
          for (std::size_t i = 0; i < world.objects.size(); ++i) {
            if (s.object_id() == world.objects[i].name) {
              std::lock_guard<std::mutex> lock(objects_mutex);
              object_poses[i].T_world_object = service::from_msg(s.T_world_object());
              object_poses[i].parent_link = hand.link_index(s.parent_frame().to_string());
              object_poses[i].T_parent_object = service::from_msg(s.T_parent_object());
            }
          }
        });
    dds::Reader<msg::HandState> states(participant, topics::kHandState, dds_options.stream_class());
    dds::Writer<msg::ContactSet> writer(participant, topics::kContactSet,
                                        dds_options.stream_class());
    service::log(kProgram, "scene " + scene_path + ": " + std::to_string(world.objects.size()) +
                               " objects, " + std::to_string(world.supports.size()) +
                               " supports, " + std::to_string(dut.num_elements()) +
                               " collision elements; domain " +
                               std::to_string(participant.domain_id()));

    msg::HandState state;
    msg::ContactSet out;
    collision_service::ContactSetFiller filler;
    collision::ContactSet contacts;
    std::uint64_t processed = 0, rejected = 0, with_contact = 0, truncated = 0;
    auto handle = [&](const msg::HandState& s) {
      if (auto error = hand_reader.read(s, ws)) {
        ++rejected;
        service::log(kProgram, "HandState " + std::to_string(s.header().sequence_number()) +
                                   " rejected: " + *error);
        return;
      }
      {
        std::lock_guard<std::mutex> lock(objects_mutex);
        for (std::size_t i = 0; i < object_poses.size(); ++i) {
          const ObjectPose& o = object_poses[i];
          T_world_body[i] =
              o.parent_link >= 0
                  ? ws.T_world_link[static_cast<std::size_t>(o.parent_link)] * o.T_parent_object
                  : o.T_world_object;
        }
      }
      dut.update(ws, T_world_body);
      dut.find_contacts(contacts);
      filler.fill(contacts, T_world_body, dds_options.source_id, s.header(), out);
      if (out.dropped_contacts() > 0 && truncated++ % 1000 == 0) {
        service::log(kProgram, "HandState " + std::to_string(s.header().sequence_number()) + ": " +
                                   std::to_string(contacts.contacts.size()) +
                                   " contacts, above the IDL bound of " +
                                   std::to_string(msg::kMaxContacts) + "; " +
                                   std::to_string(out.dropped_contacts()) +
                                   " object-support contacts not carried (ContactSet."
                                   "dropped_contacts; logged once per 1000 such cycles)");
      }
      out.header().stages().collision_ns(service::now_ns());
      writer.write(out);
      ++processed;
      if (!contacts.links_in_contact.empty()) ++with_contact;
    };
    while (!dds::shutdown_requested()) {
      if (states.take(state, nullptr, std::chrono::milliseconds(50))) handle(state);
    }
    // What already arrived is handled too, within the exit budget: a writer
    // blocked by a reader that never acknowledges must not hold the exit.
    while (dds::exit_ack_budget_left().count() > 0 &&
           states.take(state, nullptr, std::chrono::nanoseconds::zero())) {
      handle(state);
    }
    dds::wait_for_acknowledgments_at_exit(writer);
    std::ostringstream line;
    line << "summary: processed=" << processed << " rejected=" << rejected
         << " with_contact=" << with_contact << " truncated=" << truncated;
    service::log(kProgram, line.str());
  } catch (const std::exception& e) {
    service::log(kProgram, std::string("error: ") + e.what());
    return 1;
  }
  return 0;
}

}  // namespace vdr::collision_service
