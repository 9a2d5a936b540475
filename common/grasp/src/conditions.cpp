#include <vdr/grasp/conditions.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace vdr::grasp {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Contacts closer than this to the central axis have no azimuth (m).
constexpr double kOnAxisM = 1e-9;

// Largest |m . r_j| over the radial vectors for the plane normal m.
double max_distance(const std::vector<Eigen::Vector2d>& radial, const Eigen::Vector2d& m) {
  double worst = 0.0;
  for (const Eigen::Vector2d& r : radial) worst = std::max(worst, std::abs(m.dot(r)));
  return worst;
}

// When epsilon gates it is a decision input: only identical wrenches may
// reuse a hull, so that every decision is the one a rebuilt hull gives. An
// invalid tolerance is left to validate_parameters() to report.
HullReuse hull_reuse(const Parameters& p) {
  HullReuse reuse;
  reuse.enabled = p.reuse_hull;
  const bool valid = std::isfinite(p.epsilon_tolerance) && p.epsilon_tolerance >= 0.0;
  reuse.epsilon_tolerance = p.gate_force_closure || !valid ? 0.0 : p.epsilon_tolerance;
  return reuse;
}

}  // namespace

ConditionEvaluator::ConditionEvaluator(const Parameters& parameters, ObjectModel model)
    : parameters_(parameters),
      model_(std::move(model)),
      external_force_world_n_(Eigen::Vector3d::Zero()),
      torque_length_m_(0.0),
      wrench_space_(parameters.cone_edges, hull_reuse(parameters)) {
  validate_parameters(parameters_, "parameters");
  validate_object_model(model_);
  external_force_world_n_ = parameters_.external_force_world_n.value_or(
      Eigen::Vector3d(0.0, 0.0, -model_.mass_kg * parameters_.gravity_mps2));
  torque_length_m_ = parameters_.torque_length_m > 0.0 ? parameters_.torque_length_m
                                                       : characteristic_length_m(model_);
}

const ConditionReport& ConditionEvaluator::evaluate(const std::vector<ContactInput>& contacts,
                                                    const Eigen::Isometry3d& T_world_object) {
  counted_.clear();
  for (const ContactInput& contact : contacts) {
    if (contact.object == model_.name && contact.normal_force_n > parameters_.min_contact_force_n) {
      counted_.push_back(&contact);
    }
  }
  const Eigen::Vector3d centre_world = T_world_object * model_.centre_object;
  const Eigen::Vector3d axis_world = (T_world_object.linear() * model_.axis_object).normalized();

  friction_contacts_.clear();
  for (const ContactInput* contact : counted_) {
    friction_contacts_.push_back({contact->point_world, contact->normal_world,
                                  contact->mu.value_or(parameters_.default_mu)});
  }

  // The quality first: the capacity LP of condition (b) uses the same
  // primitive wrenches.
  if (counted_.empty()) {
    report_.quality = GraspQuality{};
    report_.quality.note = "no contact";
  } else {
    report_.quality =
        wrench_space_.evaluate(friction_contacts_, centre_world, axis_world, torque_length_m_);
  }
  evaluate_plane(centre_world, axis_world);
  evaluate_balance();
  evaluate_friction();
  fill_gates();
  return report_;
}

