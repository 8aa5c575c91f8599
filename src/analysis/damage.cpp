#include "analysis/damage.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <unordered_map>

namespace undex::analysis {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Union–find with path halving.
int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Bin index of every particle and the index range.
struct Bins {
  std::vector<long> of;  // per particle
  long lo = 0, hi = -1;  // inclusive
  std::size_t count() const { return hi >= lo ? static_cast<std::size_t>(hi - lo + 1) : 0; }
};

Bins binParticles(const ShellFrame& frame, const std::vector<Vec2>& x0, double width) {
  Bins b;
  b.of.resize(x0.size());
  for (std::size_t i = 0; i < x0.size(); ++i) {
    b.of[i] = static_cast<long>(std::floor(frame.along(x0[i]) / width));
    if (i == 0) b.lo = b.hi = b.of[i];
    b.lo = std::min(b.lo, b.of[i]);
    b.hi = std::max(b.hi, b.of[i]);
  }
  return b;
}

}  // namespace

ShellFrame ShellFrame::annulus(const Vec2& center, double r_inner, double r_outer,
                               const Vec2& charge_center) {
  ShellFrame f;
  f.kind = Kind::Annulus;
  f.center_m = center;
  f.r_inner_m = r_inner;
  f.r_outer_m = r_outer;
  const Vec2 d = charge_center - center;
  f.contact_angle_rad = d.norm() > 0.0 ? std::atan2(d.y(), d.x()) : -0.5 * kPi;
  // The charge outside touches the outer surface; a charge inside, the inner one.
  const double r_contact = d.norm() >= r_outer ? r_outer : r_inner;
  f.contact_point_m =
      center + r_contact * Vec2(std::cos(f.contact_angle_rad), std::sin(f.contact_angle_rad));
  return f;
}

ShellFrame ShellFrame::plate(const Vec2& min, const Vec2& max, const Vec2& charge_center) {
  ShellFrame f;
  f.kind = Kind::Plate;
  const Vec2 size = max - min;
  f.along_axis = size.x() >= size.y() ? 0 : 1;
  const int a = f.along_axis, n = 1 - a;
  f.contact_coord_m = std::clamp(charge_center[a], min[a], max[a]);
  // The contact point lies on the face nearer the charge.
  f.contact_point_m[a] = f.contact_coord_m;
  f.contact_point_m[n] =
      std::abs(charge_center[n] - min[n]) <= std::abs(charge_center[n] - max[n]) ? min[n] : max[n];
  return f;
}

double ShellFrame::along(const Vec2& x0) const {
  if (kind == Kind::Plate) return x0[along_axis] - contact_coord_m;
  const Vec2 d = x0 - center_m;
  double phi = std::atan2(d.y(), d.x()) - contact_angle_rad;
  while (phi > kPi) phi -= 2 * kPi;
  while (phi <= -kPi) phi += 2 * kPi;
  return 0.5 * (r_inner_m + r_outer_m) * phi;
}

double ShellFrame::binWidth(double dx) const {
  if (kind == Kind::Plate || r_inner_m <= 0.0) return dx;
  return 1.02 * dx * 0.5 * (r_inner_m + r_outer_m) / r_inner_m;
}

