// vdr-collision: HandState and ObjectState in; every contact between the
// hand's links and the objects, and between the objects and their supports,
// found with FCL; ContactSet out every cycle (empty when nothing touches).

#include "bodies.hpp"
#include "conversions.hpp"
#include "feedback_gate.hpp"

#include <vdr/cli/checks.hpp>
#include <vdr/collision/collision_scene.hpp>
#include <vdr/collision/object_placement.hpp>
#include <vdr/model/hand_description.hpp>
#include <vdr/scene/scene.hpp>
#include <vdr/service/package_path_option.hpp>
#include <vdr/service/service.hpp>
#include <vdr/topics/topics.hpp>

#include <atomic>
#include <chrono>
#include <iomanip>
#include <sstream>
#include <thread>

namespace vdr::collision_service {

// The whole service; main.cpp calls it, and vdr-compose runs it in a thread
// beside others (docs/performance.md, "Composition").
int run(int argc, char** argv) {
  service::Service svc("collision",
                       "Collision service: HandState + ObjectState -> FCL contacts -> ContactSet.");
  std::string scene_path;
  std::string models_dir = std::string(VDR_SOURCE_DIR) + "/deploy/models";
  svc.cli()
      .add_option("--scene", scene_path, "Scene file (YAML): hand, objects, supports")
      ->required()
      ->check(CLI::ExistingFile);
  svc.cli()
      .add_option("--models-dir", models_dir, "Folder that relative model paths refer to")
      ->capture_default_str();
  double object_state_wait_s = 2.0;
  svc.cli()
      .add_option("--object-state-wait", object_state_wait_s,
                  "Before the first HandState, wait up to this long for the objects' owner's "
                  "current ObjectState while an ObjectState writer is matched (1.5 s when none "
                  "is: the time to discover it under load), s")
      ->check(cli::finite_range(0.0, 60.0))
      ->capture_default_str();
  std::optional<double> feedback_wait_option;
  svc.cli()
      .add_option("--feedback-wait", feedback_wait_option,
                  "Before each HandState, wait up to this long for the objects' owner's "
                  "ObjectState derived from the previous HandState handled, while the owner is "
                  "alive (0: never wait), s. Default: 0.25 with --qos lockstep, 0 (no wait) with "
                  "stream")
      ->check(cli::finite_range(0.0, 60.0));
  service::add_package_path_option(svc.cli());
  if (const int code = svc.parse(argc, argv); code >= 0) return code;

  return svc.run([&] {
    const scene::Scene world = scene::load_scene(scene_path, models_dir);
    SceneBodies bodies = load_bodies(world);
    const model::Model& hand = bodies.hand;
    // Which links may touch the objects: the hand description's contact links.
    const model::HandDescription description = model::find_hand_description(hand);
    for (const std::string& warning : description.warnings) svc.log("warning: " + warning);
    collision::SceneOptions options;
    options.contact_links = description.contact_links;
    collision::CollisionScene dut(hand, bodies.specs, options);
    kinematics::Workspace ws(hand);
    HandStateReader hand_reader(hand);
    collision::ObjectPlacement objects(std::vector<Eigen::Isometry3d>(
        bodies.T_world_body.begin(),
        bodies.T_world_body.begin() + static_cast<std::ptrdiff_t>(bodies.num_objects)));
    std::vector<Eigen::Isometry3d>& T_world_body = bodies.T_world_body;

    msg::ContactSet out;
    ContactSetFiller filler;
    collision::ContactSet contacts;
    std::uint64_t processed = 0, rejected = 0, with_contact = 0, truncated = 0;
    std::atomic<std::uint64_t> ignored_states{0};  // written by the ObjectState listener
    std::atomic<bool> have_state{false};           // an owner's ObjectState was applied
    // Lockstep is the deterministic class: every sample is handled, so each
    // one is handled against the state its predecessor led to. Stream is
    // latency first: a wait would stand in every sample's way (at 1 kHz the
    // loop collision -> force -> grasp sometimes takes longer than a period).
    constexpr double kLockstepFeedbackWaitS = 0.25, kStreamFeedbackWaitS = 0.0;
    const double feedback_wait_s = feedback_wait_option.value_or(
        svc.stream_class() == dds::QosClass::kLockstep ? kLockstepFeedbackWaitS
                                                       : kStreamFeedbackWaitS);
    if (feedback_wait_s > 0.0) {
      svc.handlers_may_block("--feedback-wait " + std::to_string(feedback_wait_s) +
                             " (each HandState waits for an ObjectState)");
    }
    FeedbackGate feedback;
    std::optional<std::uint64_t> last_handled;  // the last HandState's sequence number
    std::uint64_t feedback_waits = 0, feedback_timeouts = 0;
    const auto feedback_timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(feedback_wait_s));

    service::Listener<msg::ObjectState> object_states(
        svc, topics::kObjectState, [&](const msg::ObjectState& s, const dds::SampleInfo&) {
          if (const auto problem = check_object_state(s)) {
            if (ignored_states++ % 100 == 0) {
              svc.log("ObjectState of '" + s.object_id().to_string() + "' from '" +
                      s.source_id().to_string() + "' ignored: " + *problem +
                      " (logged once per 100 such states)");
            }
            return;
          }
          for (std::size_t i = 0; i < bodies.num_objects; ++i) {
            if (s.object_id() != bodies.names[i]) continue;
            objects.set(i, service::from_msg(s.T_world_object()),
                        hand.link_index(s.parent_frame().to_string()),
                        service::from_msg(s.T_parent_object()));
            have_state = true;
          }
          feedback.applied(s.header().sequence_number());
        });
    service::Output<msg::ContactSet> writer(svc, topics::kContactSet);
    service::Input<msg::HandState> states(svc, topics::kHandState, [&](const msg::HandState& s) {
      if (auto error = hand_reader.read(s, ws)) {
        ++rejected;
        svc.log("HandState " + std::to_string(s.header().sequence_number()) +
                " rejected: " + *error);
        return;
      }
      // The owner's answer to the previous HandState first (feedback_gate.hpp);
      // only while it is alive, so that a dead or stopped owner costs at most
      // its liveliness lease.
      if (feedback_wait_s > 0.0 && last_handled && bodies.num_objects > 0) {
        const auto latest = feedback.latest();
        if ((!latest || *latest < *last_handled) && object_states.stats().alive_writers > 0) {
          ++feedback_waits;
          if (!feedback.wait_for(*last_handled, feedback_timeout) &&
              feedback_timeouts++ % 100 == 0) {
            std::ostringstream line;
            line << "HandState " << s.header().sequence_number()
                 << ": no ObjectState for HandState " << *last_handled << " within "
                 << feedback_wait_s << " s; the objects are placed from the latest ("
                 << feedback_timeouts << " such waits, logged once per 100)";
            svc.log(line.str());
          }
        }
      }
      last_handled = s.header().sequence_number();
      objects.place(ws, T_world_body);
      dut.update(ws, T_world_body);
      dut.find_contacts(contacts);
      filler.fill(contacts, T_world_body, svc.source_id(), s.header(), out);
      if (out.dropped_contacts() > 0 && truncated++ % 1000 == 0) {
        svc.log("HandState " + std::to_string(s.header().sequence_number()) + ": " +
                std::to_string(contacts.contacts.size()) + " contacts, above the IDL bound of " +
                std::to_string(msg::kMaxContacts) + "; " + std::to_string(out.dropped_contacts()) +
                " object-support contacts not carried (ContactSet.dropped_contacts; logged "
                "once per 1000 such cycles)");
      }
      out.header().stages().collision_ns(service::now_ns());
      writer.write(out);
      ++processed;
      if (!contacts.links_in_contact.empty()) ++with_contact;
    });
    svc.log("scene " + scene_path + ": " + std::to_string(world.objects.size()) + " objects, " +
            std::to_string(world.supports.size()) + " supports, " +
            std::to_string(dut.num_elements()) + " collision elements; domain " +
            std::to_string(svc.participant().domain_id()));
    for (const std::string& note : dut.load_notes()) svc.log(note);
    // A collision service started again mid-carry must place an attached
    // object on the palm, not where the scene put it, before it handles the
    // HandStates waiting for it: the owner's current state comes at once
    // (transient local) but from another writer than the HandStates, so wait
    // for it while an owner is matched.
    if (bodies.num_objects > 0 && object_state_wait_s > 0.0) {
      constexpr double kOwnerDiscoveryS = 1.5;
      const auto started = std::chrono::steady_clock::now();
      double waited_s = 0.0;
      while (!have_state && !svc.stopping()) {
        waited_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        const bool owner = object_states.stats().matched_writers > 0;
        if (waited_s >= object_state_wait_s || (!owner && waited_s >= kOwnerDiscoveryS)) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      if (have_state) {
        std::ostringstream line;
        line << "the objects' current state received after " << std::fixed << std::setprecision(3)
             << waited_s << " s";
        svc.log(line.str());
      } else if (object_states.stats().matched_writers > 0) {
        svc.log("warning: no ObjectState within " + std::to_string(object_state_wait_s) +
                " s from the matched owner; the objects start where the scene puts them");
      }
    }
    svc.summary([&] {
      std::ostringstream line;
      line << "processed=" << processed << " rejected=" << rejected
           << " with_contact=" << with_contact << " truncated=" << truncated
           << " ignored_object_states=" << ignored_states.load()
           << " feedback_waits=" << feedback_waits << " feedback_timeouts=" << feedback_timeouts;
      return line.str();
    });
    svc.spin();
  });
}

}  // namespace vdr::collision_service
