// Damage metrics (src/analysis/damage.hpp, damage_tracker.hpp) on synthetic particle sets whose
// answer is known by construction, the free-field pulse metrics and empirical formulas
// (free_field.hpp), and the [analysis] case-file table. No VTK, no solver run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "analysis/damage.hpp"
#include "analysis/damage3d.hpp"
#include "analysis/damage_tracker.hpp"
#include "analysis/free_field.hpp"
#include "case/case_file.hpp"
#include "core/error.hpp"
#include "geometry/lattice.hpp"
#include "geometry/lattice3d.hpp"

namespace undex::analysis {
namespace {

// The lattice's particles where they were laid, intact, unstrained and unloaded.
Particles<2> atRest(const ParticleLattice& lat) {
  Particles<2> P;
  P.resize(lat.size());
  P.n_real = lat.size();
  for (std::size_t i = 0; i < lat.size(); ++i) {
    P.x[i] = P.x0[i] = lat.position_m[i];
    P.body[i] = lat.body[i];
    P.id[i] = static_cast<int>(i);
    P.failed[i] = 0, P.eps_p[i] = 0.0, P.p[i] = 0.0;
  }
  return P;
}

constexpr double kPi = 3.14159265358979323846;

// A polar-lattice half annulus (x ≤ 0) as src/geometry/lattice builds shells: rings at
// r_in + (k + ½) dr, n = round(2πr/dx) rounded to a multiple of 4, angles (j + ½) 2π/n from +y.
ShellParticles halfAnnulus(double r_in, double r_out, double dx) {
  ShellParticles s;
  const int rings = static_cast<int>(std::lround((r_out - r_in) / dx));
  const double dr = (r_out - r_in) / rings;
  for (int k = 0; k < rings; ++k) {
    const double r = r_in + (k + 0.5) * dr;
    const int n = std::max(4, 4 * static_cast<int>(std::lround(2 * kPi * r / dx / 4)));
    for (int j = 0; j < n; ++j) {
      const double a = kPi / 2 + (j + 0.5) * 2 * kPi / n;  // from +y, counter-clockwise
      const Vec2 p(r * std::cos(a), r * std::sin(a));
      if (p.x() > 0) continue;
      s.x.push_back(p), s.x0.push_back(p);
    }
  }
  const std::size_t n = s.x.size();
  s.failed.assign(n, 0), s.eps_p.assign(n, 0.0), s.p_peak.assign(n, 0.0);
  return s;
}

// Shell of the paper's single hull, coarsened (dx = 20 mm, 3 rings keep the test fast).
constexpr double kRin = 3.50, kRout = 3.56, kDx = 0.02, kR = 0.1;
const Vec2 kCharge(0.0, -3.66);
double rMid() {
  return 0.5 * (kRin + kRout);
}

ShellFrame hullFrame() {
  return ShellFrame::annulus(Vec2::Zero(), kRin, kRout, kCharge);
}

TEST(ShellFrame, ArcLengthFromTheContactPoint) {
  const ShellFrame f = hullFrame();
  EXPECT_NEAR(f.contact_point_m.y(), -kRout, 1e-12);
  EXPECT_NEAR(f.contact_point_m.x(), 0.0, 1e-12);
  // A point 0.1 rad clockwise from the bottom on the mid-surface: s = −0.1 r_mid (x < 0 side).
  const double a = -kPi / 2 - 0.1;
  EXPECT_NEAR(f.along(rMid() * Vec2(std::cos(a), std::sin(a))), -0.1 * rMid(), 1e-12);
  const ShellFrame p = ShellFrame::plate(Vec2(-0.35, 0.0), Vec2(0.0, 0.012), Vec2(0.0, -0.03));
  EXPECT_EQ(p.along_axis, 0);
  EXPECT_DOUBLE_EQ(p.contact_point_m.y(), 0.0);  // the face towards the charge
  EXPECT_DOUBLE_EQ(p.along(Vec2(-0.1, 0.005)), -0.1);
}

TEST(LostLength, IntactShellLosesNothing) {
  const ShellParticles s = halfAnnulus(kRin, kRout, kDx);
  const Crevasse c = crevasse(hullFrame(), s, kDx, 1.5 * kDx);
  EXPECT_EQ(c.open_bins, 0);
  EXPECT_GT(c.bins, 500);  // π r_mid / w ≈ 540 bins, every one of them occupied
  EXPECT_NEAR(c.bins * hullFrame().binWidth(kDx), kPi * rMid(), hullFrame().binWidth(kDx));
}

// Every particle within the arc angle [a0, a1) (about the bottom) fails: the lost length is that
// arc at the mid radius, to within one bin at each end (a bin straddling an edge keeps an intact
// particle and stays closed).
TEST(LostLength, FailedArcIsLost) {
  ShellParticles s = halfAnnulus(kRin, kRout, kDx);
  const ShellFrame f = hullFrame();
  const double arc = 0.2;  // rad, 0.71 m at r_mid
  for (std::size_t i = 0; i < s.size(); ++i)
    if (f.along(s.x0[i]) > -arc * rMid()) s.failed[i] = 1;
  const Crevasse c = crevasse(f, s, kDx, 1.5 * kDx);
  EXPECT_NEAR(c.open_length_m, arc * rMid(), f.binWidth(kDx));
}

// Two through-thickness cracks, [s2, s1) and [s4, s3), and the piece between them thrown 0.3 m
// off. The piece between the first crack and the symmetry plane is, in the full model, bounded
// by that crack and its mirror image: a plug punched out under the charge. So everything from
// the contact point to the far edge of the second crack is open, to within one bin at the far end.
TEST(LostLength, DetachedFragmentsCountAsOpen) {
  ShellParticles s = halfAnnulus(kRin, kRout, kDx);
  const ShellFrame f = hullFrame();
  const double s1 = -0.10, s2 = -0.16, s3 = -0.60, s4 = -0.66;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double u = f.along(s.x0[i]);
    if ((u < s1 && u >= s2) || (u < s3 && u >= s4)) s.failed[i] = 1;
    if (u < s2 && u >= s3) s.x[i] += Vec2(-0.3, -0.3);  // the fragment
  }
  const Crevasse c = crevasse(f, s, kDx, 1.5 * kDx);
  EXPECT_NEAR(c.open_length_m, -s4, f.binWidth(kDx));
  // Left in place, the pieces are still not bonded to the hull (the cracks are wider than the
  // bond distance): the same opening.
  ShellParticles in_place = s;
  in_place.x = in_place.x0;
  EXPECT_NEAR(crevasse(f, in_place, kDx, 1.5 * kDx).open_length_m, -s4, f.binWidth(kDx));
  // One crack alone, 40 mm wide (wider than the 30 mm bond, so no intact pair bridges it), cuts off
  // the plug between itself and the symmetry plane.
  ShellParticles one = halfAnnulus(kRin, kRout, kDx);
  for (std::size_t i = 0; i < one.size(); ++i) {
    const double u = f.along(one.x0[i]);
    if (u < -0.40 && u >= -0.44) one.failed[i] = 1;
  }
  EXPECT_NEAR(crevasse(f, one, kDx, 1.5 * kDx).open_length_m, 0.44, f.binWidth(kDx));
}

// A band in which every ring but the outer one has failed still holds the hull together: a bin is
// open only when no intact material is left across the thickness.
TEST(LostLength, ThinIntactLigamentKeepsTheShellClosed) {
  ShellParticles s = halfAnnulus(kRin, kRout, kDx);
  const ShellFrame f = hullFrame();
  for (std::size_t i = 0; i < s.size(); ++i)
    if (f.along(s.x0[i]) > -0.5 && s.x0[i].norm() < kRout - kDx) s.failed[i] = 1;
  EXPECT_EQ(crevasse(f, s, kDx, 1.5 * kDx).open_bins, 0);
}

TEST(LostLength, LargestComponentIsTheHull) {
  ShellParticles s = halfAnnulus(kRin, kRout, kDx);
  s.failed[0] = 1;
  const std::vector<char> main = intactMainBody(s, 1.5 * kDx);
  EXPECT_EQ(main[0], 0);
  long n = 0;
  for (char m : main) n += m;
  EXPECT_EQ(n, static_cast<long>(s.size()) - 1);
}

// ---------------------------------------------------------------------------------------------
// Opening (crevasse K)

// A shell of radial columns for the opening tests: column j at the angle φ_j = (j + ½) Δ from
// the contact direction −y (φ > 0 towards +x), Δ = 2π/n, `rings` particles per column at
// r_k = r_in + (k + ½) dx. With dx = 2π r_in / (1.02 n), the bin width of ShellFrame::binWidth,
// 1.02 dx r_mid / r_in, is Δ r_mid, so bin j holds exactly column j (s_j = (j + ½) × bin width)
// and the edge of a gap is a whole column. Neighbours are 1.0–1.06 dx apart, well bonded at
// 1.5 dx. Full ring: j = −n/2 … n/2 − 1; half model (x < 0, mirror plane x = 0): j < 0.
struct Columns {
  static constexpr double kRin = 1.0;
  static constexpr int kN = 400, kRings = 3;
  double dx = 2 * kPi * kRin / (1.02 * kN);
  double delta = 2 * kPi / kN;
  double r0() const { return kRin + 0.5 * dx; }  // the innermost ring
  ShellFrame frame() const {
    const double r_out = kRin + kRings * dx;
    return ShellFrame::annulus(Vec2::Zero(), kRin, r_out, Vec2(0.0, -r_out - 0.1));
  }
  ShellParticles shell;
  std::vector<int> column;  // per particle
  explicit Columns(bool full) {
    for (int j = -kN / 2; j < (full ? kN / 2 : 0); ++j)
      for (int k = 0; k < kRings; ++k) {
        const double phi = (j + 0.5) * delta, r = kRin + (k + 0.5) * dx;
        const Vec2 p(r * std::sin(phi), -r * std::cos(phi));
        shell.x.push_back(p), shell.x0.push_back(p), column.push_back(j);
      }
    const std::size_t n = shell.x.size();
    shell.failed.assign(n, 0), shell.eps_p.assign(n, 0.0), shell.p_peak.assign(n, 0.0);
  }
  // Fails columns [j0, j1).
  void fail(int j0, int j1) {
    for (std::size_t i = 0; i < shell.size(); ++i)
      if (column[i] >= j0 && column[i] < j1) shell.failed[i] = 1;
  }
  // Petals: the p columns beyond each edge of a gap [−m, m) fold away from the gap and into the
  // hull, column m + q (and its mirror −m − 1 − q) moved by D (1 − q/p) along (±1, 1)/√2. The
  // displacement changes by D/p = 2.5 mm from column to column, so the petals stay bonded.
  void fold(int m, int p, double D) {
    for (std::size_t i = 0; i < shell.size(); ++i) {
      const int j = column[i];
      const int q = j >= 0 ? j - m : -1 - j - m;
      if (q < 0 || q >= p) continue;
      const double u = D * (1.0 - double(q) / p) / std::sqrt(2.0);
      shell.x[i] += Vec2(j >= 0 ? u : -u, u);
    }
  }
};

const std::vector<MirrorPlane> kPlaneX0 = {{0, 0.0}};

TEST(Opening, IntactRingIsClosed) {
  for (bool full : {true, false}) {
    const Columns c(full);
    const Opening o =
        opening(c.frame(), c.shell, c.dx, 1.5 * c.dx, full ? std::vector<MirrorPlane>{} : kPlaneX0);
    EXPECT_FALSE(o.open);
    EXPECT_EQ(o.width_m, 0.0);
  }
}

// The gap φ ∈ (−(m + ½)Δ, (m + ½)Δ) between the edge columns ±(m + ½)Δ, failed, and the petals
// beyond folded by D: the tips are the innermost particles of the edge columns, at
// ±(r0 sin φ_m + D/√2) in x and the same y, so K = 2 (r0 sin φ_m + D/√2) (exact; tolerance for
// round-off). The full ring and the half model with its mirror image give the same opening.
TEST(Opening, FoldedPetalsOfAGap) {
  const int m = 10, p = 20;
  const double D = 0.05;
  for (bool full : {true, false}) {
    Columns c(full);
    c.fail(-m, m);
    c.fold(m, p, D);
    const double phi_m = (m + 0.5) * c.delta;
    const double expected = 2 * (c.r0() * std::sin(phi_m) + D / std::sqrt(2.0));
    const Opening o =
        opening(c.frame(), c.shell, c.dx, 1.5 * c.dx, full ? std::vector<MirrorPlane>{} : kPlaneX0);
    EXPECT_TRUE(o.open);
    EXPECT_NEAR(o.width_m, expected, 1e-12) << (full ? "full ring" : "half model");
    EXPECT_NEAR(o.tip_a_m.y(), -c.r0() * std::cos(phi_m) + D / std::sqrt(2.0), 1e-12);
    EXPECT_NEAR(std::abs(o.tip_a_m.x()), 0.5 * expected, 1e-12);
    // The run: from the contact point (half model) or the gap's far edge to the near edge.
    const double w = c.frame().binWidth(c.dx);
    EXPECT_NEAR(o.s_begin_m, -m * w, 1e-9);
    EXPECT_NEAR(o.s_end_m, full ? m * w : 0.0, 1e-9);
    // Unfolded, the tips are the edges themselves: K = 2 r0 sin φ_m.
    Columns flat(full);
    flat.fail(-m, m);
    EXPECT_NEAR(opening(flat.frame(), flat.shell, flat.dx, 1.5 * flat.dx,
                        full ? std::vector<MirrorPlane>{} : kPlaneX0)
                    .width_m,
                2 * flat.r0() * std::sin(phi_m), 1e-12);
  }
}

// The half model on x = 0 with the contact point on the plane: K = 2 |x_tip|, the tip's distance
// to its own mirror image. Without the plane the run reaches the end of the modelled shell with
// no edge beyond it: no opening can be measured (NaN).
TEST(Opening, HalfModelMeasuresAgainstTheMirrorImage) {
  const int m = 6;
  Columns c(false);
  c.fail(-m, 0);
  // Edge column −m − 1 moved 30 mm away from the plane: x_tip = −(r0 sin φ_m + 0.03).
  for (std::size_t i = 0; i < c.shell.size(); ++i)
    if (c.column[i] <= -m - 1) c.shell.x[i] += Vec2(-0.03, 0.0);
  const double phi_m = (m + 0.5) * c.delta;
  const Opening o = opening(c.frame(), c.shell, c.dx, 1.5 * c.dx, kPlaneX0);
  EXPECT_NEAR(o.width_m, 2 * (c.r0() * std::sin(phi_m) + 0.03), 1e-12);
  EXPECT_NEAR(o.tip_b_m.x(), -o.tip_a_m.x(), 1e-15);  // the image
  EXPECT_TRUE(std::isnan(opening(c.frame(), c.shell, c.dx, 1.5 * c.dx, {}).width_m));
  // Nor does a plane that misses the ring's hole (x = 5 m): only planes across the shell mirror.
  EXPECT_TRUE(std::isnan(opening(c.frame(), c.shell, c.dx, 1.5 * c.dx, {{0, 5.0}}).width_m));
}

// Material torn off but lying in the gap (columns −1, −2 not failed, lifted 0.1 m into the hull:
// a fragment 0.17 m from the edge, bonded to nothing of the hull) is not an edge: K as without
// it. Counted, it would end the run at bin −3 and K would be its distance to the edge.
TEST(Opening, FragmentInTheGapIsIgnored) {
  const int m = 10, p = 20;
  const double D = 0.05;
  Columns c(false);
  c.fail(-m, 0);
  c.fold(m, p, D);
  for (std::size_t i = 0; i < c.shell.size(); ++i)
    if (c.column[i] >= -2) c.shell.failed[i] = 0, c.shell.x[i] += Vec2(0.0, 0.1);
  const std::vector<char> main = intactMainBody(c.shell, 1.5 * c.dx);
  for (std::size_t i = 0; i < c.shell.size(); ++i)
    if (c.column[i] >= -2) {
      ASSERT_FALSE(main[i]);  // a fragment, not the hull
    }
  const double phi_m = (m + 0.5) * c.delta;
  EXPECT_NEAR(opening(c.frame(), c.shell, c.dx, 1.5 * c.dx, kPlaneX0).width_m,
              2 * (c.r0() * std::sin(phi_m) + D / std::sqrt(2.0)), 1e-12);
  // The innermost particle of the edge column torn off (not failed, bonded to nothing) and
  // moved 0.1 m towards the plane: it is in the edge bin but not an edge particle. The tip is the
  // edge column's second ring, r1 = r0 + dx: K = 2 (r1 sin φ_m + D/√2).
  for (std::size_t i = 0; i < c.shell.size(); ++i)
    if (c.column[i] == -m - 1 && c.shell.x0[i].norm() < c.r0() + 1e-9)
      c.shell.x[i] += Vec2(0.1, 0.0);
  EXPECT_NEAR(opening(c.frame(), c.shell, c.dx, 1.5 * c.dx, kPlaneX0).width_m,
              2 * ((c.r0() + c.dx) * std::sin(phi_m) + D / std::sqrt(2.0)), 1e-12);
}

// A second crack near the top of the half model (columns −195 … −191 failed) cuts off the top
// piece: a second open run, from the crack to the plane at the top. The lost length counts both
// runs; the opening only the one at the contact point, unchanged.
TEST(Opening, OnlyTheOpeningNearestTheContactPointCounts) {
  const int m = 10, p = 20;
  const double D = 0.05;
  Columns c(false);
  c.fail(-m, 0);
  c.fold(m, p, D);
  c.fail(-Columns::kN / 2 + 5, -Columns::kN / 2 + 10);
  const double phi_m = (m + 0.5) * c.delta;
  EXPECT_NEAR(opening(c.frame(), c.shell, c.dx, 1.5 * c.dx, kPlaneX0).width_m,
              2 * (c.r0() * std::sin(phi_m) + D / std::sqrt(2.0)), 1e-12);
  EXPECT_EQ(crevasse(c.frame(), c.shell, c.dx, 1.5 * c.dx).open_bins, m + 10);
}

// A crack away from the contact point in a full ring (columns 30 … 34 failed, the contact point
// intact): the first open run outward. Its edges are columns 29 and 35, 6Δ apart: K is the
// chord of the innermost ring, 2 r0 sin 3Δ.
TEST(Opening, CrackBesideTheContactPoint) {
  Columns c(true);
  c.fail(30, 35);
  const Opening o = opening(c.frame(), c.shell, c.dx, 1.5 * c.dx, {});
  const double w = c.frame().binWidth(c.dx);
  EXPECT_NEAR(o.width_m, 2 * c.r0() * std::sin(3 * c.delta), 1e-12);
  EXPECT_NEAR(o.s_begin_m, 30 * w, 1e-9);
  EXPECT_NEAR(o.s_end_m, 35 * w, 1e-9);
  // A crack across the top, s = ±π r_mid (columns 195 … 199 and −200 … −196): the bins wrap
  // round. Edges: columns 194 and −195, at ±194.5Δ, 11Δ apart over the top: K = 2 r0 sin 5.5Δ.
  Columns top(true);
  top.fail(195, 200), top.fail(-200, -195);
  EXPECT_NEAR(opening(top.frame(), top.shell, top.dx, 1.5 * top.dx, {}).width_m,
              2 * top.r0() * std::sin(5.5 * top.delta), 1e-12);
}

// A plate [−0.5, 0] × [0, 12 mm] on the symmetry planes x = 0 and y = 0, lattice dx = 4 mm at
// x = −(i + ½) dx, charge below its end at x = 0 (bin width dx). Failed for x > −0.1 m: the edge
// is the column at x = −0.102 m, K = 2 × 0.102 m. A band failed from −0.4 m to the free end at
// −0.5 m is a second run, not the nearest. Alone, it runs off the free end: NaN — the plane y = 0
// lies along the plate, not across it, and mirrors nothing.
TEST(Opening, PlateHalfModelAndFreeEnd) {
  const double dx = 0.004;
  ShellParticles s;
  for (int i = 0; i < 125; ++i)
    for (int k = 0; k < 3; ++k) {
      const Vec2 p(-(i + 0.5) * dx, (k + 0.5) * dx);
      s.x.push_back(p), s.x0.push_back(p);
    }
  s.failed.assign(s.size(), 0), s.eps_p.assign(s.size(), 0.0), s.p_peak.assign(s.size(), 0.0);
  const ShellFrame f = ShellFrame::plate(Vec2(-0.5, 0.0), Vec2(0.0, 0.012), Vec2(0.0, -0.015));
  const std::vector<MirrorPlane> planes = {{0, 0.0}, {1, 0.0}};
  ShellParticles end = s;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.x0[i].x() > -0.1) s.failed[i] = 1;
    if (s.x0[i].x() < -0.4) s.failed[i] = 1, end.failed[i] = 1;
  }
  EXPECT_NEAR(opening(f, s, dx, 1.5 * dx, planes).width_m, 0.204, 1e-12);
  EXPECT_TRUE(std::isnan(opening(f, end, dx, 1.5 * dx, planes).width_m));
}