namespace {

// Root (union–find representative) of every particle's component of bonded non-failed particles
// (current distance below `bond`); failed particles are their own roots.
std::vector<int> bondedComponents(const ShellParticles& shell, double bond) {
  const std::size_t n = shell.size();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  // Cell hash of side `bond`: bonded pairs lie in the same or adjacent cells.
  auto key = [](long long ix, long long iy) {
    return (static_cast<unsigned long long>(ix) << 32) ^
           static_cast<unsigned long long>(static_cast<std::uint32_t>(iy));
  };
  std::unordered_map<unsigned long long, std::vector<int>> cells;
  std::vector<std::pair<long long, long long>> cell_of(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (shell.failed[i]) continue;
    const long long ix = static_cast<long long>(std::floor(shell.x[i].x() / bond));
    const long long iy = static_cast<long long>(std::floor(shell.x[i].y() / bond));
    cell_of[i] = {ix, iy};
    cells[key(ix, iy)].push_back(static_cast<int>(i));
  }
  const double bond2 = bond * bond;
  for (std::size_t i = 0; i < n; ++i) {
    if (shell.failed[i]) continue;
    const auto [ix, iy] = cell_of[i];
    for (long long dy = -1; dy <= 1; ++dy)
      for (long long dxc = -1; dxc <= 1; ++dxc) {
        const auto it = cells.find(key(ix + dxc, iy + dy));
        if (it == cells.end()) continue;
        for (int j : it->second) {
          if (j <= static_cast<int>(i)) continue;
          if ((shell.x[static_cast<std::size_t>(j)] - shell.x[i]).squaredNorm() >= bond2) continue;
          const int a = findRoot(parent, static_cast<int>(i)), b = findRoot(parent, j);
          if (a != b) parent[std::max(a, b)] = std::min(a, b);
        }
      }
  }
  for (std::size_t i = 0; i < n; ++i) parent[i] = findRoot(parent, static_cast<int>(i));
  return parent;
}

}  // namespace

