#include <vdr/grasp/wrench_space.hpp>

#include <vdr/core/memory_stream.hpp>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <libqhull_r/libqhull_r.h>

namespace vdr::grasp {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kDim = 6;

}  // namespace

void cone_edge_forces(const Eigen::Vector3d& normal_world, double mu,
                      const Eigen::Vector3d& reference_world, int edges,
                      std::vector<Eigen::Vector3d>& out) {
  if (edges < 3) throw std::invalid_argument("cone_edge_forces: edges must be >= 3");
  const Eigen::Vector3d n = normal_world.normalized();
  Eigen::Vector3d t1 = reference_world - reference_world.dot(n) * n;
  if (t1.norm() < 1e-9) t1 = n.unitOrthogonal();
  t1.normalize();
  const Eigen::Vector3d t2 = n.cross(t1);
  for (int k = 0; k < edges; ++k) {
    const double phi = 2.0 * kPi * static_cast<double>(k) / static_cast<double>(edges);
    out.push_back(-n + mu * (std::cos(phi) * t1 + std::sin(phi) * t2));
  }
}

void primitive_wrenches(const std::vector<FrictionContact>& contacts,
                        const Eigen::Vector3d& centre_world, const Eigen::Vector3d& reference_world,
                        double torque_length_m, int edges, std::vector<Wrench>& out) {
  if (!(torque_length_m > 0.0) || !std::isfinite(torque_length_m)) {
    throw std::invalid_argument("primitive_wrenches: torque_length_m must be a finite number > 0");
  }
  std::vector<Eigen::Vector3d> forces;
  forces.reserve(static_cast<std::size_t>(edges));
  for (const FrictionContact& contact : contacts) {
    forces.clear();
    cone_edge_forces(contact.normal_world, contact.mu, reference_world, edges, forces);
    const Eigen::Vector3d arm = contact.point_world - centre_world;
    for (const Eigen::Vector3d& force : forces) {
      Wrench w;
      w.head<3>() = force;
      w.tail<3>() = arm.cross(force) / torque_length_m;
      out.push_back(w);
    }
  }
}

GraspQuality hull_quality(const std::vector<Wrench>& wrenches) {
  HullSummary ignored;
  return hull_quality(wrenches, ignored);
}

GraspQuality hull_quality(const std::vector<Wrench>& wrenches, HullSummary& summary) {
  summary = HullSummary{};
  GraspQuality quality;
  const auto count = static_cast<Eigen::Index>(wrenches.size());
  if (count == 0) {
    quality.note = "no wrenches";
    return quality;
  }
  Eigen::Matrix<double, kDim, Eigen::Dynamic> W(kDim, count);
  for (Eigen::Index i = 0; i < count; ++i) W.col(i) = wrenches[static_cast<std::size_t>(i)];
  if (!W.allFinite()) throw std::invalid_argument("hull_quality: non-finite wrench");

  // Linear rank (the wrenches must span R^6) and affine rank (their hull must
  // not be flat), from singular values relative to the largest.
  const auto rank_of = [](const Eigen::Matrix<double, kDim, Eigen::Dynamic>& M, double& sigma_max,
                          double& sigma_min) {
    const Eigen::JacobiSVD<Eigen::Matrix<double, kDim, Eigen::Dynamic>> svd(M);
    const auto& sigma = svd.singularValues();
    int rank = 0;
    for (Eigen::Index i = 0; i < sigma.size(); ++i) {
      if (sigma(i) > 1e-9 * sigma(0)) ++rank;
    }
    sigma_max = sigma(0);
    sigma_min = sigma(sigma.size() - 1);
    return rank;
  };
  quality.wrench_rank = rank_of(W, summary.linear_sigma_max, summary.linear_sigma_min);
  if (quality.wrench_rank < kDim) {
    quality.note =
        "the wrenches span only " + std::to_string(quality.wrench_rank) + " of 6 dimensions";
    return quality;
  }
  if (count <= kDim) {
    quality.note = "fewer than 7 wrenches cannot enclose the origin in 6 dimensions";
    return quality;
  }
  const Eigen::Matrix<double, kDim, 1> mean = W.rowwise().mean();
  const int affine_rank =
      rank_of(W.colwise() - mean, summary.affine_sigma_max, summary.affine_sigma_min);
  if (affine_rank < kDim) {
    quality.note =
        "the wrench hull is flat (affine dimension " + std::to_string(affine_rank) + " of 6)";
    return quality;
  }

  std::vector<coordT> points(static_cast<std::size_t>(kDim * count));
  for (Eigen::Index i = 0; i < count; ++i) {
    for (int d = 0; d < kDim; ++d) points[static_cast<std::size_t>(i * kDim + d)] = W(d, i);
  }
  core::MemoryStream errors;
  if (errors.file() == nullptr)
    throw std::runtime_error("hull_quality: cannot open a memory stream");
  // First without pre-merging (Q0: several times faster; Qhull stops with a
  // precision error rather than return a wrong hull), then, if that fails,
  // with Qhull's default merging (Qx in 6-D), which handles the coplanar
  // points that linearised cones produce. Either way every facet hyperplane
  // supports the hull.
  int exit_code = qh_ERRnone;
  bool hull_ok = false;
  double min_depth = 0.0;  // depth of the origin below the nearest facet
  for (const char* options : {"qhull Q0", "qhull"}) {
    char command[16];
    std::snprintf(command, sizeof command, "%s", options);
    qhT qh_storage;
    qhT* qh = &qh_storage;
    qh_zero(qh, errors.file());
    exit_code = qh_new_qhull(qh, kDim, static_cast<int>(count), points.data(), False, command,
                             nullptr, errors.file());
    quality.facet_count = 0;
    if (exit_code == qh_ERRnone) {
      for (facetT* facet = qh->facet_list; facet != nullptr && facet->next != nullptr;
           facet = facet->next) {
        // Facet hyperplanes are normal . x + offset = 0 with outward unit
        // normals: the signed distance of the origin is `offset` (< 0 inside).
        const double depth = -facet->offset;
        if (quality.facet_count == 0 || depth < min_depth) min_depth = depth;
        ++quality.facet_count;
      }
    }
    qh_freeqhull(qh, !qh_ALL);
    int current_long = 0;
    int total_long = 0;
    qh_memfreeshort(qh, &current_long, &total_long);
    hull_ok = exit_code == qh_ERRnone && quality.facet_count > 0;
    if (hull_ok || exit_code == qh_ERRmem || exit_code == qh_ERRqhull) break;
  }

  if (!hull_ok) {
    if (exit_code == qh_ERRmem || exit_code == qh_ERRqhull) {
      throw std::runtime_error("hull_quality: Qhull failed (code " + std::to_string(exit_code) +
                               "): " + errors.first_line());
    }
    // Input that Qhull finds flat (qh_ERRinput, qh_ERRsingular) or too
    // degenerate for its precision: no ball around the origin fits inside.
    quality.facet_count = 0;
    quality.note = "no full-dimensional hull: " + errors.first_line();
    return quality;
  }
  summary.hull_built = true;
  summary.min_depth = min_depth;
  // The origin must be inside by more than round-off of the wrench scale.
  const double scale = W.cwiseAbs().maxCoeff();
  quality.force_closure = min_depth > 1e-12 * std::max(1.0, scale);
  quality.epsilon = quality.force_closure ? min_depth : 0.0;
  if (!quality.force_closure) quality.note = "the origin is not inside the wrench hull";
  return quality;
}

