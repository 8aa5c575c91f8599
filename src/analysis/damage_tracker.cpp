#include "analysis/damage_tracker.hpp"

#include "analysis/free_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <fmt/core.h>

namespace undex::analysis {

DamageTracker::DamageTracker(const Scene& scene, const Particles<2>& P)
    : dx_(scene.numerics.dx_m),
      charge_radius_(scene.charge_radius_m),
      bond_(scene.analysis.bond_distance_dx * scene.numerics.dx_m),
      eps_threshold_(scene.analysis.plastic_strain_threshold),
      sigma_a_(scene.analysis.sigma_a_pa),
      sigma_b_(scene.analysis.sigma_b_pa) {
  const Vec2 charge = lineChargeOf(scene).center_m;
  for (const SymmetryPlane& s : scene.numerics.symmetry) {
    if (s.axis == 0) mirror_x_ = s.offset_m;
    planes_.push_back({s.axis, s.offset_m});
  }
  std::size_t max_id = 0;
  for (std::size_t i = 0; i < P.n_real; ++i)
    max_id = std::max(max_id, static_cast<std::size_t>(P.id[i]) + 1);
  slot_of_id_.assign(max_id, -1);
  max_id_ = max_id;
  for (int b : scene.analysis.shell_bodies) {
    const Body& body = scene.bodies[static_cast<std::size_t>(b)];
    const Shape& sh = body.add[0];
    Shell s;
    s.name = body.name;
    s.frame = sh.kind == Shape::Kind::Annulus
                  ? ShellFrame::annulus(xy(sh.center_m), sh.inner_radius_m, sh.radius_m, charge)
                  : ShellFrame::plate(xy(sh.min_m), xy(sh.max_m), charge);
    for (const SymmetryPlane& pl : scene.numerics.symmetry)
      if (std::abs(s.frame.contact_point_m[pl.axis] - pl.offset_m) < dx_) s.mirror_factor = 2.0;
    std::vector<double> p_of_id(max_id, 0.0);
    for (std::size_t i = 0; i < P.n_real; ++i)
      if (P.body[i] == b)
        s.ids.push_back(P.id[i]), p_of_id[static_cast<std::size_t>(P.id[i])] = P.p[i];
    // In id order, not storage order (particles are re-sorted by cell): a tracker built from a
    // resumed state has the same slots and sums in the same order as the uninterrupted run's.
    std::sort(s.ids.begin(), s.ids.end());
    for (int id : s.ids) {
      slot_of_id_[static_cast<std::size_t>(id)] = static_cast<int>(p_peak_.size());
      p_peak_.push_back(p_of_id[static_cast<std::size_t>(id)]);
    }
    if (!s.ids.empty()) shells_.push_back(std::move(s));
  }
  // Plates on the axis (r–z): their particles in id order, as the shells'.
  for (int b : scene.analysis.plate_bodies) {
    const Shape& sh = scene.bodies[static_cast<std::size_t>(b)].add[0];
    Plate pl{scene.bodies[static_cast<std::size_t>(b)].name, {}, 1.0};
    pl.away = 0.5 * (sh.min_m.y() + sh.max_m.y()) >= charge.y() ? 1.0 : -1.0;
    for (std::size_t i = 0; i < P.n_real; ++i)
      if (P.body[i] == b) pl.ids.push_back(P.id[i]);
    std::sort(pl.ids.begin(), pl.ids.end());
    if (!pl.ids.empty()) plates_.push_back(std::move(pl));
  }
  for (const Plate& pl : plates_) {
    series_.push_back({"hole_radius_" + pl.name + "_over_R", "hole radius (" + pl.name + ")", {}});
    series_.push_back(
        {"axis_deflection_" + pl.name + "_over_R", "deflection on the axis (" + pl.name + ")", {}});
    series_.push_back(
        {"plastic_radius_" + pl.name + "_over_R", "plastic-zone radius (" + pl.name + ")", {}});
    series_.push_back({"failed_" + pl.name + "_fraction", "failed fraction (" + pl.name + ")", {}});
  }
  if (shells_.empty()) return;
  // Deflection points: every shell particle within one dx of the point at t = 0 (or its mirror
  // image within one dx); meanDisplacement falls back to the nearest.
  for (const auto& ap : scene.analysis.deflection_points) {
    Point pt{ap.name, ap.position_m, {}};
    double nearest = std::numeric_limits<double>::infinity();
    int nearest_id = -1;
    for (std::size_t i = 0; i < P.n_real; ++i) {
      if (slot_of_id_[static_cast<std::size_t>(P.id[i])] < 0) continue;
      double d = (P.x0[i] - ap.position_m).norm();
      if (mirror_x_)
        d = std::min(d, (Vec2(2 * *mirror_x_ - P.x0[i].x(), P.x0[i].y()) - ap.position_m).norm());
      if (d <= dx_) pt.ids.push_back(P.id[i]);
      if (d < nearest) nearest = d, nearest_id = P.id[i];
    }
    if (pt.ids.empty() && nearest_id >= 0) pt.ids.push_back(nearest_id);
    std::sort(pt.ids.begin(), pt.ids.end());
    points_.push_back(std::move(pt));
  }
  std::vector<MetricSeries> plate_series = std::move(series_);
  series_.clear();
  for (const Shell& s : shells_) {
    series_.push_back({"K_" + s.name + "_over_R", "K: opening (" + s.name + ")", {}});
    series_.push_back({"lost_" + s.name + "_over_R", "lost length (" + s.name + ")", {}});
    series_.push_back({"H_" + s.name + "_over_R", "H (" + s.name + ")", {}});
    series_.push_back({"H_sigmaA_" + s.name + "_over_R", "H_sigmaA (" + s.name + ")", {}});
    series_.push_back({"H_sigmaB_" + s.name + "_over_R", "H_sigmaB (" + s.name + ")", {}});
    series_.push_back({"failed_" + s.name + "_fraction", "failed fraction (" + s.name + ")", {}});
  }
  for (const Point& p : points_) series_.push_back({"N_" + p.name + "_over_R", "N_" + p.name, {}});
  // Plate columns after the shells' and the points'.
  for (MetricSeries& m : plate_series) series_.push_back(std::move(m));
}

std::map<std::string, std::vector<double>> DamageTracker::state() const {
  std::map<std::string, std::vector<double>> st;
  st["p_peak"] = p_peak_;
  st["t_s"] = t_s_;
  for (const MetricSeries& m : series_) st["col." + m.column] = m.values;
  return st;
}

void DamageTracker::restore(const std::map<std::string, std::vector<double>>& st) {
  auto need = [&](const std::string& key, std::size_t size) -> const std::vector<double>& {
    const auto it = st.find(key);
    if (it == st.end()) throw std::invalid_argument("damage state lacks '" + key + "'");
    if (size != std::size_t(-1) && it->second.size() != size)
      throw std::invalid_argument("damage state '" + key + "' has the wrong length");
    return it->second;
  };
  p_peak_ = need("p_peak", p_peak_.size());
  t_s_ = need("t_s", std::size_t(-1));
  for (MetricSeries& m : series_) m.values = need("col." + m.column, t_s_.size());
}

void DamageTracker::afterStep(const Particles<2>& P) {
  // Ids are unique, so every particle writes its own slot: no two threads touch one entry.
  const auto n = static_cast<long>(P.n_real);
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto id = static_cast<std::size_t>(P.id[k]);
    if (id >= slot_of_id_.size()) continue;
    const int s = slot_of_id_[id];
    if (s < 0) continue;
    double& peak = p_peak_[static_cast<std::size_t>(s)];
    peak = std::max(peak, P.p[k]);
  }
}