// A whole plate (no symmetry plane) |x| < 0.248 of 124 columns × 3 particles, x0 = −0.248 +
// (i + ½) dx (dx = 4 mm: ±2, ±6, … mm): the charge at x = 0 puts column i in bin i − 62 (s = x0,
// bin width dx).
ShellParticles wholePlate(double dx) {
  ShellParticles s;
  for (int i = 0; i < 124; ++i)
    for (int k = 0; k < 3; ++k) {
      const Vec2 p(-0.248 + (i + 0.5) * dx, (k + 0.5) * dx);
      s.x.push_back(p), s.x0.push_back(p);
    }
  s.failed.assign(s.size(), 0), s.eps_p.assign(s.size(), 0.0), s.p_peak.assign(s.size(), 0.0);
  return s;
}

// A plate cut through at the contact point is two pieces of hull, each held at its end: the
// opening is the gap between them, the lost length the cut alone (with the largest piece alone
// as the hull, one half would count as lost and the run would end off its free end: NaN).
TEST(Opening, PlateCutThroughIsTwoPiecesOfHull) {
  const double dx = 0.004;
  ShellParticles s = wholePlate(dx);
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (std::abs(s.x0[i].x()) < dx) s.failed[i] = 1;  // the columns at ±dx/2
    s.x[i].x() += s.x0[i].x() > 0 ? 0.01 : -0.01;     // the halves pulled apart
  }
  const ShellFrame f = ShellFrame::plate(Vec2(-0.248, 0.0), Vec2(0.248, 0.012), Vec2(0.0, -0.015));
  // Edges: the columns at x0 = ±1.5 dx, now at ±(0.006 + 0.01).
  EXPECT_NEAR(opening(f, s, dx, 1.5 * dx, {}).width_m, 0.032, 1e-12);
  EXPECT_NEAR(crevasse(f, s, dx, 1.5 * dx, {}).open_length_m, 2 * dx, 1e-12);
}

