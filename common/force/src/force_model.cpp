#include <vdr/force/force_model.hpp>

#include <vdr/force/deformation.hpp>
#include <vdr/force/friction.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

namespace vdr::force {
namespace {

// Tolerance on |v| = 1 and on R^T R = I of the inputs: loose enough for poses
// that went through float messages, tight enough to catch unnormalised data.
constexpr double kUnitTolerance = 1e-6;

std::string describe(std::size_t index, const ContactSample& sample) {
  return "contacts[" + std::to_string(index) + "] (" + sample.link + "/" + sample.object + ")";
}

[[noreturn]] void fail(std::size_t index, const ContactSample& sample, const std::string& field,
                       const std::string& problem) {
  throw SampleError(describe(index, sample) + ": " + field + " " + problem);
}

std::string format_number(double value) {
  std::ostringstream out;
  out.precision(15);
  out << value;
  return out.str();
}

void check_unit(const Eigen::Vector3d& v, std::size_t index, const ContactSample& sample,
                const char* field) {
  if (!v.allFinite()) fail(index, sample, field, "is not finite");
  const double norm = v.norm();
  if (std::abs(norm - 1.0) > kUnitTolerance) {
    fail(index, sample, field, "is not a unit vector (norm " + format_number(norm) + ")");
  }
}

void check_length(double value_m, std::size_t index, const ContactSample& sample,
                  const char* field) {
  if (!std::isfinite(value_m)) fail(index, sample, field, "is not finite");
  if (value_m < 0.0) fail(index, sample, field, "is negative (" + format_number(value_m) + " m)");
}

}  // namespace

ForceModel::ForceModel(Parameters parameters) : parameters_(std::move(parameters)) {
  validate_parameters(parameters_, "force parameters");
}

void ForceModel::reset() {
  contacts_.clear();
  cycle_ = 0;
  last_cycle_time_s_ = 0.0;
}

void ForceModel::validate_cycle(double time_s, const std::vector<ContactSample>& contacts) const {
  if (!std::isfinite(time_s)) throw SampleError("cycle time_s is not finite");
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const ContactSample& sample = contacts[i];
    if (sample.link.empty()) fail(i, sample, "link", "is empty");
    if (sample.object.empty()) fail(i, sample, "object", "is empty");
    if (!std::isfinite(sample.time_s)) fail(i, sample, "time_s", "is not finite");
    if (!sample.T_object_link.matrix().allFinite()) {
      fail(i, sample, "T_object_link", "is not finite");
    }
    const Eigen::Matrix3d R = sample.T_object_link.linear();
    const double orthonormality_error =
        (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (orthonormality_error > kUnitTolerance || R.determinant() < 0.0) {
      fail(i, sample, "T_object_link", "rotation is not a proper orthonormal matrix");
    }
    check_unit(sample.normal_object, i, sample, "normal_object");
    check_unit(sample.pushing_axis_link, i, sample, "pushing_axis_link");
    if (parameters_.mode == DeformationMode::kExact) {
      check_length(sample.exact_depth_m, i, sample, "exact_depth_m");
    } else {
      check_length(sample.object_surface_distance_m, i, sample, "object_surface_distance_m");
    }
    const double x_m = deformation_m(parameters_, sample);
    if (!std::isfinite(x_m) || x_m > parameters_.max_deformation_m) {
      throw DeformationError(describe(i, sample) + ": deformation " + format_number(x_m) +
                             " m exceeds max_deformation_m (" +
                             format_number(parameters_.max_deformation_m) + " m)");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (contacts[j].link == sample.link && contacts[j].object == sample.object) {
        throw SampleError(describe(i, sample) + ": same link and object as contacts[" +
                          std::to_string(j) + "]");
      }
    }
  }
}

ForceModel::ContactState* ForceModel::find(const ContactSample& sample) {
  for (ContactState& state : contacts_) {
    if (state.result.link == sample.link && state.result.object == sample.object) return &state;
  }
  return nullptr;
}

bool ForceModel::update(double time_s, const std::vector<ContactSample>& contacts,
                        std::vector<ContactForceResult>& out) {
  validate_cycle(time_s, contacts);
  if (cycle_ > 0 && !(time_s > last_cycle_time_s_)) {
    out.clear();
    return false;
  }
  // A new contact is an entry (the surface was just reached) only if a recent
  // cycle saw it absent; otherwise nothing is known about how it got there.
  const bool absence_observed = cycle_ > 0 && time_s - last_cycle_time_s_ <= parameters_.max_step_s;
  ++cycle_;
  last_cycle_time_s_ = time_s;

  out.resize(contacts.size());
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const ContactSample& sample = contacts[i];
    const double x_m = deformation_m(parameters_, sample);
    ContactState* state = find(sample);
    bool accepted = true;
    if (state == nullptr) {
      state = &contacts_.emplace_back();
      state->result.link = sample.link;
      state->result.object = sample.object;
      state->result.mu = friction_coefficient(parameters_, sample.link, sample.object);
      start(*state, sample, x_m,
            absence_observed ? SampleStatus::kEntry : SampleStatus::kColdStart);
    } else {
      accepted = advance(*state, sample, x_m);
    }
    state->last_cycle = cycle_;
    out[i] = state->result;
    // A rejected sample reports the previous result unchanged.
    if (!accepted) out[i].status = SampleStatus::kRejected;
  }
  contacts_.erase(std::remove_if(contacts_.begin(), contacts_.end(),
                                 [this](const ContactState& s) { return s.last_cycle != cycle_; }),
                  contacts_.end());
  return true;
}