void DamageTracker::gather(const Particles<2>& P, const std::vector<int>& ids,
                           ShellParticles& out) {
  out = ShellParticles{};
  for (int id : ids) {
    const int i = index_of_id_[static_cast<std::size_t>(id)];
    if (i < 0) continue;  // not among the real particles (cannot happen: particles are kept)
    const auto k = static_cast<std::size_t>(i);
    out.x.push_back(P.x[k]);
    out.x0.push_back(P.x0[k]);
    out.failed.push_back(P.failed[k]);
    out.eps_p.push_back(P.eps_p[k]);
    const int slot = static_cast<std::size_t>(id) < slot_of_id_.size()
                         ? slot_of_id_[static_cast<std::size_t>(id)]
                         : -1;  // plate particles keep no peak pressure
    out.p_peak.push_back(slot >= 0 ? p_peak_[static_cast<std::size_t>(slot)] : 0.0);
  }
}

void DamageTracker::observe(double t_s, const Particles<2>& P) {
  if (!active()) return;
  afterStep(P);
  index_of_id_.assign(max_id_, -1);
  for (std::size_t i = 0; i < P.n_real; ++i)
    if (static_cast<std::size_t>(P.id[i]) < index_of_id_.size())
      index_of_id_[static_cast<std::size_t>(P.id[i])] = static_cast<int>(i);
  t_s_.push_back(t_s);
  std::size_t col = 0;
  ShellParticles sp;
  for (const Shell& s : shells_) {
    gather(P, s.ids, sp);
    const Crevasse c = crevasse(s.frame, sp, dx_, bond_, planes_);
    const Partition part = pressurePartition(s.frame, sp, dx_, sigma_a_, sigma_b_);
    long failed = 0;
    for (int f : sp.failed) failed += f != 0;
    series_[col++].values.push_back(opening(s.frame, sp, dx_, bond_, planes_).width_m /
                                    charge_radius_);
    series_[col++].values.push_back(s.mirror_factor * c.open_length_m / charge_radius_);
    series_[col++].values.push_back(plasticZoneRadius(s.frame, sp, dx_, eps_threshold_) /
                                    charge_radius_);
    series_[col++].values.push_back(part.r_a_m / charge_radius_);
    series_[col++].values.push_back(part.r_b_m / charge_radius_);
    series_[col++].values.push_back(sp.size() ? double(failed) / double(sp.size()) : 0.0);
  }
  for (const Point& p : points_) {
    gather(P, p.ids, sp);
    const Vec2 d = meanDisplacement(sp.x, sp.x0, p.position, dx_, mirror_x_);
    series_[col++].values.push_back(d.norm() / charge_radius_);
  }
  for (const Plate& pl : plates_) {
    gather(P, pl.ids, sp);
    const PlateMetrics m = plateMetrics(sp, dx_, bond_, eps_threshold_, pl.away);
    series_[col++].values.push_back(m.hole_radius_m / charge_radius_);
    series_[col++].values.push_back(m.deflection_m / charge_radius_);
    series_[col++].values.push_back(m.plastic_radius_m / charge_radius_);
    series_[col++].values.push_back(m.failed_fraction);
  }
}

std::string DamageTracker::csvText() const {
  std::ostringstream csv;
  csv << "time_s";
  for (const auto& s : series_) csv << ',' << s.column;
  csv << '\n';
  for (std::size_t k = 0; k < t_s_.size(); ++k) {
    csv << fmt::format("{:.9e}", t_s_[k]);
    for (const auto& s : series_) csv << fmt::format(",{:.9e}", s.values[k]);
    csv << '\n';
  }
  return csv.str();
}

}  // namespace undex::analysis