void ConditionEvaluator::evaluate_plane(const Eigen::Vector3d& centre_world,
                                        const Eigen::Vector3d& axis_world) {
  PlaneCondition& plane = report_.plane;
  plane.contact_count = static_cast<int>(counted_.size());
  plane.count_margin = static_cast<double>(plane.contact_count - parameters_.min_contacts);

  // Radial vectors of the contacts in the plane perpendicular to the axis,
  // in the basis (u, v) of that plane.
  const Eigen::Vector3d u = axis_world.unitOrthogonal();
  const Eigen::Vector3d v = axis_world.cross(u);
  std::vector<Eigen::Vector2d>& radial = radial_scratch_;
  radial.clear();
  for (const ContactInput* contact : counted_) {
    const Eigen::Vector3d d = contact->point_world - centre_world;
    radial.emplace_back(d.dot(u), d.dot(v));
  }

  // Planes through the axis have normals m(phi) = (cos phi, sin phi) in (u, v);
  // a contact's distance is |m . r_j|. The largest distance, a maximum of
  // |sinusoids|, is smallest either where one contact lies in the plane or
  // where two contacts are equally far (m perpendicular to r_i -/+ r_j): the
  // exact minimax plane is among these candidates.
  Eigen::Vector2d best_m(1.0, 0.0);
  double best = radial.empty() ? 0.0 : std::numeric_limits<double>::infinity();
  const auto consider = [&](const Eigen::Vector2d& direction) {
    if (direction.norm() < kOnAxisM) return;
    const Eigen::Vector2d m = Eigen::Vector2d(-direction.y(), direction.x()).normalized();
    const double worst = max_distance(radial, m);
    if (worst < best) {
      best = worst;
      best_m = m;
    }
  };
  for (std::size_t i = 0; i < radial.size(); ++i) {
    consider(radial[i]);
    for (std::size_t j = i + 1; j < radial.size(); ++j) {
      consider(radial[i] - radial[j]);
      consider(radial[i] + radial[j]);
    }
  }
  if (!std::isfinite(best)) best = 0.0;  // every contact on the axis: any plane holds them
  plane.plane_normal_world = best_m.x() * u + best_m.y() * v;
  plane.max_distance_m = best;
  plane.plane_margin_m = parameters_.plane_tolerance_m - best;

  azimuths_scratch_.clear();
  for (const Eigen::Vector2d& r : radial) {
    if (r.norm() > kOnAxisM) azimuths_scratch_.push_back(std::atan2(r.y(), r.x()));
  }
  double spread = 0.0;
  if (azimuths_scratch_.size() >= 2) {
    std::sort(azimuths_scratch_.begin(), azimuths_scratch_.end());
    double largest_gap = azimuths_scratch_.front() + 2.0 * kPi - azimuths_scratch_.back();
    for (std::size_t i = 1; i < azimuths_scratch_.size(); ++i) {
      largest_gap = std::max(largest_gap, azimuths_scratch_[i] - azimuths_scratch_[i - 1]);
    }
    spread = 2.0 * kPi - largest_gap;
  }
  plane.spread_rad = spread;
  plane.spread_margin_rad = spread - parameters_.min_spread_rad;
  plane.satisfied =
      plane.count_margin >= 0.0 && plane.plane_margin_m >= 0.0 && plane.spread_margin_rad >= 0.0;
}