namespace {

// The bonded components that hold an anchored non-failed particle, or, where there is none, the
// largest component: per particle, whether it is in one of them (failed particles never are).
std::vector<char> componentsHolding(const ShellParticles& shell, double bond,
                                    const std::vector<char>& anchored) {
  const std::size_t n = shell.size();
  const std::vector<int> parent = bondedComponents(shell, bond);
  std::vector<int> size(n, 0);
  int best = -1;
  for (std::size_t i = 0; i < n; ++i) {
    if (shell.failed[i]) continue;
    const int r = parent[i];
    if (++size[static_cast<std::size_t>(r)] > (best < 0 ? 0 : size[static_cast<std::size_t>(best)]))
      best = r;
  }
  std::vector<char> keep(n, 0);  // per root
  bool any_anchored = false;
  for (std::size_t i = 0; i < anchored.size(); ++i)
    if (anchored[i] && !shell.failed[i])
      keep[static_cast<std::size_t>(parent[i])] = 1, any_anchored = true;
  if (!any_anchored && best >= 0) keep[static_cast<std::size_t>(best)] = 1;
  std::vector<char> main(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    main[i] = !shell.failed[i] && keep[static_cast<std::size_t>(parent[i])];
  return main;
}

}  // namespace

std::vector<char> intactMainBody(const ShellParticles& shell, double bond) {
  return componentsHolding(shell, bond, {});
}

std::vector<char> heldHull(const ShellFrame& frame, const ShellParticles& shell, double dx,
                           double bond, const std::vector<MirrorPlane>& planes) {
  std::vector<char> anchored;
  if (frame.kind == ShellFrame::Kind::Plate && shell.size() > 0) {
    const double w = frame.binWidth(dx);
    std::vector<double> s_of(shell.size());
    for (std::size_t i = 0; i < shell.size(); ++i) s_of[i] = frame.along(shell.x0[i]);
    const auto [lo_it, hi_it] = std::minmax_element(s_of.begin(), s_of.end());
    const double lo = *lo_it, hi = *hi_it;
    // An end on a symmetry plane normal to the plate is the middle of the full model's plate.
    auto onPlane = [&](double s_end) {
      for (const MirrorPlane& pl : planes)
        if (pl.axis == frame.along_axis &&
            std::abs(frame.contact_coord_m + s_end - pl.offset_m) <= w)
          return true;
      return false;
    };
    const bool lo_held = !onPlane(lo), hi_held = !onPlane(hi);
    anchored.assign(shell.size(), 0);
    for (std::size_t i = 0; i < shell.size(); ++i)
      anchored[i] = (lo_held && s_of[i] - lo <= w) || (hi_held && hi - s_of[i] <= w);
  }
  return componentsHolding(shell, bond, anchored);
}

Crevasse crevasse(const ShellFrame& frame, const ShellParticles& shell, double dx, double bond,
                  const std::vector<MirrorPlane>& planes) {
  Crevasse c;
  if (shell.size() == 0) return c;
  const double w = frame.binWidth(dx);
  const std::vector<char> main = heldHull(frame, shell, dx, bond, planes);
  const Bins bins = binParticles(frame, shell.x0, w);
  std::vector<char> occupied(bins.count(), 0), closed(bins.count(), 0);
  for (std::size_t i = 0; i < shell.size(); ++i) {
    const auto k = static_cast<std::size_t>(bins.of[i] - bins.lo);
    occupied[k] = 1;
    if (main[i]) closed[k] = 1;
  }
  for (std::size_t k = 0; k < occupied.size(); ++k) {
    c.bins += occupied[k];
    c.open_bins += occupied[k] && !closed[k];
  }
  c.open_length_m = c.open_bins * w;
  return c;
}

Opening opening(const ShellFrame& frame, const ShellParticles& shell, double dx, double bond,
                const std::vector<MirrorPlane>& planes) {
  Opening o;
  if (shell.size() == 0) return o;
  const double w = frame.binWidth(dx);
  const std::vector<char> main = heldHull(frame, shell, dx, bond, planes);
  const Bins bins = binParticles(frame, shell.x0, w);
  const long n = static_cast<long>(bins.count());
  // Per bin: 0 no particle, 1 open, 2 closed (holds a main-body particle); its members.
  std::vector<char> state(static_cast<std::size_t>(n), 0);
  std::vector<std::vector<std::size_t>> members(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < shell.size(); ++i) {
    const auto k = static_cast<std::size_t>(bins.of[i] - bins.lo);
    state[k] = std::max<char>(state[k], main[i] ? 2 : 1);
    members[k].push_back(i);
  }
  const bool ring = frame.kind == ShellFrame::Kind::Annulus &&
                    n * w > 1.5 * kPi * 0.5 * (frame.r_inner_m + frame.r_outer_m);
  // Bin index (relative to bins.lo) one step from k towards dir, wrapping on a ring; −1 off an end.
  auto step = [&](long k, int dir) {
    k += dir;
    if (ring) return (k % n + n) % n;
    return k < 0 || k >= n ? -1L : k;
  };
  // The open bin nearest the contact point: bins −1 − d and d (s ≥ 0) at distance d w.
  long seed = -1;
  for (long d = 0; d <= n && seed < 0; ++d)
    for (long k : {-1 - d - bins.lo, d - bins.lo}) {
      if (ring) k = (k % n + n) % n;
      if (k >= 0 && k < n && state[static_cast<std::size_t>(k)] == 1) {
        seed = k;
        break;
      }
    }
  if (seed < 0) return o;  // no open bin: K = 0
  o.open = true;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Walk from the seed to the first closed bin each way: that bin's main-body particles are the
  // edge (empty when the walk runs off an end, or all the way round a ring).
  struct Side {
    long last_open = -1;  // last open or empty bin of the run
    std::vector<Vec2> edge;
    bool off_end = false;
  };
  Side side[2];
  for (int s = 0; s < 2; ++s) {
    const int dir = s == 0 ? -1 : 1;
    long k = seed;
    for (long steps = 0; steps < n; ++steps) {
      const long next = step(k, dir);
      if (next < 0) {
        side[s].off_end = true;
        break;
      }
      if (state[static_cast<std::size_t>(next)] == 2) {
        for (std::size_t i : members[static_cast<std::size_t>(next)])
          if (main[i]) side[s].edge.push_back(shell.x[i]);
        break;
      }
      k = next;
    }
    side[s].last_open = k;
  }
  o.s_begin_m = static_cast<double>(side[0].last_open + bins.lo) * w;
  o.s_end_m = static_cast<double>(side[1].last_open + bins.lo + 1) * w;
  // A run off an end on a symmetry plane: the edge there is the image of the other side's edge.
  // Only a plane across the shell counts: normal to a plate's long side, through a ring's hole.
  auto planeAt = [&](long end_bin) -> const MirrorPlane* {
    for (const MirrorPlane& pl : planes) {
      if (frame.kind == ShellFrame::Kind::Plate
              ? pl.axis != frame.along_axis
              : std::abs(frame.center_m[pl.axis] - pl.offset_m) >= frame.r_inner_m)
        continue;
      for (std::size_t i : members[static_cast<std::size_t>(end_bin)])
        if (std::abs(shell.x0[i][pl.axis] - pl.offset_m) <= w) return &pl;
    }
    return nullptr;
  };
  for (int s = 0; s < 2; ++s) {
    if (!side[s].off_end) continue;
    const MirrorPlane* pl = planeAt(side[s].last_open);
    const Side& other = side[1 - s];
    if (!pl || other.off_end || other.edge.empty()) {
      o.width_m = nan;
      return o;
    }
    for (Vec2 p : other.edge) {
      p[pl->axis] = 2 * pl->offset_m - p[pl->axis];
      side[s].edge.push_back(p);
    }
  }
  if (side[0].edge.empty() || side[1].edge.empty()) {  // all the way round: no hull left
    o.width_m = nan;
    return o;
  }
  double best = std::numeric_limits<double>::infinity();
  for (const Vec2& a : side[0].edge)
    for (const Vec2& b : side[1].edge)
      if (const double d = (a - b).norm(); d < best) best = d, o.tip_a_m = a, o.tip_b_m = b;
  o.width_m = best;
  return o;
}

double contiguousExtent(const ShellFrame& frame, const std::vector<Vec2>& x0,
                        const std::vector<char>& flag, double w) {
  if (x0.empty()) return 0.0;
  const Bins bins = binParticles(frame, x0, w);
  // Per bin: 0 no particle, 1 particles none flagged, 2 some flagged.
  std::vector<char> state(bins.count(), 0);
  for (std::size_t i = 0; i < x0.size(); ++i) {
    char& s = state[static_cast<std::size_t>(bins.of[i] - bins.lo)];
    s = std::max<char>(s, flag[i] ? 2 : 1);
  }
  auto at = [&](long k) { return k < bins.lo || k > bins.hi ? 0 : state[k - bins.lo]; };
  double extent = 0.0;
  // Side s ≥ 0: bins 0, 1, 2, ... (outer edge (k + 1) w); side s < 0: bins −1, −2, ... (edge k w).
  for (long k = std::max(0L, bins.lo); k <= bins.hi; ++k) {
    if (at(k) == 1) break;
    if (at(k) == 2) extent = std::max(extent, (k + 1) * w);
  }
  for (long k = std::min(-1L, bins.hi); k >= bins.lo; --k) {
    if (at(k) == 1) break;
    if (at(k) == 2) extent = std::max(extent, -k * w);
  }
  return extent;
}

double plasticZoneRadius(const ShellFrame& frame, const ShellParticles& shell, double dx,
                         double eps_threshold) {
  std::vector<char> flag(shell.size());
  for (std::size_t i = 0; i < shell.size(); ++i) flag[i] = shell.eps_p[i] > eps_threshold;
  return contiguousExtent(frame, shell.x0, flag, frame.binWidth(dx));
}

Partition pressurePartition(const ShellFrame& frame, const ShellParticles& shell, double dx,
                            double sigma_a, double sigma_b) {
  std::vector<char> fa(shell.size()), fb(shell.size());
  for (std::size_t i = 0; i < shell.size(); ++i) {
    fa[i] = shell.p_peak[i] >= sigma_a;
    fb[i] = shell.p_peak[i] >= sigma_b;
  }
  const double w = frame.binWidth(dx);
  return {contiguousExtent(frame, shell.x0, fa, w), contiguousExtent(frame, shell.x0, fb, w)};
}

Vec2 meanDisplacement(const std::vector<Vec2>& x, const std::vector<Vec2>& x0, const Vec2& point,
                      double radius, std::optional<double> mirror_x) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (x0.empty()) return Vec2(nan, nan);
  auto image = [&](const Vec2& p) { return Vec2(2 * *mirror_x - p.x(), p.y()); };
  double nearest = std::numeric_limits<double>::infinity();
  for (const Vec2& p : x0) {
    nearest = std::min(nearest, (p - point).norm());
    if (mirror_x) nearest = std::min(nearest, (image(p) - point).norm());
  }
  const double r = std::max(radius, nearest * (1 + 1e-12));
  Vec2 sum = Vec2::Zero();
  int count = 0;
  for (std::size_t i = 0; i < x0.size(); ++i) {
    const Vec2 d = x[i] - x0[i];
    if ((x0[i] - point).norm() <= r) sum += d, ++count;
    if (mirror_x && (image(x0[i]) - point).norm() <= r) sum += Vec2(-d.x(), d.y()), ++count;
  }
  return sum / count;
}

