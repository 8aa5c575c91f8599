// Damage metrics of a shell under a contact explosion (paper §2.4, Fig. 7–11): crevasse K (the
// opening between the torn edges) and the lost-material length, deflection N at test points,
// plastic-zone radius H and the elastic / plastic / hydrodynamic partition. Pure functions of plain
// particle arrays, so they can be tested on synthetic sets; DamageTracker (damage_tracker.hpp)
// feeds them from the solver. The definitions are written out in README.md, "Damage metrics". SI
// units; lengths in m.
#pragma once
#include <optional>
#include <vector>

#include "core/types.hpp"

namespace undex::analysis {

// Maps a material (initial) position of shell material onto s, the signed distance along the
// shell's mid-surface from the contact point (the shell point closest to the charge centre).
struct ShellFrame {
  enum class Kind { Annulus, Plate };
  Kind kind = Kind::Annulus;
  // Annulus: centre, radii and the polar angle (atan2) of the contact direction about the centre.
  Vec2 center_m = Vec2::Zero();
  double r_inner_m = 0.0, r_outer_m = 0.0;
  double contact_angle_rad = 0.0;
  // Plate (rectangle): s = x0[along_axis] − contact_coord_m.
  int along_axis = 0;
  double contact_coord_m = 0.0;
  Vec2 contact_point_m = Vec2::Zero();

  // `charge_center` gives the contact direction (from the annulus centre, or projected onto the
  // plate's longer side).
  static ShellFrame annulus(const Vec2& center, double r_inner, double r_outer,
                            const Vec2& charge_center);
  static ShellFrame plate(const Vec2& min, const Vec2& max, const Vec2& charge_center);

