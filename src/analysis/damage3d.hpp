// Damage metrics of a 3D run (README, "3D"): for every shell body of a 3D scene — a pipe (a
// hollow cylinder) or a plate (a box) of a material with strength — at every output time:
//   dish_<body>_m           the deepest inward displacement of its non-failed particles: towards
//                           the axis for a pipe, along the plate's normal away from the charge;
//   plastic_area_<body>_m2  the shell area that has yielded: Σ V/t (t the wall thickness) over
//                           particles with equivalent plastic strain above the threshold;
//   failed_area_<body>_m2   the same over failed particles (the material the tear takes out);
//   failed_around_<body>_m, failed_along_<body>_m
//                           the extent of the failed region in shell coordinates from the initial
//                           positions: around the pipe (arc at the mid-wall radius) or along the
//                           plate's first in-plane axis, and along the pipe's axis (the plate's
//                           second in-plane axis).
// Areas and extents are of the full model: the particles' mirror images across every symmetry
// plane are counted (an axis with two planes, a slab, is not unfolded). The 3D kin of
// analysis/damage_tracker.hpp, whose crevasse K and hinge H need a plane section.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "analysis/damage_tracker.hpp"  // MetricSeries
#include "case/scene.hpp"
#include "sph/particles.hpp"

namespace undex::analysis {

class DamageTracker3d {
 public:
  // Picks the shell bodies of `scene` (pipes and boxes of a material with strength) and their
  // particles from the initial state `P`.
  DamageTracker3d(const Scene& scene, const Particles<3>& P);

  bool active() const { return !shells_.empty(); }
  void afterStep(const Particles<3>&) {}  // (no per-step peaks in 3D: no σ_A/σ_B partition yet)
  void observe(double t_s, const Particles<3>& P);

  const std::vector<double>& times() const { return t_s_; }
  const std::vector<MetricSeries>& series() const { return series_; }
  std::string csvText() const;  // "time_s,<column>,..." then one line per observe()

  // The recorded rows as named series, for checkpoints (restore throws std::invalid_argument on
  // a missing or mis-sized series).
  std::map<std::string, std::vector<double>> state() const;
  void restore(const std::map<std::string, std::vector<double>>& state);

 private:
  struct Shell {
    int body = 0;
    std::string name;
    bool pipe = true;            // else a plate (box)
    int axis = 2;                // pipe: its axis; plate: its normal (the box's thinnest side)
    Vec3 centre = Vec3::Zero();  // pipe: a point on the axis
    double mid_radius_m = 0.0, thickness_m = 0.0;
    double away = 1.0;  // plate: +1 when the charge lies below it along the normal, else −1
    Vec3 charge = Vec3::Zero();
  };
  std::vector<Shell> shells_;
  std::vector<std::pair<int, double>> mirrors_;  // (axis, offset) of the unfolded planes
  double eps_threshold_ = 2e-3;
  std::vector<double> t_s_;
  std::vector<MetricSeries> series_;
};

}  // namespace undex::analysis