std::vector<char> plateOuterPart(const ShellParticles& plate, double dx, double bond) {
  const std::size_t n = plate.size();
  std::vector<char> part(n, 0);
  if (n == 0) return part;
  const std::vector<int> root = bondedComponents(plate, bond);
  double r0_max = -std::numeric_limits<double>::infinity();
  for (const Vec2& p : plate.x0) r0_max = std::max(r0_max, p.x());
  // Per component: rim particles, then size; the first best in particle order wins a tie.
  std::vector<long> rim(n, 0), size(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (plate.failed[i]) continue;
    const auto r = static_cast<std::size_t>(root[i]);
    ++size[r];
    if (plate.x0[i].x() >= r0_max - dx) ++rim[r];
  }
  long best = -1;
  for (std::size_t i = 0; i < n; ++i) {
    if (plate.failed[i]) continue;
    const auto r = static_cast<std::size_t>(root[i]);
    if (best < 0 || rim[r] > rim[static_cast<std::size_t>(best)] ||
        (rim[r] == rim[static_cast<std::size_t>(best)] &&
         size[r] > size[static_cast<std::size_t>(best)]))
      best = static_cast<long>(r);
  }
  for (std::size_t i = 0; i < n; ++i) part[i] = !plate.failed[i] && root[i] == best;
  return part;
}

