// vdr-grasp: ContactForces and HandState in; the stable grasping conditions
// (paper section 5), the grasp cycle (section 6), and the one writer of the
// object's parent frame and pose. GraspStatus every cycle, GraspEvent on each
// transition, ObjectState (exclusive owner) every cycle.

#include "checkpoint.hpp"
#include "conversions.hpp"
#include "publication.hpp"
#include "world.hpp"

#include <vdr/cli/checks.hpp>
#include <vdr/grasp/parameters.hpp>
#include <vdr/model/hand_description.hpp>
#include <vdr/model/model.hpp>
#include <vdr/scene/scene.hpp>
#include <vdr/service/package_path_option.hpp>
#include <vdr/service/service.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/hand.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <sstream>

namespace vdr::grasp_service {
namespace {
// Below the primary's 10 (deploy/qos/vdr_profiles.xml, state.writer).
constexpr std::uint32_t kStandbyOwnershipStrength = 5;
}  // namespace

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
  std::string state_file;
  double checkpoint_period_s = 0.1;
  bool standby = false;
  double primary_wait_s = 5.0;
  svc.cli().add_flag("--standby", standby,
                     "Hot standby of another vdr-grasp: compute the same state, write ObjectState "
                     "with a lower ownership strength, and publish GraspEvent and GraspStatus only "
                     "once the primary is gone (docs/grasp.md, \"Hot standby\")");
  svc.cli()
      .add_option("--primary-wait", primary_wait_s,
                  "A standby takes over by itself when no primary appeared within this, s")
      ->check(cli::finite_range(0.0, cli::kMaxSeconds))
      ->capture_default_str();
  svc.cli().add_option("--state-file", state_file,
                       "Checkpoint of the grasp state: resumed from when it exists, kept up to "
                       "date (docs/grasp.md, \"Surviving a restart\")");
  svc.cli()
      .add_option("--checkpoint-period", checkpoint_period_s,
                  "Longest time between checkpoints while nothing changes, s of sample time "
                  "(every change of segment, parent or stability is written at once)")
      ->check(cli::finite_range(0.001, 3600.0))
      ->capture_default_str();
  service::add_package_path_option(svc.cli());
  if (const int code = svc.parse(argc, argv); code >= 0) return code;