// A plug punched out of the middle reaches no end of the plate: a fragment, open, whether the
// model is whole or a half model whose symmetry plane cuts the plug (a plate's end on a symmetry
// plane is its middle, not a held end).
TEST(Opening, PlugPunchedOutOfAPlateIsAFragment) {
  const double dx = 0.004;
  ShellParticles whole = wholePlate(dx);
  // Cuts at |x0| = 0.022 and 0.026 (two columns each side) around a plug |x0| < 0.02.
  for (std::size_t i = 0; i < whole.size(); ++i) {
    const double a = std::abs(whole.x0[i].x());
    if (a > 0.02 && a < 0.028) whole.failed[i] = 1;
  }
  const ShellFrame fw = ShellFrame::plate(Vec2(-0.248, 0.0), Vec2(0.248, 0.012), Vec2(0.0, -0.015));
  // Edges at x0 = ±0.030; open: the plug's 10 bins and the cuts' 4.
  EXPECT_NEAR(opening(fw, whole, dx, 1.5 * dx, {}).width_m, 0.060, 1e-12);
  EXPECT_NEAR(crevasse(fw, whole, dx, 1.5 * dx, {}).open_length_m, 14 * dx, 1e-12);
  // A plug longer than what is left at the ends is a fragment too: cut at |x0| = 0.238 (the
  // columns at ±0.238 and ±0.242), the ends' stubs, a column each, are the hull.
  ShellParticles big = wholePlate(dx);
  for (std::size_t i = 0; i < big.size(); ++i) {
    const double a = std::abs(big.x0[i].x());
    if (a > 0.236 && a < 0.244) big.failed[i] = 1;
  }
  // Edges: the stubs' inner columns at ±0.246.
  EXPECT_NEAR(opening(fw, big, dx, 1.5 * dx, {}).width_m, 0.492, 1e-12);
  ShellParticles half;
  for (std::size_t i = 0; i < whole.size(); ++i)
    if (whole.x0[i].x() < 0) {
      half.x.push_back(whole.x[i]), half.x0.push_back(whole.x0[i]);
      half.failed.push_back(whole.failed[i]);
    }
  half.eps_p.assign(half.size(), 0.0), half.p_peak.assign(half.size(), 0.0);
  const ShellFrame fh = ShellFrame::plate(Vec2(-0.248, 0.0), Vec2(0.0, 0.012), Vec2(0.0, -0.015));
  const std::vector<MirrorPlane> planes = {{0, 0.0}};
  // The edge at x0 = −0.030 and its mirror image: the whole plate's opening.
  EXPECT_NEAR(opening(fh, half, dx, 1.5 * dx, planes).width_m, 0.060, 1e-12);
  EXPECT_NEAR(crevasse(fh, half, dx, 1.5 * dx, planes).open_length_m, 7 * dx, 1e-12);
}