  // Signed arc length at the mid-surface radius (annulus, in (−π r_mid, π r_mid]) or distance
  // along the plate, from the contact point [m].
  double along(const Vec2& x0) const;
  // Width of the bins along s: one particle spacing at the inner surface of an annulus (so that
  // every polar-lattice ring puts at least one particle in each bin), 2 % margin for the
  // ring counts rounded to multiples of 4 (src/geometry/lattice); dx for a plate.
  double binWidth(double dx) const;
};

// Shell material at one instant, one entry per particle.
struct ShellParticles {
  std::vector<Vec2> x;         // current position [m]
  std::vector<Vec2> x0;        // initial position [m]
  std::vector<int> failed;     // 1: failed (no shear, no tension)
  std::vector<double> eps_p;   // equivalent plastic strain
  std::vector<double> p_peak;  // highest pressure seen so far [Pa]
  std::size_t size() const { return x.size(); }
};

// A symmetry plane x[axis] = offset_m of a half (or quarter) model.
struct MirrorPlane {
  int axis = 0;
  double offset_m = 0.0;
};

// Connected components of the non-failed particles, two being bonded while |x_i − x_j| <
// bond_distance (current positions). Returns, per particle, whether it belongs to the largest
// component (the hull that still holds together); failed particles are never in it.
std::vector<char> intactMainBody(const ShellParticles& shell, double bond_distance_m);

// The hull that still holds, what crevasse() and opening() count as closed. A plate: every
// bonded piece that holds a non-failed particle of an end of the plate (initially within one bin
// width of it) not on a symmetry plane of `planes`, where a plate joins the structure round it:
// so a plate cut through is two pieces of hull with the opening between them, and a plug punched
// out of its middle is a fragment however large. An annulus, or a plate with nothing left at its
// held ends: intactMainBody.
std::vector<char> heldHull(const ShellFrame& frame, const ShellParticles& shell, double dx,
                           double bond_distance_m, const std::vector<MirrorPlane>& planes);

struct Crevasse {
  double open_length_m = 0.0;  // on the modelled part (half model: half the full model's)
  int open_bins = 0;
  int bins = 0;  // bins that hold shell material initially
};
// Lost-material length: bins the shell by s(x0) (width frame.binWidth(dx)); a bin is open when
// none of the particles initially in it belongs to heldHull: every one has failed or has been
// torn off with a fragment. The open length is the number of open bins × bin width, over the
// whole modelled shell (every crack).
Crevasse crevasse(const ShellFrame& frame, const ShellParticles& shell, double dx,
                  double bond_distance_m, const std::vector<MirrorPlane>& planes = {});

// The crevasse K as the opening of the hull: how far apart the torn edges are now.
struct Opening {
  // Distance between the two tips in the full model [m]; 0 when no bin is open; NaN when the
  // open run has no edge on either side, or runs off a free end of the shell (no opening to
  // measure: the shell is torn off there).
  double width_m = 0.0;
  bool open = false;  // an open run was found
  // The open run, as the s range [s_begin, s_end) of its bins [m].
  double s_begin_m = 0.0, s_end_m = 0.0;
  // Current positions of the two tips; a tip on the mirrored side is the image of a modelled
  // particle across the symmetry plane.
  Vec2 tip_a_m = Vec2::Zero(), tip_b_m = Vec2::Zero();
};
// K(t) · R: the width of the opening between the torn edges of the main bonded hull nearest
// the contact point, in the full model. Bins as crevasse() does (open: no particle of the bin in
// heldHull; bins holding no particle neither end nor extend a run). The open run is the
// run of open bins that contains the contact point or, if the bins next to it are closed, the
// first run outward (the nearest in |s|; on a tie, the s < 0 side). Beyond each end of the run
// lies an edge: the heldHull particles of the first closed bin. Where the run reaches an
// end of the modelled shell on a symmetry plane of `planes` that crosses the shell (normal to a
// plate's long side, or through an annulus's hole; some particle of the end bin within one bin
// width of it, initial positions), the edge on that side is the mirror image of the other edge,
// as in the full model. The bins of an annulus modelled over more than 3/4 of its circle wrap
// round (a full ring). The tips are the closest pair of edge particles, one on each edge, in
// current positions; width = their distance. So with the contact point on a plane (half model),
// width = 2 × the distance from the plane of the edge particle nearest it. Fragments (particles
// not in heldHull) are never edges, and only this one opening counts, not other cracks.
Opening opening(const ShellFrame& frame, const ShellParticles& shell, double dx,
                double bond_distance_m, const std::vector<MirrorPlane>& planes);

// Extent from the contact point of the run of bins, contiguous with the contact point, in which
// some particle has flag = 1: the largest |s| of the outer edge of such a run, on either side of
// the contact point [m]. Bins holding no particle neither end nor extend a run. 0 if the bins
// next to the contact point have no flagged particle.
double contiguousExtent(const ShellFrame& frame, const std::vector<Vec2>& x0,
                        const std::vector<char>& flag, double bin_width);

// Plastic-zone radius r (paper Fig. 7): contiguousExtent of eps_p > threshold [m].
double plasticZoneRadius(const ShellFrame& frame, const ShellParticles& shell, double dx,
                         double eps_threshold);

// Elastic / plastic / hydrodynamic partition (paper §2.4, Fig. 7) by the peak pressure p_H:
// section III (hydrodynamic, p_H ≥ σ_B) for |s| < r_B, section II (plastic, σ_A ≤ p_H < σ_B)
// for r_B ≤ |s| < r_A, section I (elastic) beyond r_A.
struct Partition {
  double r_a_m = 0.0;  // contiguousExtent of p_peak ≥ σ_A
  double r_b_m = 0.0;  // contiguousExtent of p_peak ≥ σ_B
};
Partition pressurePartition(const ShellFrame& frame, const ShellParticles& shell, double dx,
                            double sigma_a_pa, double sigma_b_pa);

// Mean displacement x − x0 of the particles whose initial position lies within `radius` of
// `point`. With a mirror plane x = mirror_x (half model), mirror images of the particles count
// too (x-component of their displacement reversed), as in the full model. If no particle is that
// near, the nearest particle (and its mirror image, if as near) is used. NaN for an empty set.
Vec2 meanDisplacement(const std::vector<Vec2>& x, const std::vector<Vec2>& x0, const Vec2& point,
                      double radius, std::optional<double> mirror_x);

// --- A plate on the axis of an axisymmetric (r–z) scene -----------------------------------------
// The plate is the rectangle r ∈ [0, R], z ∈ [z0, z1] of a body with strength, hit by a charge on
// the axis (x = r, y = z). Definitions (README "Damage metrics", plates):

// The plate's outer part: the component of bonded non-failed particles (as intactMainBody:
// current distance below bond_distance) that holds the most particles of the rim, those whose
// initial radius lies within one dx of the largest initial radius; on a tie, or with no rim
// particle left, the larger component. Per particle: whether it belongs to that part.
std::vector<char> plateOuterPart(const ShellParticles& plate, double dx, double bond_distance_m);

struct PlateMetrics {
  // Radius of the opening at the centre [m]: 0 while the centre is closed, that is while some
  // particle of the outer part started within one dx of the axis (r0 < dx: the lattice's first
  // column, r0 = dx/2); else the smallest current radius of the outer part's particles (the
  // narrowest point of the hole through the thickness). NaN when nothing of the outer part is
  // left.
  double hole_radius_m = 0.0;
  bool open = false;
  // Axial deflection at the centre [m], positive away from the charge: the mean z − z0 of the
  // outer part's particles whose current radius is below hole_radius + 2 dx (with the centre
  // closed: the particles within 2 dx of the axis, over the whole thickness: the mid-surface's
  // displacement there; with a hole: the material at its edge). NaN when there are none.
  double deflection_m = 0.0;
  // Plastic-zone radius [m]: as H, the outer edge (in initial radius, bins of width dx from the
  // axis) of the run of bins, starting at the axis, in each of which some particle has
  // equivalent plastic strain above the threshold; failed particles count where they started.
  // 0 when the bin at the axis has none.
  double plastic_radius_m = 0.0;
  double failed_fraction = 0.0;
};
// `away` is +1 when the plate lies on the +z side of the charge, −1 on the −z side.
PlateMetrics plateMetrics(const ShellParticles& plate, double dx, double bond_distance_m,
                          double eps_threshold, double away);

}  // namespace undex::analysis
