#include "analysis/damage3d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace undex::analysis {

namespace {
constexpr int kColumns = 5;  // per shell: dish, plastic area, failed area, around, along
}

DamageTracker3d::DamageTracker3d(const Scene& scene, const Particles<3>& /*P*/)
    : eps_threshold_(scene.analysis.plastic_strain_threshold) {
  // Mirror planes to unfold: one per axis (two on an axis bound a slab, which is not unfolded).
  for (const SymmetryPlane& pl : scene.numerics.symmetry) {
    const auto same = std::count_if(scene.numerics.symmetry.begin(), scene.numerics.symmetry.end(),
                                    [&](const SymmetryPlane& q) { return q.axis == pl.axis; });
    if (same == 1) mirrors_.emplace_back(pl.axis, pl.offset_m);
  }
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const Body& body = scene.bodies[b];
    if (!scene.materials[static_cast<std::size_t>(body.material)].hasStrength()) continue;
    const Shape& s = body.add[0];
    Shell sh;
    sh.body = static_cast<int>(b);
    sh.name = body.name;
    sh.charge = scene.detonation.point_m;
    if (s.kind == Shape::Kind::Cylinder && s.inner_radius_m > 0.0) {
      sh.pipe = true;
      sh.axis = s.axis;
      sh.centre = s.center_m;
      sh.mid_radius_m = 0.5 * (s.radius_m + s.inner_radius_m);
      sh.thickness_m = s.radius_m - s.inner_radius_m;
    } else if (s.kind == Shape::Kind::Box) {
      sh.pipe = false;
      const Vec3 ext = s.max_m - s.min_m;
      ext.minCoeff(&sh.axis);
      sh.thickness_m = ext[sh.axis];
      const double mid = 0.5 * (s.min_m[sh.axis] + s.max_m[sh.axis]);
      sh.away = sh.charge[sh.axis] <= mid ? 1.0 : -1.0;
    } else {
      continue;  // a solid cylinder or sphere is a projectile or a bar, not a shell
    }
    shells_.push_back(sh);
    const std::string n = sh.name;
    series_.push_back({"dish_" + n + "_m", "dish depth (" + n + ")", {}});
    series_.push_back({"plastic_area_" + n + "_m2", "plastic area (" + n + ")", {}});
    series_.push_back({"failed_area_" + n + "_m2", "failed area (" + n + ")", {}});
    series_.push_back({"failed_around_" + n + "_m", "failed extent around (" + n + ")", {}});
    series_.push_back({"failed_along_" + n + "_m", "failed extent along (" + n + ")", {}});
  }
}

void DamageTracker3d::observe(double t_s, const Particles<3>& P) {
  if (!active()) return;
  t_s_.push_back(t_s);
  const double images = std::pow(2.0, static_cast<double>(mirrors_.size()));
  for (std::size_t k = 0; k < shells_.size(); ++k) {
    const Shell& sh = shells_[k];
    // In-plane axes: a pipe's (around, along) from the charge's side; a plate's two in-plane axes.
    const int u = (sh.axis + 1) % 3, w = (sh.axis + 2) % 3;
    double dish = 0.0, plastic = 0.0, failed = 0.0;
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    // The charge's angle about a pipe's axis: arcs are measured from it, so a tear under the
    // charge does not straddle the ±π cut.
    const double charge_angle =
        sh.pipe ? std::atan2(sh.charge[w] - sh.centre[w], sh.charge[u] - sh.centre[u]) : 0.0;
    for (std::size_t i = 0; i < P.n_real; ++i) {
      if (P.body[i] != sh.body) continue;
      const double area = P.m[i] / P.rho[i] / sh.thickness_m;
      // Shell coordinates of the initial position: (around, along).
      auto coordinates = [&](const Vec3& x0, double out[2]) {
        if (sh.pipe) {
          const double a = std::atan2(x0[w] - sh.centre[w], x0[u] - sh.centre[u]) - charge_angle;
          out[0] = sh.mid_radius_m * std::remainder(a, 2.0 * std::numbers::pi);
          out[1] = x0[sh.axis];
        } else {
          out[0] = x0[u], out[1] = x0[w];
        }
      };
      if (P.failed[i]) {
        failed += area;
        // The failed region's extent, with its mirror images.
        const std::size_t copies = std::size_t{1} << mirrors_.size();
        for (std::size_t mask = 0; mask < copies; ++mask) {
          Vec3 q = P.x0[i];
          for (std::size_t m = 0; m < mirrors_.size(); ++m)
            if (mask & (std::size_t{1} << m))
              q[mirrors_[m].first] = 2 * mirrors_[m].second - q[mirrors_[m].first];
          double c[2];
          coordinates(q, c);
          for (int d = 0; d < 2; ++d) lo[d] = std::min(lo[d], c[d]), hi[d] = std::max(hi[d], c[d]);
        }
        continue;
      }
      if (P.eps_p[i] > eps_threshold_) plastic += area;
      double inward = 0.0;
      if (sh.pipe) {
        Vec3 r0 = P.x0[i] - sh.centre, r = P.x[i] - sh.centre;
        r0[sh.axis] = 0.0, r[sh.axis] = 0.0;
        inward = r0.norm() - r.norm();
      } else {
        inward = sh.away * (P.x[i][sh.axis] - P.x0[i][sh.axis]);
      }
      dish = std::max(dish, inward);
    }
    const double around = hi[0] >= lo[0] ? hi[0] - lo[0] : 0.0;
    const double along = hi[1] >= lo[1] ? hi[1] - lo[1] : 0.0;
    series_[kColumns * k + 0].values.push_back(dish);
    series_[kColumns * k + 1].values.push_back(plastic * images);
    series_[kColumns * k + 2].values.push_back(failed * images);
    series_[kColumns * k + 3].values.push_back(around);
    series_[kColumns * k + 4].values.push_back(along);
  }
}

std::string DamageTracker3d::csvText() const {
  std::string out = "time_s";
  for (const MetricSeries& s : series_) out += "," + s.column;
  out += "\n";
  for (std::size_t r = 0; r < t_s_.size(); ++r) {
    out += fmt::format("{:.9e}", t_s_[r]);
    for (const MetricSeries& s : series_) out += fmt::format(",{:.9e}", s.values[r]);
    out += "\n";
  }
  return out;
}

std::map<std::string, std::vector<double>> DamageTracker3d::state() const {
  std::map<std::string, std::vector<double>> st;
  st["time_s"] = t_s_;
  for (const MetricSeries& s : series_) st[s.column] = s.values;
  return st;
}

void DamageTracker3d::restore(const std::map<std::string, std::vector<double>>& st) {
  if (!active()) return;
  const auto t = st.find("time_s");
  if (t == st.end()) throw std::invalid_argument("missing series time_s");
  t_s_ = t->second;
  for (MetricSeries& s : series_) {
    const auto it = st.find(s.column);
    if (it == st.end() || it->second.size() != t_s_.size())
      throw std::invalid_argument("missing or mis-sized series " + s.column);
    s.values = it->second;
  }
}

}  // namespace undex::analysis