// Nothing of the shell left intact: every bin open, no edge on either side: NaN.
TEST(Opening, NoHullLeftHasNoOpeningToMeasure) {
  Columns c(false);
  c.fail(-Columns::kN, Columns::kN);
  const Opening o = opening(c.frame(), c.shell, c.dx, 1.5 * c.dx, kPlaneX0);
  EXPECT_TRUE(o.open);
  EXPECT_TRUE(std::isnan(o.width_m));
}

// eps_p = 0.05 on |s| < L and one stray plastic particle far away (numerical noise, not
// connected to the zone): H = L to within one bin; the stray particle does not count.
TEST(PlasticZone, ContiguousExtentFromTheContactPoint) {
  ShellParticles s = halfAnnulus(kRin, kRout, kDx);
  const ShellFrame f = hullFrame();
  const double L = 0.45;
  std::size_t stray = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double u = f.along(s.x0[i]);
    if (u > -L) s.eps_p[i] = 0.05;
    if (u < -2.0) stray = i;
  }
  s.eps_p[stray] = 0.5;
  EXPECT_NEAR(plasticZoneRadius(f, s, kDx, 2e-3), L, f.binWidth(kDx));
  // No plastic bin at the contact point: no plastic zone.
  ShellParticles none = halfAnnulus(kRin, kRout, kDx);
  none.eps_p[stray] = 0.5;
  EXPECT_EQ(plasticZoneRadius(f, none, kDx, 2e-3), 0.0);
}

// Peak pressure p0 exp(−|s|/λ): section III ends where p = σ_B, section II where p = σ_A, i.e.
// r = λ ln(p0/σ), to within one bin width.
TEST(Partition, PeakPressureThresholds) {
  ShellParticles s = halfAnnulus(kRin, kRout, kDx);
  const ShellFrame f = hullFrame();
  const double p0 = 5e9, lambda = 0.2, sa = 355e6, sb = 600e6;
  for (std::size_t i = 0; i < s.size(); ++i)
    s.p_peak[i] = p0 * std::exp(-std::abs(f.along(s.x0[i])) / lambda);
  const Partition part = pressurePartition(f, s, kDx, sa, sb);
  EXPECT_NEAR(part.r_b_m, lambda * std::log(p0 / sb), f.binWidth(kDx));
  EXPECT_NEAR(part.r_a_m, lambda * std::log(p0 / sa), f.binWidth(kDx));
  EXPECT_LT(part.r_b_m, part.r_a_m);
}

TEST(Deflection, TranslationAndMirrorImages) {
  ShellParticles s = halfAnnulus(kRin, kRout, kDx);
  const Vec2 d(0.03, 0.2);
  for (auto& x : s.x) x += d;
  // Away from the symmetry plane: the translation itself (round-off only).
  const Vec2 side(-0.3285, -3.504);
  const Vec2 m = meanDisplacement(s.x, s.x0, side, kDx, 0.0);
  EXPECT_NEAR((m - d).norm(), 0.0, 1e-12);
  // On the plane x = 0 the mirror images carry −d_x: the full model's mean has no x part.
  const Vec2 a(0.0, -3.527);
  const Vec2 ma = meanDisplacement(s.x, s.x0, a, kDx, 0.0);
  EXPECT_NEAR(ma.x(), 0.0, 1e-12);
  EXPECT_NEAR(ma.y(), d.y(), 1e-12);
  // Without mirror images the half model's particles alone give d.
  EXPECT_NEAR((meanDisplacement(s.x, s.x0, a, kDx, std::nullopt) - d).norm(), 0.0, 1e-12);
}

// Uniform inward radial displacement δ: at A the mean vector has magnitude δ cos φ averaged over
// the particles within dx, φ ≤ dx/r: |mean| = δ (1 − O((dx/r)²)) — tolerance δ (dx/r)².
TEST(Deflection, RadialDentAtPointA) {
  ShellParticles s = halfAnnulus(kRin, kRout, kDx);
  const double delta = 0.25;
  for (std::size_t i = 0; i < s.size(); ++i) s.x[i] = s.x0[i] * (1 - delta / s.x0[i].norm());
  const Vec2 m = meanDisplacement(s.x, s.x0, Vec2(0.0, -3.55), kDx, 0.0);
  EXPECT_NEAR(m.norm(), delta, delta * std::pow(kDx / kRin, 2));
  EXPECT_GT(m.y(), 0.0);  // inward at the bottom
}