void ConditionEvaluator::evaluate_balance() {
  BalanceCondition& balance = report_.balance;
  balance.gate = parameters_.balance_gate;
  balance.external_force_world_n = external_force_world_n_;
  const double load_n = external_force_world_n_.norm();

  double sum = 0.0;
  for (const ContactInput* contact : counted_) sum += contact->total_force_n;
  balance.sum_total_force_n = sum;
  balance.literal_margin_n = parameters_.literal_tolerance_n - std::abs(sum - load_n);
  balance.literal_satisfied = !counted_.empty() && balance.literal_margin_n >= 0.0;

  // Capacity: maximise alpha such that sum_i lambda_i w_i + alpha W_0 = 0,
  // lambda >= 0, and for every contact the sum of its edge weights (its normal
  // component, edges having unit normal component) is at most f_cj. W_0 is F_0
  // acting at the centre (no torque about it).
  const auto n_contacts = static_cast<Eigen::Index>(counted_.size());
  const Eigen::Index edges = parameters_.cone_edges;
  double capacity_n = 0.0;
  if (n_contacts > 0) {
    const std::vector<Wrench>& wrenches = wrench_space_.wrenches();
    const Eigen::Index n_lambda = n_contacts * edges;
    const Eigen::Index n_vars = n_lambda + 1;
    lp_c_.setZero(n_vars);
    lp_c_(n_lambda) = 1.0;
    lp_A_eq_.setZero(6, n_vars);
    for (Eigen::Index i = 0; i < n_lambda; ++i) {
      lp_A_eq_.col(i) = wrenches[static_cast<std::size_t>(i)];
    }
    lp_A_eq_.col(n_lambda).head<3>() = external_force_world_n_;
    lp_b_eq_.setZero(6);
    lp_A_ub_.setZero(n_contacts, n_vars);
    lp_b_ub_.resize(n_contacts);
    for (Eigen::Index j = 0; j < n_contacts; ++j) {
      lp_A_ub_.row(j).segment(j * edges, edges).setOnes();
      lp_b_ub_(j) = counted_[static_cast<std::size_t>(j)]->normal_force_n;
    }
    const LpResult result = lp_.solve(lp_c_, lp_A_ub_, lp_b_ub_, lp_A_eq_, lp_b_eq_);
    if (result.status != LpStatus::kOptimal) {
      // Bounded and feasible (lambda = 0, alpha = 0) by construction.
      throw std::runtime_error(std::string{"condition (b): capacity LP ended "} +
                               std::string{to_string(result.status)});
    }
    capacity_n = result.objective * load_n;
  }
  balance.capacity_n = capacity_n;
  balance.capacity_margin_n = capacity_n - parameters_.capacity_safety_factor * load_n;
  balance.capacity_satisfied = !counted_.empty() && balance.capacity_margin_n >= 0.0;
  balance.satisfied = balance.gate == BalanceGate::kLiteral ? balance.literal_satisfied
                                                            : balance.capacity_satisfied;
}

void ConditionEvaluator::evaluate_friction() {
  FrictionCondition& friction = report_.friction;
  friction.worst_link.clear();
  friction.reported_violations = 0;
  double margin = std::numeric_limits<double>::infinity();
  for (const ContactInput* contact : counted_) {
    const double mu = contact->mu.value_or(parameters_.default_mu);
    const double m = mu - std::tan(contact->theta_rad);
    if (m < margin) {
      margin = m;
      friction.worst_link = contact->link;
    }
    if (!contact->cone_satisfied) ++friction.reported_violations;
  }
  friction.margin = counted_.empty() ? 0.0 : margin;
  friction.satisfied = !counted_.empty() && friction.margin >= 0.0;
}

void ConditionEvaluator::fill_gates() {
  const Parameters& p = parameters_;
  const PlaneCondition& plane = report_.plane;
  const BalanceCondition& balance = report_.balance;
  std::size_t k = 0;
  report_.gates[k++] = {"(a) contact count", plane.count_margin, "contacts", 0.0};
  report_.gates[k++] = {"(a) plane distance", plane.plane_margin_m, "m", p.hysteresis_plane_m};
  report_.gates[k++] = {"(a) angular spread", plane.spread_margin_rad, "rad",
                        p.hysteresis_spread_rad};
  if (balance.gate == BalanceGate::kLiteral) {
    report_.gates[k++] = {"(b) balance, literal", balance.literal_margin_n, "N",
                          p.hysteresis_balance_n};
  } else {
    report_.gates[k++] = {"(b) balance, capacity", balance.capacity_margin_n, "N",
                          p.hysteresis_balance_n};
  }
  // With no contact the friction margin is 0 by definition; the count gate
  // already fails.
  report_.gates[k++] = {"(c) friction cone", report_.friction.margin, "", p.hysteresis_friction};
  if (p.gate_force_closure) {
    const double margin =
        report_.quality.force_closure ? report_.quality.epsilon - p.min_epsilon : -1.0;
    report_.gates[k++] = {"force closure epsilon", margin, "", p.hysteresis_epsilon};
  }
  report_.gate_count = k;
  bool all = plane.satisfied && balance.satisfied && report_.friction.satisfied;
  if (p.gate_force_closure) {
    all = all && report_.quality.force_closure && report_.quality.epsilon >= p.min_epsilon;
  }
  report_.all_satisfied = all;
}

}  // namespace vdr::grasp