WrenchSpace::WrenchSpace(int cone_edges, HullReuse reuse) : cone_edges_(cone_edges), reuse_(reuse) {
  if (cone_edges < 3) throw std::invalid_argument("WrenchSpace: cone_edges must be >= 3");
  if (!(reuse.epsilon_tolerance >= 0.0) || !std::isfinite(reuse.epsilon_tolerance)) {
    throw std::invalid_argument("WrenchSpace: epsilon_tolerance must be a finite number >= 0");
  }
}

// With E the change of the wrench matrix (|E|_2 <= |E|_F <= sqrt(N) change)
// and h the support function of the hull (|h'(u) - h(u)| <= change for unit
// u, so the inradius and the origin's depth below any facet move by at most
// `change`), the rebuilt hull would give the same verdict when:
// - the singular values cannot cross hull_quality()'s rank threshold (Weyl:
//   each moves by at most |E|_2; centring does not increase |E|_2);
// - force closure: epsilon - change is above the closure threshold;
// - not force closure: the origin stays outside a facet's half-space.
// kSlack absorbs the round-off of Qhull's facet planes and of the SVD (both
// orders of magnitude below it at the wrench scale of 1).
bool WrenchSpace::verdict_holds(double change) const {
  constexpr double kSlack = 1e-9;
  const HullSummary& s = cached_summary_;
  if (!s.hull_built) return false;  // degenerate or failed cases: identical wrenches only
  const double spread = std::sqrt(static_cast<double>(wrenches_.size())) * change;
  const auto rank_kept = [&](double sigma_max, double sigma_min) {
    return sigma_min - spread - kSlack * sigma_max > 1e-9 * (sigma_max + spread);
  };
  if (!rank_kept(s.linear_sigma_max, s.linear_sigma_min) ||
      !rank_kept(s.affine_sigma_max, s.affine_sigma_min)) {
    return false;
  }
  if (cached_quality_.force_closure) {
    double scale = 0.0;
    for (const Wrench& w : wrenches_) scale = std::max(scale, w.cwiseAbs().maxCoeff());
    return cached_quality_.epsilon - change - kSlack > 1e-12 * std::max(1.0, scale);
  }
  return s.min_depth + change < -kSlack;
}

GraspQuality WrenchSpace::evaluate(const std::vector<FrictionContact>& contacts,
                                   const Eigen::Vector3d& centre_world,
                                   const Eigen::Vector3d& reference_world, double torque_length_m) {
  wrenches_.clear();
  primitive_wrenches(contacts, centre_world, reference_world, torque_length_m, cone_edges_,
                     wrenches_);
  if (reuse_.enabled && cached_ && wrenches_.size() == cached_wrenches_.size()) {
    double change = 0.0;
    for (std::size_t i = 0; i < wrenches_.size(); ++i) {
      change = std::max(change, (wrenches_[i] - cached_wrenches_[i]).norm());
    }
    if (!std::isfinite(change)) throw std::invalid_argument("hull_quality: non-finite wrench");
    // Identical wrenches give Qhull identical input: its result, exactly.
    if (change == 0.0 || (change <= reuse_.epsilon_tolerance && verdict_holds(change))) {
      GraspQuality quality = cached_quality_;
      quality.reused = true;
      quality.wrench_change = change;
      return quality;
    }
  }
  GraspQuality quality = hull_quality(wrenches_, cached_summary_);
  ++hulls_built_;
  if (reuse_.enabled) {
    cached_ = true;
    cached_wrenches_ = wrenches_;
    cached_quality_ = quality;
  }
  return quality;
}

}  // namespace vdr::grasp