// The tracker end to end on a case-file scene: the paper's single hull at dx = 20 mm, the shell
// failed over 0.3 m of arc from the contact point in the half model. K counts the full model
// (×2, contact point on the symmetry plane) in charge radii; N_A is the imposed translation.
TEST(DamageTracker, CaseSceneHalfModel) {
  const std::string toml = R"(
[case]
name = "t"
end_time = "1 ms"
charge_radius = "0.1 m"
[numerics]
dx = "20 mm"
symmetry = ["x=0"]
[materials.tnt]
preset = "tnt"
[materials.steel]
preset = "steel"
[[bodies]]
name = "hull"
material = "steel"
shape = "annulus"
outer_radius = "3.56 m"
thickness = "60 mm"
lattice = "polar"
[[bodies]]
name = "charge"
material = "tnt"
shape = "disk"
center = [0.0, -3.66]
radius = "0.1 m"
[[probes]]
name = "A"
position = [0.0, -3.55]
quantity = "displacement"
)";
  const Scene scene = parseCase(toml, "t.toml");
  ASSERT_EQ(scene.analysis.shell_bodies.size(), 1u);
  ASSERT_EQ(scene.analysis.deflection_points.size(), 1u);
  const ParticleLattice lat = buildParticles(scene);
  Particles<2> P = atRest(lat);
  DamageTracker tr(scene, P);
  ASSERT_TRUE(tr.active());
  const ShellFrame f = hullFrame();
  const double arc = 0.3;
  for (std::size_t i = 0; i < P.n_real; ++i) {
    if (P.body[i] != 0) continue;
    if (f.along(P.x0[i]) > -arc) P.failed[i] = 1, P.eps_p[i] = 0.4;
    P.x[i] += Vec2(0.0, 0.05);
    if (!P.failed[i]) P.x[i] += Vec2(-0.1, 0.0);  // the hull left moves away from the plane
  }
  tr.observe(1e-4, P);
  const auto& ser = tr.series();
  auto value = [&](const std::string& col) {
    for (const auto& s : ser)
      if (s.column == col) return s.values.back();
    ADD_FAILURE() << "no column " << col;
    return std::nan("");
  };
  const double w = f.binWidth(0.02);
  // The opening: the tip is the edge particle nearest the plane, an innermost-ring particle
  // within one bin beyond the failed arc, x = −r sin(|s|/r_mid) − 0.1 m with r = r_in + dr/2
  // (dr = 20 mm) and |s| ∈ [arc, arc + w]: K = 2 |x| / R to within 2 w / R.
  EXPECT_NEAR(value("K_hull_over_R"), 2 * ((kRin + 0.01) * std::sin(arc / rMid()) + 0.1) / kR,
              2 * w / kR);
  EXPECT_NEAR(value("lost_hull_over_R"), 2 * arc / kR, 2 * w / kR);
  EXPECT_NEAR(value("H_hull_over_R"), arc / kR, w / kR);
  EXPECT_NEAR(value("N_A_over_R"), 0.05 / kR, 1e-9);
  EXPECT_NE(tr.csvText().find("time_s,K_hull_over_R,lost_hull_over_R,H_hull_over_R"),
            std::string::npos);

  // Checkpoint round trip: a tracker built from the same particles in another storage order (as
  // after a re-sort) and given tr.state() continues exactly as tr does.
  for (std::size_t i = 0; i < P.n_real; ++i) P.p[i] = P.body[i] == 0 ? 1e8 * (1 + i % 7) : 0.0;
  tr.afterStep(P);
  Particles<2> R = P;
  R.forEachArray([](auto& a) { std::reverse(a.begin(), a.end()); });
  DamageTracker resumed(scene, R);
  resumed.restore(tr.state());
  for (std::size_t i = 0; i < P.n_real; ++i) P.p[i] *= 1.5;
  R = P;
  R.forEachArray([](auto& a) { std::reverse(a.begin(), a.end()); });
  tr.afterStep(P), resumed.afterStep(R);
  tr.observe(2e-4, P), resumed.observe(2e-4, R);
  EXPECT_EQ(tr.csvText(), resumed.csvText());
  EXPECT_GT(value("H_sigmaA_hull_over_R"), 0.0);  // the peaks took part
  auto bad = tr.state();
  bad.erase("p_peak");
  EXPECT_THROW(resumed.restore(bad), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// A plate on the axis of an r–z scene (analysis::plateMetrics)

// The square lattice of a plate r ∈ [0, R], z ∈ [z0, z0 + nz dx] as src/geometry/lattice builds
// it in r–z: particles at ((i + ½) dx, z0 + (j + ½) dx), at rest.
ShellParticles axisPlate(double R, int nz, double dx, double z0 = 0.0) {
  ShellParticles s;
  const int nr = static_cast<int>(std::lround(R / dx));
  for (int i = 0; i < nr; ++i)
    for (int j = 0; j < nz; ++j) {
      const Vec2 p((i + 0.5) * dx, z0 + (j + 0.5) * dx);
      s.x.push_back(p), s.x0.push_back(p);
    }
  const std::size_t n = s.x.size();
  s.failed.assign(n, 0), s.eps_p.assign(n, 0.0), s.p_peak.assign(n, 0.0);
  return s;
}

constexpr double kPlateDx = 1e-3, kPlateR = 0.04, kBond = 1.5e-3, kEps = 2e-3;

// Dished, not torn: no hole; the deflection is the mean z − z0 over the two columns within 2 dx
// of the axis (r0 = dx/2, 3dx/2, every row), signed away from the charge; the plastic zone ends
// at the outer edge of the last plastic bin of the run from the axis, a stray plastic particle
// beyond a gap not counting.
TEST(PlateOnAxis, DishedPlateHasNoHole) {
  ShellParticles s = axisPlate(kPlateR, 4, kPlateDx);
  const double w0 = 2e-3;
  auto dish = [&](double r) { return w0 * (1.0 - r * r / (kPlateR * kPlateR)); };
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.x[i].y() += dish(s.x0[i].x());
    if (s.x0[i].x() < 0.012) s.eps_p[i] = 0.01;
  }
  s.eps_p[4 * 30] = 0.5;  // r0 = 30.5 mm, beyond the gap
  const PlateMetrics m = plateMetrics(s, kPlateDx, kBond, kEps, 1.0);
  EXPECT_FALSE(m.open);
  EXPECT_EQ(m.hole_radius_m, 0.0);
  const double expected = 0.5 * (dish(0.5e-3) + dish(1.5e-3));
  EXPECT_NEAR(m.deflection_m, expected, 1e-15);
  EXPECT_NEAR(m.plastic_radius_m, 0.012, 1e-15);  // bins 0 … 11 of width dx
  EXPECT_EQ(m.failed_fraction, 0.0);
  // The charge on the other side: the same motion is a deflection towards it.
  EXPECT_NEAR(plateMetrics(s, kPlateDx, kBond, kEps, -1.0).deflection_m, -expected, 1e-15);
  // No plastic bin at the axis: no plastic zone.
  for (double& e : s.eps_p) e = 0.0;
  s.eps_p[4 * 30] = 0.5;
  EXPECT_EQ(plateMetrics(s, kPlateDx, kBond, kEps, 1.0).plastic_radius_m, 0.0);
}

