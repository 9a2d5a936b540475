#pragma once
// The grasp service's state on disk, so that a restarted vdr-grasp resumes the
// object's parent frame, its pose, the grasp segment and the event count
// exactly where the dead one left them (docs/grasp.md, "Surviving a restart").
// One JSON file, replaced atomically (written beside it, then renamed), so a
// reader finds either the previous or the new checkpoint, never a mix.

#include <vdr/grasp/grasp_controller.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

namespace vdr::grasp_service {

struct ServiceCheckpoint {
  // The launcher's run ($VDR_RUN_ID; empty outside the launcher): a run
  // directory used again holds the checkpoint of another run, never resumed.
  std::string run_id;
  std::string object;     // the grasped object's name
  std::string palm_link;  // the palm it is attached to while carried
  // The last ContactForces sample whose cycle the controller state includes.
  std::uint64_t last_sequence{0};
  std::uint64_t last_stamp_ns{0};
  // The origin of the controller's clock (the first sample's source stamp).
  std::uint64_t first_stamp_ns{0};
  // GraspEvents published so far: the last event_number.
  std::uint64_t events{0};
  std::uint64_t written_unix_ns{0};  // when it was written, system clock
  grasp::GraspController::Checkpoint controller;
};

// Names the file and what is wrong with it.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string to_json_text(const ServiceCheckpoint& checkpoint);
// `source` names the text in errors ("grasp.state.json: controller.segment: ...").
ServiceCheckpoint parse_checkpoint(const std::string& text, const std::string& source);

// Writes `checkpoint` to `path` atomically: to `path`.tmp, then rename().
// Throws CheckpointError naming the file and the system's reason. Not
// fsync'ed: it survives the process, not the host's power (a standby on
// another host covers that).
void write_checkpoint(const std::filesystem::path& path, const ServiceCheckpoint& checkpoint);
// nullopt when there is no file; throws CheckpointError when it cannot be
// read or parsed.
std::optional<ServiceCheckpoint> read_checkpoint(const std::filesystem::path& path);

}  // namespace vdr::grasp_service