PlateMetrics plateMetrics(const ShellParticles& plate, double dx, double bond, double eps_threshold,
                          double away) {
  PlateMetrics m;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = plate.size();
  if (n == 0) return {nan, false, nan, 0.0, 0.0};
  const std::vector<char> part = plateOuterPart(plate, dx, bond);
  long failed = 0, in_part = 0;
  bool centre_closed = false;
  double r_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    failed += plate.failed[i] != 0;
    if (!part[i]) continue;
    ++in_part;
    centre_closed = centre_closed || plate.x0[i].x() < dx;
    r_min = std::min(r_min, plate.x[i].x());
  }
  m.failed_fraction = double(failed) / double(n);
  // Plastic zone: H's contiguous extent along r from the axis (s = r0).
  ShellFrame axis;
  axis.kind = ShellFrame::Kind::Plate;
  axis.along_axis = 0;
  axis.contact_coord_m = 0.0;
  std::vector<char> plastic(n);
  for (std::size_t i = 0; i < n; ++i) plastic[i] = plate.eps_p[i] > eps_threshold;
  m.plastic_radius_m = contiguousExtent(axis, plate.x0, plastic, dx);
  if (in_part == 0) {
    m.hole_radius_m = m.deflection_m = nan;
    m.open = true;
    return m;
  }
  m.open = !centre_closed;
  m.hole_radius_m = m.open ? std::max(r_min, 0.0) : 0.0;
  const double r_edge = m.hole_radius_m + 2.0 * dx;
  double sum = 0.0;
  long count = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (part[i] && plate.x[i].x() < r_edge) sum += plate.x[i].y() - plate.x0[i].y(), ++count;
  m.deflection_m = count > 0 ? away * sum / double(count) : nan;
  return m;
}

}  // namespace undex::analysis