// Failed within r0 < 6 mm, the rest moved outward by 1 mm and up by 3 mm: the hole's radius is
// the smallest current radius of the plate left, r0 = 6.5 mm + 1 mm; the deflection is measured
// at its edge (current r < 7.5 + 2 mm: the columns r0 = 6.5 and 7.5 mm); failed particles count
// in the plastic zone where they started.
TEST(PlateOnAxis, PunchedHoleRadiusAndEdgeDeflection) {
  ShellParticles s = axisPlate(kPlateR, 4, kPlateDx);
  std::size_t failed = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double r0 = s.x0[i].x();
    if (r0 < 0.006) {
      s.failed[i] = 1, s.eps_p[i] = 0.3, ++failed;
      s.x[i] += Vec2(0.0, 0.02);  // flown away
      continue;
    }
    s.x[i] += Vec2(1e-3, 3e-3 * (r0 < 0.008 ? 1.0 : 0.5));
    if (r0 < 0.009) s.eps_p[i] = 0.05;
  }
  const PlateMetrics m = plateMetrics(s, kPlateDx, kBond, kEps, 1.0);
  EXPECT_TRUE(m.open);
  EXPECT_NEAR(m.hole_radius_m, 7.5e-3, 1e-15);
  EXPECT_NEAR(m.deflection_m, 3e-3, 1e-15);
  EXPECT_NEAR(m.plastic_radius_m, 9e-3, 1e-15);
  EXPECT_NEAR(m.failed_fraction, double(failed) / double(s.size()), 1e-15);
  EXPECT_EQ(failed, 6u * 4u);
}

// A plug punched out whole (not failed, but 10 mm away: no bond to the rest) is not the plate,
// even when it holds more particles than the ring left: the plate is the part that holds the
// rim.
TEST(PlateOnAxis, PlugPunchedOutIsNotThePlate) {
  for (const double plug : {0.006, 0.03}) {
    SCOPED_TRACE(plug);
    ShellParticles s = axisPlate(kPlateR, 4, kPlateDx);
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s.x0[i].x() < plug) s.x[i] += Vec2(0.0, 0.01);
    const std::vector<char> part = plateOuterPart(s, kPlateDx, kBond);
    for (std::size_t i = 0; i < s.size(); ++i) ASSERT_EQ(part[i] != 0, s.x0[i].x() > plug);
    const PlateMetrics m = plateMetrics(s, kPlateDx, kBond, kEps, 1.0);
    EXPECT_TRUE(m.open);
    EXPECT_NEAR(m.hole_radius_m, plug + 0.5e-3, 1e-15);
    EXPECT_NEAR(m.deflection_m, 0.0, 1e-15);  // the ring did not move
  }
}

// Failed through the lower half of the thickness only: the centre still holds together with the
// plate, no hole.
TEST(PlateOnAxis, CrackThroughPartOfTheThicknessIsNoHole) {
  ShellParticles s = axisPlate(kPlateR, 4, kPlateDx);
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.x0[i].x() < 0.006 && s.x0[i].y() < 0.002) s.failed[i] = 1;
  const PlateMetrics m = plateMetrics(s, kPlateDx, kBond, kEps, 1.0);
  EXPECT_FALSE(m.open);
  EXPECT_EQ(m.hole_radius_m, 0.0);
  EXPECT_NEAR(m.deflection_m, 0.0, 1e-15);
}

TEST(PlateOnAxis, NothingLeftHasNoHoleToMeasure) {
  ShellParticles s = axisPlate(kPlateR, 4, kPlateDx);
  for (int& f : s.failed) f = 1;
  const PlateMetrics m = plateMetrics(s, kPlateDx, kBond, kEps, 1.0);
  EXPECT_TRUE(std::isnan(m.hole_radius_m));
  EXPECT_TRUE(std::isnan(m.deflection_m));
  EXPECT_EQ(m.failed_fraction, 1.0);
  EXPECT_TRUE(std::isnan(plateMetrics(ShellParticles{}, kPlateDx, kBond, kEps, 1.0).hole_radius_m));
}

std::string plateCase(const std::string& extra) {
  return R"(
[case]
end_time = "40 us"
[numerics]
geometry = "axisymmetric"
dx = "1 mm"
[materials.tnt]
preset = "tnt"
[materials.steel]
preset = "steel"
[[bodies]]
name = "plate"
material = "steel"
shape = "rectangle"
min = [0.0, 0.0]
max = ["40 mm", "4 mm"]
[[bodies]]
name = "charge"
material = "tnt"
shape = "disk"
center = [0.0, -0.01]
radius = "10 mm"
[[bodies]]
name = "bar"
material = "steel"
shape = "rectangle"
min = [0.0, -0.1]
max = ["5 mm", "-50 mm"]
)" + extra;
}

// In r–z the plate (a rectangle of steel from the axis, wider than thick) is a plate by default
// and no shell; the bar (thicker than wide) is neither a default plate nor excluded from the
// shells. The tracker's plate columns, the deflection of a plate moved 1.5 mm away from the
// charge, and the same after a checkpoint round trip.
TEST(PlateOnAxis, CaseSceneTracker) {
  const Scene scene = parseCase(plateCase(""), "p.toml");
  EXPECT_EQ(scene.analysis.plate_bodies, std::vector<int>{0});
  EXPECT_EQ(scene.analysis.shell_bodies, std::vector<int>{2});
  const Scene only_plate = parseCase(plateCase("[analysis]\nshells = []\n"), "p.toml");
  EXPECT_EQ(only_plate.analysis.plate_bodies, std::vector<int>{0});
  EXPECT_TRUE(only_plate.analysis.shell_bodies.empty());
  // Listed as a shell, the plate is no default plate.
  const Scene as_shell = parseCase(plateCase("[analysis]\nshells = [\"plate\"]\n"), "p.toml");
  EXPECT_TRUE(as_shell.analysis.plate_bodies.empty());
  const Scene both = parseCase(plateCase("[analysis]\nplates = [\"plate\", \"bar\"]\n"), "p.toml");
  EXPECT_EQ(both.analysis.plate_bodies, (std::vector<int>{0, 2}));
  EXPECT_TRUE(both.analysis.shell_bodies.empty());

  const ParticleLattice lat = buildParticles(only_plate);
  Particles<2> P = atRest(lat);
  DamageTracker tr(only_plate, P);
  ASSERT_TRUE(tr.active());
  tr.observe(0.0, P);
  for (std::size_t i = 0; i < P.n_real; ++i)
    if (P.body[i] == 0) P.x[i] += Vec2(0.0, 1.5e-3), P.eps_p[i] = P.x0[i].x() < 0.011 ? 0.1 : 0.0;
  tr.observe(1e-5, P);
  auto value = [&](const std::string& col) {
    for (const auto& s : tr.series())
      if (s.column == col) return s.values.back();
    ADD_FAILURE() << "no column " << col;
    return std::nan("");
  };
  const double R = only_plate.charge_radius_m;
  EXPECT_DOUBLE_EQ(R, 0.01);
  EXPECT_EQ(value("hole_radius_plate_over_R"), 0.0);
  EXPECT_NEAR(value("axis_deflection_plate_over_R"), 1.5e-3 / R, 1e-12);
  EXPECT_NEAR(value("plastic_radius_plate_over_R"), 0.011 / R, 1e-12);
  EXPECT_EQ(value("failed_plate_fraction"), 0.0);
  EXPECT_EQ(tr.csvText().rfind("time_s,hole_radius_plate_over_R,axis_deflection_plate_over_R,"
                               "plastic_radius_plate_over_R,failed_plate_fraction\n",
                               0),
            0u);
  Particles<2> Rv = P;
  Rv.forEachArray([](auto& a) { std::reverse(a.begin(), a.end()); });
  DamageTracker resumed(only_plate, Rv);
  resumed.restore(tr.state());
  tr.observe(2e-5, P), resumed.observe(2e-5, Rv);
  EXPECT_EQ(tr.csvText(), resumed.csvText());
}