void ForceModel::start(ContactState& state, const ContactSample& sample, double x_m,
                       SampleStatus status) {
  ContactForceResult& r = state.result;
  r.status = status;
  r.samples = 1;
  // Entry: x_0 = 0 one nominal step earlier (the surface was just reached), so
  // xdot_1 = x_1 / t: the mean speed if the surface was crossed a step ago, a
  // lower bound if later.
  r.xdot_mps = status == SampleStatus::kEntry ? x_m / parameters_.nominal_step_s : 0.0;
  r.xddot_mps2 = 0.0;
  state.x1_m = x_m;
  state.t1_s = sample.time_s;
  finish(state, sample, x_m);
}

bool ForceModel::advance(ContactState& state, const ContactSample& sample, double x_m) {
  const double h2_s = sample.time_s - state.t1_s;
  if (!(h2_s > 0.0)) return false;  // duplicate or out of order: keep the state
  if (h2_s > parameters_.max_step_s) {
    start(state, sample, x_m, SampleStatus::kColdStart);
    return true;
  }
  ContactForceResult& r = state.result;
  r.xdot_mps = (x_m - state.x1_m) / h2_s;  // eq. (5)
  if (r.samples >= 2) {
    // Second difference on non-uniform steps h1, h2; exact for a quadratic,
    // and (x_i - 2 x_{i-1} + x_{i-2}) / t^2 of eq. (6) when h1 = h2 = t.
    const double h1_s = state.t1_s - state.t2_s;
    const double previous_slope = (state.x1_m - state.x2_m) / h1_s;
    r.xddot_mps2 = 2.0 * (r.xdot_mps - previous_slope) / (h1_s + h2_s);
  } else {
    // Sample 2: only a first difference exists. Differencing against the
    // entry estimate xdot_1 (a lower bound) would invent an acceleration.
    r.xddot_mps2 = 0.0;
  }
  r.status = SampleStatus::kContinued;
  ++r.samples;
  state.x2_m = state.x1_m;
  state.t2_s = state.t1_s;
  state.x1_m = x_m;
  state.t1_s = sample.time_s;
  finish(state, sample, x_m);
  return true;
}

void ForceModel::finish(ContactState& state, const ContactSample& sample, double x_m) const {
  ContactForceResult& r = state.result;
  r.x_m = x_m;
  // Eq. (1); a contact can push but never pull.
  r.normal_force_n = std::max(0.0, parameters_.mass_kg * r.xddot_mps2 +
                                       parameters_.damping_n_s_per_m * r.xdot_mps +
                                       parameters_.stiffness_n_per_m * x_m);
  r.pushing_axis_object = sample.T_object_link.linear() * sample.pushing_axis_link;
  const FrictionAngle angle = friction_angle(r.pushing_axis_object, sample.normal_object,
                                             parameters_.max_friction_angle_rad);
  r.theta_rad = angle.theta_rad;
  r.total_force_n = r.normal_force_n / std::cos(angle.theta_rad);
  r.cone_satisfied = angle.within_cone(r.mu);
  r.force_object_n = r.total_force_n * r.pushing_axis_object;
}

}  // namespace vdr::force
