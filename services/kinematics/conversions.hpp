#pragma once
// HandCommand -> configuration, and workspace -> HandState: the kinematics
// service's only contact with the IDL types.

#include <vdr/dds/dds.hpp>
#include <vdr/kinematics/forward_kinematics.hpp>
#include <vdr/model/model.hpp>

#include <vdr_idl/glove.h>
#include <vdr_idl/hand.h>

#include <string>
#include <vector>

namespace vdr::kinematics_service {

struct CommandError {
  std::string what;
};

// Maps a command's joint names to q indices, caching the last name list so
// that a stream with a stable joint order costs one comparison per joint.
class CommandMapper {
 public:
  explicit CommandMapper(const model::Model& model);

  // Fills q (size num_positions; joints absent from the command keep their
  // previous value, initially 0 clamped into the limits) and T_world_root.
  // Returns an error, and leaves q unchanged, for unknown or non-actuated
  // joint names and non-finite values.
  std::optional<CommandError> apply(const msg::HandCommand& command, Eigen::VectorXd& q,
                                    Eigen::Isometry3d& T_world_root);

 private:
  const model::Model& model_;
  std::vector<std::string> cached_names_;  // names of the last accepted command, in its order
  std::vector<int> cached_q_index_;        // q index of cached_names_[i]
};

// Throws std::invalid_argument, naming the model file and what is too large,
// for a hand whose links, actuated joints or names exceed what HandState and
// HandCommand carry (idl/common.idl): cut on the wire, they would make every
// later stage reject every sample.
void check_fits_hand_state(const model::Model& hand);

// The stage, one sample at a time (its constructor checks the hand as
// check_fits_hand_state does): command -> limits and couplings -> forward
// kinematics -> HandState, every buffer kept between samples.
class Stage {
 public:
  explicit Stage(const model::Model& hand);
  // Fills `out` (header and source carried from the command, `source_id` as
  // the instance key) and returns nullopt, or returns why the command was
  // rejected and leaves `out` as it was.
  std::optional<CommandError> process(const msg::HandCommand& command, const std::string& source_id,
                                      msg::HandState& out);

 private:
  const model::Model& hand_;
  kinematics::Workspace ws_;
  CommandMapper mapper_;
  Eigen::VectorXd q_, q_clamped_, lower_, upper_;
  Eigen::Isometry3d T_world_root_{Eigen::Isometry3d::Identity()};
  std::vector<bool> clamped_;
};

// One commanding source (docs/qos.md, "One commanding source"): the first
// HandCommand writer heard is followed, by its GUID, whatever its samples say
// of themselves (source_id, joints, sequence numbers); another writer is
// followed only once the followed one has been silent for `takeover_after_s`
// (it died, was unplugged, or a restarted glove came back as a new writer).
// The followed writer's sequence numbers must increase. Any second writer
// interleaved with the glove used to drop the cylinder.
class CommandSourceGate {
 public:
  enum class Verdict {
    kAccepted,
    kOtherWriter,       // not the followed writer, which is alive
    kSequenceNotAfter,  // the followed writer's sequence number did not increase
  };

  // takeover_after_s > 0.
  explicit CommandSourceGate(double takeover_after_s);

  // `now_s`: the receiver's clock, s (monotonic). A writer is "alive" while
  // its last accepted sample is less than takeover_after_s old.
  Verdict admit(const dds::WriterGuid& writer, std::uint64_t sequence, double now_s);

  // Writers followed so far (1 after the first sample; +1 per take-over).
  std::uint64_t writers_followed() const { return writers_followed_; }
  double takeover_after_s() const { return takeover_after_s_; }

 private:
  double takeover_after_s_;
  std::uint64_t writers_followed_{0};
  dds::WriterGuid writer_{};   // meaningful iff writers_followed_ > 0
  std::uint64_t sequence_{0};  // of the followed writer's last accepted sample
  double last_accepted_s_{0.0};
};

// HandState from the FK workspace. `clamped[q]` says whether actuated joint q was clamped.
void to_hand_state(const model::Model& model, const kinematics::Workspace& ws,
                   const std::vector<bool>& clamped, msg::HandState& out);

}  // namespace vdr::kinematics_service