// ---------------------------------------------------------------------------------------------
// Free field

// Linear rise over τ_r to p0 then exponential decay: arrival at half the rise (exact, the rise
// is linear), θ to within the linear-interpolation error of an exponential sampled at Δt,
// Δt²/(8θ) = θ/20000 for Δt = θ/50 (tolerance θ/10⁴).
TEST(FreeField, PulseMetricsOfAnAnalyticPulse) {
  const double p0 = 150e6, ta = 0.9e-3, rise = 10e-6, theta = 0.25e-3, dt = theta / 50;
  std::vector<double> t, p;
  for (double s = 0; s < 2.5e-3; s += dt) {
    t.push_back(s);
    p.push_back(s < ta          ? 0.0
                : s < ta + rise ? p0 * (s - ta) / rise
                                : p0 * std::exp(-(s - ta - rise) / theta));
  }
  // Put a sample on the peak so p_peak is exact.
  t.push_back(ta + rise), p.push_back(p0);
  std::vector<std::size_t> order(t.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return t[a] < t[b]; });
  std::vector<double> ts, ps;
  for (auto k : order) ts.push_back(t[k]), ps.push_back(p[k]);
  const PulseMetrics m = measurePulse(ts, ps);
  EXPECT_DOUBLE_EQ(m.p_peak_pa, p0);
  EXPECT_NEAR(m.t_arrival_s, ta + 0.5 * rise, 1e-12);
  EXPECT_NEAR(m.theta_s, theta, theta * 1e-4);
  EXPECT_TRUE(m.peak_passed);
  // A history that ends before p falls to p_peak/e has no θ.
  ps.resize(static_cast<std::size_t>(std::find(ts.begin(), ts.end(), ta + rise) - ts.begin()) + 10);
  ts.resize(ps.size());
  EXPECT_TRUE(std::isnan(measurePulse(ts, ps).theta_s));
  EXPECT_TRUE(
      measurePulse(ts, ps).peak_passed);  // 10 samples (θ/5) after the peak: p0 e^(−0.2) < 0.9 p0
  // Cut off on the rise (last sample at ta + rise/2, p0/2): the largest sample is the last one.
  ts.resize(static_cast<std::size_t>(std::upper_bound(ts.begin(), ts.end(), ta + 0.75 * rise) -
                                     ts.begin()));
  ps.resize(ts.size());
  const PulseMetrics rising = measurePulse(ts, ps);
  EXPECT_NEAR(rising.p_peak_pa, 0.5 * p0, 1e-6 * p0);
  EXPECT_FALSE(rising.peak_passed);
}

// θ_fit, the least-squares exponential over the decay to p_peak/e: exact for an exponential
// (ln p is linear in t, so the fit reproduces θ to round-off), and robust where the first
// crossing is not: the same decay with a ripple of ±2.5 % (period θ/7, as the r–z probes' post-
// shock ripple near the axis) at eight phases moves the crossing by up to 3.3 % of θ and the fit
// by at most 0.7 % (both computed beforehand for these phases; bounds 2 % and 1 %).
TEST(FreeField, DecayFitIsExactForAnExponentialAndRobustToARipple) {
  const double theta = 1e-3, dt = theta / 200;
  std::vector<double> ts, ps;
  for (int i = 0; i < 800; ++i) ts.push_back(i * dt), ps.push_back(1e8 * std::exp(-i * dt / theta));
  const PulseMetrics exact = measurePulse(ts, ps);
  EXPECT_NEAR(exact.theta_fit_s, theta, theta * 1e-9);
  double worst_cross = 0.0, worst_fit = 0.0;
  for (int k = 0; k < 8; ++k) {
    const double phase = k * std::numbers::pi / 4;
    for (int i = 0; i < 800; ++i)
      ps[i] = 1e8 * std::exp(-ts[i] / theta) *
              (1.0 + 0.025 * std::sin(2.0 * std::numbers::pi * ts[i] / (theta / 7) + phase));
    const PulseMetrics m = measurePulse(ts, ps);
    worst_cross = std::max(worst_cross, std::abs(m.theta_s / theta - 1.0));
    worst_fit = std::max(worst_fit, std::abs(m.theta_fit_s / theta - 1.0));
  }
  EXPECT_GT(worst_cross, 0.02);
  EXPECT_LT(worst_fit, 0.01);
  // No decay to p_peak/e: no fit either.
  ps.assign(ts.size(), 1e8);
  ps[0] = 0.0;
  EXPECT_TRUE(std::isnan(measurePulse(ts, ps).theta_fit_s));
}

// The published constants: at W^(1/3)/R = 1 Cole gives P_m = 52.4 MPa, θ = 0.084 W^(1/3) ms
// (Geers & Hunter 2002); Zamyshlyayev at W = 1 kg, R = 0.5 m (R/R0 = 9.43, first branch):
// 44.1·2^1.5 = 124.73 MPa and θ = 0.45·0.053·9.434^0.45 ms = 0.0655 ms.
TEST(FreeField, EmpiricalFormulas) {
  const EmpiricalPulse c = cole(1.0, 1.0);
  EXPECT_NEAR(c.p_m_pa, 52.4e6, 1.0);
  EXPECT_NEAR(c.theta_s, 0.084e-3, 1e-12);
  const EmpiricalPulse z = zamyshlyayev(1.0, 0.5);
  EXPECT_NEAR(z.r_over_r0, 0.5 / 0.053, 1e-9);
  EXPECT_NEAR(z.p_m_pa, 124.73e6, 0.01e6);
  EXPECT_NEAR(z.theta_s, 0.0655e-3, 0.0005e-3);
  EXPECT_TRUE(z.in_range);
  // The paper's convention, W = 51.2 kg (line charge per metre) at 1.5 m: R/R0 = 7.62.
  EXPECT_NEAR(zamyshlyayev(51.2, 1.5).r_over_r0, 7.62, 0.01);
  EXPECT_DOUBLE_EQ(empiricalPressure(c, 1e-3, 0.5e-3), 0.0);
  EXPECT_NEAR(empiricalPressure(c, 1e-3, 1e-3 + c.theta_s), c.p_m_pa / std::exp(1.0), 1e-3);
}

// Paper §2.2: a TNT charge of radius 0.1 m "has a weight of 51.2 kg" — π·0.1²·1630 kg per metre
// (tolerance: the paper's three significant figures).
TEST(FreeField, LineChargeMass) {
  EXPECT_NEAR(lineChargeMassPerLength(0.1, 1630.0), 51.2, 0.05);
  EXPECT_TRUE(std::isnan(lineChargeReference(1.0).p_peak_programmed_pa));
}

// ---------------------------------------------------------------------------------------------
// [analysis] in case files

std::string hullCase(const std::string& analysis) {
  return R"(
[case]
end_time = "1 ms"
[numerics]
dx = "20 mm"
symmetry = ["x=0"]
[materials.steel]
preset = "steel"
[materials.water]
preset = "water"
[[bodies]]
name = "hull"
material = "steel"
shape = "annulus"
outer_radius = "3.56 m"
thickness = "60 mm"
[[bodies]]
name = "water"
material = "water"
shape = "annulus"
outer_radius = "4 m"
inner_radius = "3.56 m"
)" + analysis;
}

