#pragma once
// Wrench space of a grasp (beyond the paper): point contacts with Coulomb
// friction, cones linearised into pyramids, wrenches about the object's
// centre, force closure and the GraspIt!-style epsilon quality (Ferrari and
// Canny's L1 metric: the radius of the largest origin-centred ball inside the
// convex hull of the primitive wrenches). The hull comes from Qhull.

#include <Eigen/Core>

#include <string>
#include <vector>

namespace vdr::grasp {

// [force (N); torque about the reference point / torque length (N)].
using Wrench = Eigen::Matrix<double, 6, 1>;

struct FrictionContact {
  Eigen::Vector3d point_world{Eigen::Vector3d::Zero()};  // m
  // Unit normal, world frame, from the object into the link (the link pushes
  // along -normal_world).
  Eigen::Vector3d normal_world{Eigen::Vector3d::UnitZ()};
  double mu{0.0};  // >= 0
};

struct GraspQuality {
  // The origin lies strictly inside the hull of the primitive wrenches: the
  // contacts can resist any external wrench.
  bool force_closure{false};
  // Radius of the largest origin-centred ball inside the hull, in units of
  // wrench per unit of summed normal force (dimensionless); 0 when not force
  // closure.
  double epsilon{0.0};
  int wrench_rank{0};  // rank of the primitive wrenches; 6 is necessary
  // Facets Qhull reported (simplicial pieces of the faces when it built the
  // hull without merging); 0 when none was built.
  int facet_count{0};
  std::string note;  // why no hull was built, or empty
  // WrenchSpace with HullReuse only: the hull was not rebuilt this cycle.
  // Either the primitive wrenches equal those of the cycle that built it
  // (wrench_change 0: every field is what a rebuild would give), or they are
  // within wrench_change of them and that change provably leaves the verdict
  // (force_closure), the rank and the note as they were; epsilon and
  // facet_count are then the building cycle's, and the epsilon of this
  // cycle's wrenches lies within wrench_change of `epsilon`.
  bool reused{false};
  // max_i |w_i - w_i(building cycle)| (Euclidean, 6-D); 0 when rebuilt.
  double wrench_change{0.0};
};

// When WrenchSpace::evaluate() may report the hull of an earlier cycle
// instead of building a new one (docs/grasp.md, "Reusing the hull").
struct HullReuse {
  bool enabled{false};
  // Largest wrench_change for which an earlier hull is reported when the
  // wrenches are not identical; 0: only identical wrenches reuse it.
  double epsilon_tolerance{0.0};
};

// The `edges` primitive forces of a contact's linearised friction cone, each
// with unit normal component: -n + mu (cos phi_k t1 + sin phi_k t2),
// phi_k = 2 pi k / edges. t1 is `reference_world` projected on the tangent
// plane (any tangent if they are parallel), t2 = n x t1. Appends to `out`.
void cone_edge_forces(const Eigen::Vector3d& normal_world, double mu,
                      const Eigen::Vector3d& reference_world, int edges,
                      std::vector<Eigen::Vector3d>& out);

// Appends the primitive wrenches of every contact: for each edge force e of
// contact j, [e; (p_j - centre) x e / torque_length]. Contact j's wrenches are
// out[first + j * edges + k], k < edges.
void primitive_wrenches(const std::vector<FrictionContact>& contacts,
                        const Eigen::Vector3d& centre_world, const Eigen::Vector3d& reference_world,
                        double torque_length_m, int edges, std::vector<Wrench>& out);

// Force closure and epsilon of any set of 6-D wrenches. A set of rank < 6, or
// whose hull is flat, does not contain the origin in its interior.
GraspQuality hull_quality(const std::vector<Wrench>& wrenches);

// What hull_quality() saw on the way, for proving that a nearby set of
// wrenches has the same verdict (WrenchSpace's reuse).
struct HullSummary {
  // Largest and smallest singular values of the wrenches and of the wrenches
  // less their mean (0 where the check was not reached).
  double linear_sigma_max{0.0};
  double linear_sigma_min{0.0};
  double affine_sigma_max{0.0};
  double affine_sigma_min{0.0};
  bool hull_built{false};  // Qhull returned facets
  // Smallest depth of the origin below a facet hyperplane (< 0: outside one);
  // valid when hull_built.
  double min_depth{0.0};
};

// hull_quality() that also fills `summary`.
GraspQuality hull_quality(const std::vector<Wrench>& wrenches, HullSummary& summary);

// Reusable workspace: primitive_wrenches() then hull_quality(), or, with
// HullReuse enabled, the quality of the last hull built when the wrenches
// have not changed enough to matter (GraspQuality::reused).
class WrenchSpace {
 public:
  explicit WrenchSpace(int cone_edges = 8, HullReuse reuse = {});

  GraspQuality evaluate(const std::vector<FrictionContact>& contacts,
                        const Eigen::Vector3d& centre_world, const Eigen::Vector3d& reference_world,
                        double torque_length_m);

  // The primitive wrenches of the last evaluate().
  const std::vector<Wrench>& wrenches() const { return wrenches_; }
  int cone_edges() const { return cone_edges_; }
  const HullReuse& reuse() const { return reuse_; }
  // Hulls built since construction (evaluate() calls that ran hull_quality()).
  long hulls_built() const { return hulls_built_; }

 private:
  // Whether the hull built for cached_wrenches_ proves the verdict for
  // wrenches_, `change` apart.
  bool verdict_holds(double change) const;

  int cone_edges_;  // >= 3
  HullReuse reuse_;
  std::vector<Wrench> wrenches_;
  // The wrenches the last hull was built for, its quality and summary.
  bool cached_{false};
  std::vector<Wrench> cached_wrenches_;
  GraspQuality cached_quality_;
  HullSummary cached_summary_;
  long hulls_built_{0};
};

}  // namespace vdr::grasp
