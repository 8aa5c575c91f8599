// Follows the shell material of a running case and records the damage metrics of
// analysis/damage.hpp at every output time: a small observer for `undex run`
// (src/app/run_case.cpp constructs it, calls afterStep() each step and observe() at output times,
// and writes csvText() to output/<case>/damage.csv). Definitions: README.md, "Damage metrics".
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/damage.hpp"
#include "case/scene.hpp"
#include "sph/particles.hpp"

namespace undex::analysis {

// A time series of one metric, as written to damage.csv.
struct MetricSeries {
  std::string column;  // CSV header, unit in the name ("_over_R": length / charge radius)
  std::string label;   // for plots and reports, e.g. "K (hull)"
  std::vector<double> values;
};

class DamageTracker {
 public:
  // Picks the shell particles (bodies in scene.analysis.shell_bodies), the plate particles
  // (plate_bodies) and the particles within one dx of each deflection point from the initial
  // state `P`.
  DamageTracker(const Scene& scene, const Particles<2>& P);

  // False when the scene has no shell or plate body (free field): nothing to record.
  bool active() const { return !shells_.empty() || !plates_.empty(); }

  // Peak pressure of every shell particle (for the σ_A/σ_B partition): call after every step,
  // since the shock crosses a shell in microseconds, far less than an output interval.
  void afterStep(const Particles<2>& P);
  // The peak pressure of each tracked particle so far (MPI: each rank follows the particles it
  // holds; the driver combines them by maximum before observe()).
  std::vector<double>& peakPressures() { return p_peak_; }

  // Appends one row of metrics at time t.
  void observe(double t_s, const Particles<2>& P);

  const std::vector<double>& times() const { return t_s_; }
  const std::vector<MetricSeries>& series() const { return series_; }
  // "time_s,<column>,..." then one line per observe().
  std::string csvText() const;

  // What a checkpoint carries so that a resumed run writes the same damage.csv: the peak
  // pressures and every recorded row, as named series. restore() takes the state of a tracker
  // built from the same case; it throws std::invalid_argument on a missing or mis-sized series.
  std::map<std::string, std::vector<double>> state() const;
  void restore(const std::map<std::string, std::vector<double>>& state);

 private:
  struct Shell {
    std::string name;
    ShellFrame frame;
    std::vector<int> ids;  // particle ids (Particles::id) of this shell's particles
    // 2 when the contact point lies on a symmetry plane (half model: the lost length computed
    // is half the full model's), else 1. The opening needs no factor: it measures against the
    // mirror image.
    double mirror_factor = 1.0;
  };
  // A plate on the axis of an r–z scene (analysis::plateMetrics).
  struct Plate {
    std::string name;
    std::vector<int> ids;  // in id order
    double away = 1.0;     // +1: the plate lies on the +z side of the charge
  };
  struct Point {
    std::string name;
    Vec2 position;
    std::vector<int> ids;  // shell particles within one dx of the point at t = 0
  };
  void gather(const Particles<2>& P, const std::vector<int>& ids, ShellParticles& out);

  double dx_, charge_radius_, bond_, eps_threshold_, sigma_a_, sigma_b_;
  std::optional<double> mirror_x_;
  std::vector<MirrorPlane> planes_;  // the scene's symmetry planes
  std::vector<Shell> shells_;
  std::vector<Plate> plates_;
  std::vector<Point> points_;
  std::vector<int> slot_of_id_;  // id → index into p_peak_ (−1: not shell material)
  std::vector<double> p_peak_;
  std::size_t max_id_ = 0;        // 1 + the largest particle id
  std::vector<int> index_of_id_;  // scratch: id → current particle index
  std::vector<double> t_s_;
  std::vector<MetricSeries> series_;
};

}  // namespace undex::analysis