TEST(AnalysisTable, DefaultsFromTheScene) {
  const Scene s = parseCase(hullCase(""), "c.toml");
  ASSERT_EQ(s.analysis.shell_bodies.size(), 1u);  // the steel annulus, not the water
  EXPECT_EQ(s.analysis.shell_bodies[0], 0);
  EXPECT_TRUE(s.analysis.deflection_points.empty());
  EXPECT_DOUBLE_EQ(s.analysis.sigma_a_pa, 355e6);
  EXPECT_DOUBLE_EQ(s.analysis.sigma_b_pa, 600e6);
  const Scene t = parseCase(hullCase(R"(
[analysis]
shells = ["hull"]
points = [{name = "B", position = [-0.3285, -3.504]}]
plastic_strain_threshold = 0.01
sigma_A = "300 MPa"
)"),
                            "c.toml");
  ASSERT_EQ(t.analysis.deflection_points.size(), 1u);
  EXPECT_EQ(t.analysis.deflection_points[0].name, "B");
  EXPECT_DOUBLE_EQ(t.analysis.plastic_strain_threshold, 0.01);
  EXPECT_DOUBLE_EQ(t.analysis.sigma_a_pa, 300e6);
}

TEST(AnalysisTable, BadInputsNameTheKey) {
  struct Bad {
    std::string table, key;
  };
  const std::vector<Bad> bad = {
      {"[analysis]\nshells = [\"hul\"]\n", "analysis.shells[0]"},
      {"[analysis]\nshells = [\"water\"]\n", "analysis.shells[0]"},
      {"[analysis]\npoints = [{name = \"A\", position = [0.0, 0.0]}]\n",
       "analysis.points[0].position"},
      {"[analysis]\nsigma_B = \"300 MPa\"\n", "analysis.sigma_B"},
      {"[analysis]\nbond_distance = 5\n", "analysis.bond_distance"},
      {"[analysis]\nplastic_strain_threshold = 2\n", "analysis.plastic_strain_threshold"},
      {"[analysis]\nthreshold = 2\n", "analysis.threshold"},
      // Plates on the axis are an r–z notion.
      {"[analysis]\nplates = [\"hull\"]\n", "analysis.plates"},
  };
  for (const Bad& b : bad) {
    try {
      parseCase(hullCase(b.table), "c.toml");
      ADD_FAILURE() << "accepted: " << b.table;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), b.key) << e.what();
      EXPECT_GT(e.line(), 0) << e.what();
    }
  }
  // r–z: what is not a plate on the axis, and a body both shell and plate.
  const std::vector<Bad> bad_rz = {
      {"[analysis]\nplates = [\"charge\"]\n", "analysis.plates[0]"},
      {"[analysis]\nplates = [\"plat\"]\n", "analysis.plates[0]"},
      {"[analysis]\nplates = [\"plate\", \"plate\"]\n", "analysis.plates[1]"},
      {"[analysis]\nshells = [\"bar\"]\nplates = [\"bar\"]\n", "analysis.plates[0]"},
      {"[analysis]\nplates = \"plate\"\n", "analysis.plates"},
  };
  for (const Bad& b : bad_rz) {
    try {
      parseCase(plateCase(b.table), "c.toml");
      ADD_FAILURE() << "accepted: " << b.table;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), b.key) << e.what();
      EXPECT_GT(e.line(), 0) << e.what();
    }
  }
}

// The 3D shell metrics on a quarter pipe at rest (a hull segment along z, charge below it,
// mirror planes x = 0 and z = 0): with every particle in place the dish and the areas are zero;
// then a patch is pushed inward, strained and partly failed by hand, and each metric is checked
// against what was done: the dish is the largest inward push, the areas Σ V/t over the patch
// times the 4 images, the failed extents those of the failed patch with its mirror images.
TEST(Damage3d, QuarterPipeMetricsAreWhatWasDoneToIt) {
  Scene sc;
  sc.source_file = "pipe.toml";
  sc.numerics.geometry = GeometryKind::ThreeD;
  sc.numerics.dx_m = 0.01;
  sc.numerics.symmetry = {SymmetryPlane{0, 0.0, false}, SymmetryPlane{2, 0.0, true}};
  Material steel;
  steel.strength = StrengthModel::Elastic;
  steel.shear_modulus_pa = 80e9;
  sc.materials = {steel};
  Body hull;
  hull.name = "hull";
  Shape pipe;
  pipe.kind = Shape::Kind::Cylinder;
  pipe.radius_m = 1.0, pipe.inner_radius_m = 0.96, pipe.axis = 2;
  pipe.axis_min_m = -0.3, pipe.axis_max_m = 0.3;
  hull.add = {pipe};
  Shape trim;
  trim.kind = Shape::Kind::Sphere;
  trim.center_m = Vec3(0, -1.05, 0), trim.radius_m = 0.3;
  hull.within = {trim};
  hull.lattice = Body::Lattice::Polar;
  sc.bodies = {hull};
  sc.detonation.mode = Detonation::Mode::Programmed;
  sc.detonation.point_m = Vec3(0, -1.05, 0);
  const ParticleLattice3 lat = buildParticles3d(sc);
  Particles<3> P;
  P.resize(lat.size());
  P.n_real = lat.size();
  for (std::size_t i = 0; i < lat.size(); ++i) {
    P.x[i] = P.x0[i] = lat.position_m[i];
    P.body[i] = 0, P.id[i] = static_cast<int>(i), P.failed[i] = 0, P.eps_p[i] = 0.0;
    P.rho[i] = 7800.0, P.m[i] = 7800.0 * lat.volume_m3[i];
  }
  DamageTracker3d d(sc, P);
  ASSERT_TRUE(d.active());
  d.observe(0.0, P);
  // The patch: within 0.1 m of the bottom (x0 = (0, -0.98, z)) around and along.
  double pushed = 0.0, patch_area = 0.0, failed_area = 0.0, max_arc = 0.0, max_z = 0.0;
  for (std::size_t i = 0; i < P.n_real; ++i) {
    const double arc = 0.98 * std::atan2(-P.x0[i].x(), -P.x0[i].y());  // ≥ 0 on x ≤ 0
    const double z = P.x0[i].z();
    if (arc > 0.1 || z > 0.1) continue;
    const double push = 0.02 * (1.0 - arc / 0.1) * (1.0 - z / 0.1);
    const Vec3 radial = Vec3(P.x0[i].x(), P.x0[i].y(), 0.0).normalized();
    P.x[i] = P.x0[i] - push * radial;
    pushed = std::max(pushed, push);
    P.eps_p[i] = 0.05;
    patch_area += lat.volume_m3[i] / 0.04;
    if (arc < 0.05 && z < 0.05) {
      P.failed[i] = 1;
      failed_area += lat.volume_m3[i] / 0.04;
      max_arc = std::max(max_arc, arc), max_z = std::max(max_z, z);
    }
  }
  d.observe(1e-5, P);
  const auto& s = d.series();
  ASSERT_EQ(s.size(), 5u);
  for (const auto& m : s) EXPECT_EQ(m.values[0], 0.0) << m.column;
  // The deepest push among the non-failed particles (the failed ones are excluded; the deepest
  // intact one is just outside the failed corner): within one particle's share of the ramp.
  EXPECT_LE(s[0].values[1], pushed + 1e-15);
  EXPECT_GT(s[0].values[1], 0.02 * (1.0 - 0.06 / 0.1));
  EXPECT_NEAR(s[1].values[1], 4.0 * (patch_area - failed_area), 1e-12);
  EXPECT_NEAR(s[2].values[1], 4.0 * failed_area, 1e-12);
  // Extents with the mirror images: twice the farthest failed particle's arc (mid-wall radius
  // 0.98 m) and z, both mirrored.
  EXPECT_NEAR(s[3].values[1], 2.0 * max_arc, 1e-9);
  EXPECT_NEAR(s[4].values[1], 2.0 * max_z, 1e-12);
  EXPECT_GT(s[2].values[1], 0.0);
}

}  // namespace
}  // namespace undex::analysis