  return svc.run([&] {
    const scene::Scene world = scene::load_scene(scene_path, models_dir);
    if (world.objects.empty()) throw std::invalid_argument(scene_path + ": no object to grasp");
    const scene::Body& target = world.objects.front();
    // The palm comes from the hand description; a config's palm_link overrides it.
    const model::Model hand = model::Model::from_urdf_file(world.hand_model_path);
    const model::HandDescription description = model::find_hand_description(hand);
    for (const std::string& warning : description.warnings) svc.log("warning: " + warning);
    grasp::Parameters base;
    base.palm_link = description.palm;
    const grasp::Parameters parameters =
        config_path.empty() ? base : grasp::load_parameters(config_path, base);
    // A palm the hand lacks would never be seen in a HandState: say so now.
    if (hand.link_index(parameters.palm_link) < 0) {
      throw std::invalid_argument(config_path + ": palm_link '" + parameters.palm_link +
                                  "' is not a link of " + world.hand_model_path);
    }
    if (parameters.palm_link != description.palm) {
      svc.log("palm '" + parameters.palm_link + "' from " + config_path + ", not '" +
              description.palm + "' of " + description.source);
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

    // What a restarted service resumes from (checkpoint.hpp). `saved` is
    // what was last written, with the count of events published since.
    ServiceCheckpoint saved;
    const char* run_id = std::getenv("VDR_RUN_ID");
    saved.run_id = run_id ? run_id : "";
    saved.object = target.name;
    saved.palm_link = parameters.palm_link;
    std::optional<ServiceCheckpoint> resumed;
    if (!state_file.empty()) resumed = read_checkpoint(state_file);
    if (resumed && resumed->run_id != saved.run_id) {
      svc.log("starting afresh: " + state_file + " is the checkpoint of run '" + resumed->run_id +
              "', this is run '" + saved.run_id + "'");
      resumed.reset();
    }
    if (resumed) {
      if (resumed->object != target.name || resumed->palm_link != parameters.palm_link) {
        throw CheckpointError(state_file + ": a checkpoint of object '" + resumed->object +
                              "' on palm '" + resumed->palm_link + "'; this service grasps '" +
                              target.name + "' with palm '" + parameters.palm_link +
                              "' (a file of another run?)");
      }
      try {
        dut.resume(resumed->controller);
      } catch (const grasp::InputError& e) {
        throw CheckpointError(state_file + ": controller: " + e.what());
      }
      saved = *resumed;
    }
    std::uint64_t checkpoints = 0, checkpoint_failures = 0;
    const auto checkpoint = [&](const msg::Header& header) {
      ServiceCheckpoint next = saved;
      next.last_sequence = header.sequence_number();
      next.last_stamp_ns = header.source_stamp_ns();
      next.controller = dut.checkpoint();
      next.written_unix_ns = service::now_ns();
      try {
        write_checkpoint(state_file, next);
        ++checkpoints;
      } catch (const CheckpointError& e) {
        // The live state is unaffected; only a restart would resume from an older one.
        if (checkpoint_failures++ == 0) svc.log(std::string("warning: ") + e.what());
      }
      saved = std::move(next);
    };
    // A checkpoint is due when anything but the clocks changed since the last one.
    const auto changed_since_saved = [&] {
      const auto& k = saved.controller;
      const auto& frame = dut.object_frame();
      return k.segment != dut.segment() || k.frame.attached != frame.attached() ||
             k.frame.resting != frame.resting() || k.frame.parent != frame.parent() ||
             k.stability.stable != dut.stability().stable() ||
             k.stability.since_s != dut.stability().since_s() ||
             k.approach_armed != dut.approach_armed() || k.lifted != dut.lifted();
    };

    msg::ObjectState object_msg;
    msg::GraspStatus status_msg;
    msg::GraspEvent event_msg;
    std::vector<grasp::ContactInput> contacts;
    std::uint64_t processed = 0, rejected = 0, repeated = 0, palm_passed = 0, palm_latest = 0;
    // The controller's clock: s since the first sample's source stamp. (Epoch
    // nanoseconds as a double would keep only ~0.24 us at today's epoch, and
    // the landing event reports times on this clock.) A resumed service keeps
    // the dead one's origin, so the controller's times continue.
    std::optional<std::uint64_t> first_stamp_ns;
    std::optional<std::uint64_t> last_stamp_ns;
    if (resumed) {
      first_stamp_ns = resumed->first_stamp_ns;
      last_stamp_ns = resumed->last_stamp_ns;
    }

    service::Listener<msg::HandState> hand_states(
        svc, topics::kHandState, [&](const msg::HandState& s, const dds::SampleInfo&) {
          for (const auto& l : s.links()) {
            if (l.link() == parameters.palm_link) {
              palms.add(s.header().sequence_number(), s.header().source_stamp_ns(),
                        service::from_msg(l.T_world_link()));
            }
          }
        });
    // A standby's ObjectState loses to the primary's while the primary lives.
    dds::WriterOptions object_options;
    if (standby) object_options.ownership_strength = kStandbyOwnershipStrength;
    service::Output<msg::ObjectState> object_writer(svc, topics::kObjectState, object_options);
    Publication publication(svc, standby,
                            std::chrono::duration_cast<std::chrono::nanoseconds>(
                                std::chrono::duration<double>(primary_wait_s)));
    if (standby) svc.every(std::chrono::milliseconds(20), [&] { publication.check(); });
    // This service owns the object's state (exclusive ownership, strength 10;
    // docs/qos.md). Its own reader of ObjectState gets only the strongest
    // live writer's samples: any other writer's reaching it outranks this
    // service, and collision then follows that writer, not the grasp logic.
    // Ownership cannot refuse a stronger writer; DDS Security permissions on
    // the topic can. Said loudly and counted. A listener, not an Input: its
    // own samples, every cycle, must not wake the service's thread.
    const dds::WriterGuid own_object_writer = object_writer.writer().guid();
    std::atomic<std::uint64_t> overridden{0};
    service::Listener<msg::ObjectState> object_echo(
        svc, topics::kObjectState, [&](const msg::ObjectState& s, const dds::SampleInfo& info) {
          if (info.writer == own_object_writer || s.object_id() != target.name) return;
          // A standby's state is outranked by the primary's by design.
          if (!publication.active()) return;
          if (overridden++ % 100 == 0) {
            svc.log("warning: ObjectState of '" + target.name + "' from another writer (" +
                    dds::to_hex(info.writer) + ", source_id '" + s.source_id().to_string() +
                    "', parent '" + s.parent_frame().to_string() +
                    "') outranks this service's: its ownership strength is higher, so collision "
                    "places the object where that writer says, not where the grasp logic "
                    "does; keep other writers off ObjectState (DDS Security permissions, "
                    "docs/qos.md) (" +
                    std::to_string(overridden.load()) + " such samples, logged once per 100)");
          }
        });
    service::Input<msg::ContactForces> forces(
        svc, topics::kContactForces, [&](const msg::ContactForces& f) {
          const std::uint64_t stamp_ns = f.header().source_stamp_ns();
          // A sample this state already includes: replayed from a stage's
          // history to a restarted service, or by a restarted stage.
          if (last_stamp_ns && stamp_ns <= *last_stamp_ns) {
            ++repeated;
            return;
          }
          const auto palm = palms.palm_for(f.header().sequence_number(), stamp_ns, palm_wait);
          using Kind = PalmHistory::Lookup::Kind;
          if (palm.kind == Kind::kNone) return;  // no HandState yet: nothing to attach to
          if (palm.kind == Kind::kPassed) {
            // Its palm is long gone: judging it with a newer palm would move the object wrongly.
            if (palm_passed++ % 100 == 0) {
              svc.log("ContactForces " + std::to_string(f.header().sequence_number()) +
                      " skipped: its HandState was overwritten by newer ones (" +
                      std::to_string(palm_passed) + " so far)");
            }
            return;
          }
          if (palm.kind == Kind::kLatest) ++palm_latest;
          to_contact_inputs(f, contacts);
          if (mu) {
            for (auto& c : contacts) c.mu = *mu;
          }
          if (!first_stamp_ns) first_stamp_ns = stamp_ns;
          // Signed: a sample stamped before the first one is the controller's to refuse.
          const double time_s =
              static_cast<double>(static_cast<std::int64_t>(stamp_ns - *first_stamp_ns)) * 1e-9;
          const auto support = supports.below(dut.object_frame().T_world_object().translation());
          const grasp::GraspOutput* out = nullptr;
          try {
            out = &dut.update(time_s, contacts, palm.T_world_palm, support);
          } catch (const grasp::InputError& e) {
            ++rejected;
            svc.log("ContactForces " + std::to_string(f.header().sequence_number()) +
                    " rejected: " + e.what());
            return;
          }
          last_stamp_ns = stamp_ns;
          msg::Header header = f.header();
          header.stages().grasp_ns(service::now_ns());
          // The checkpoint that counts the cycle's events is on disk before
          // they are published: a restart never publishes one twice.
          const std::uint64_t first_event = saved.events + 1;
          saved.events += out->events.size();
          if (!state_file.empty() &&
              (!out->events.empty() || changed_since_saved() ||
               time_s - saved.controller.last_time_s >= checkpoint_period_s)) {
            saved.first_stamp_ns = *first_stamp_ns;
            checkpoint(header);
          }
          if (standby) publication.check();
          std::uint64_t number = first_event;
          for (const auto& e : out->events) {
            to_grasp_event(e, svc.source_id(), target.name, header, event_msg);
            event_msg.event_number(number++);
            publication.event(event_msg);
            svc.log(std::string(publication.active() ? "" : "(standby) ") +
                    std::string(core::to_string(e.from)) + " -> " +
                    std::string(core::to_string(e.to)) + ": " + e.reason);
          }
          to_object_state(out->object, svc.source_id(), target.name, header, object_msg);
          object_writer.write(object_msg);
          to_grasp_status(*out, svc.source_id(), target.name, header, status_msg);
          publication.status(status_msg);
          ++processed;
        });

    // The current state at once, for a collision service that is waiting for
    // it (after a restart, the resumed one: nothing moved).
    msg::Header initial;
    if (resumed) {
      initial.sequence_number(resumed->last_sequence);
      initial.source_stamp_ns(resumed->last_stamp_ns);
    }
    const auto initial_state =
        dut.object_frame().state(supports.below(dut.object_frame().T_world_object().translation()));
    to_object_state(initial_state, svc.source_id(), target.name, initial, object_msg);
    object_writer.write(object_msg);
    if (resumed) {
      const double age_s = static_cast<double>(static_cast<std::int64_t>(
                               service::now_ns() - resumed->written_unix_ns)) *
                           1e-9;
      std::ostringstream line;
      line << "resumed from " << state_file << " (written " << age_s << " s ago): segment "
           << core::to_string(dut.segment()) << ", object '" << target.name << "' "
           << (dut.object_frame().attached() ? "attached to " : "under ")
           << dut.object_frame().parent() << ", " << resumed->events << " events so far, domain "
           << svc.participant().domain_id();
      svc.log(line.str());
    } else {
      svc.log("object '" + target.name + "' at world, domain " +
              std::to_string(svc.participant().domain_id()));
    }
    svc.summary([&] {
      std::ostringstream line;
      line << "processed=" << processed << " rejected=" << rejected << " events=" << saved.events
           << " segment=" << core::to_string(dut.segment()) << " repeated=" << repeated
           << " palm_passed=" << palm_passed << " palm_latest=" << palm_latest
           << " overridden=" << overridden.load();
      if (!state_file.empty()) {
        line << " checkpoints=" << checkpoints << " checkpoint_failures=" << checkpoint_failures;
      }
      if (standby) line << " role=" << (publication.active() ? "primary" : "standby");
      return line.str();
    });
    svc.spin();
  });
}

}  // namespace vdr::grasp_service
