// Fill levels of a partly filled annulus (the interlayer water of the double hull, paper Fig. 2)
// and the body key `fill` that asks for one (SCHEMA.md, [[bodies]] `fill`): a fraction of the
// whole gap or of the modelled (trimmed) part of it filled from the bottom, or a layer of part of
// the gap's thickness against its inner or outer wall.
#pragma once
#include <vector>

#include "case/scene.hpp"

namespace undex {

// Area of the disk of radius r (centred at the origin) below the line y = level:
// r² acos(−y/r) + y √(r² − y²), clamped to 0 below −r and πr² above r.
double diskAreaBelow(double r, double level);

// Area of the annulus r_in ≤ r < r_out below y = level.
double annulusAreaBelow(double r_in, double r_out, double level);

// The level y (relative to the annulus centre) below which lies `fraction` of the annulus area
// π(r_out² − r_in²). fraction ≤ 0 gives −r_out, fraction ≥ 1 gives r_out; in between the area
// below y increases strictly with y and the level is found by bisection to 1e-12 m. The same
// level holds for the half model (both halves are mirror images).
double fillLevelForFraction(double r_in, double r_out, double fraction);

// Length of the horizontal line at height y inside a body's region, its fill level left out:
// (∪ add) − (∪ subtract) ∩ (every `within` shape) ∩ the kept side of every plane in `planes`.
// Exact (each shape cuts the line in at most two intervals, combined as interval sets).
double bodyChordLength(const Body& body, const std::vector<SymmetryPlane>& planes, double y);

// The area of a body's region (as bodyChordLength, fill left out) below each height: the chord
// length integrated over `strips` horizontal strips of the region's height by the midpoint rule.
// The chord is smooth between a few heights and behaves as √(y − y₀) at the top and bottom of a
// circle, where the rule's error per end is about 0.08 √(2r) dy^1.5: below 1e-6 m² for the
// paper's interlayer with the default 65 536 strips (dy ≈ 0.1 mm).
class BodyAreaProfile {
 public:
  BodyAreaProfile(const Body& body, const std::vector<SymmetryPlane>& planes, int strips = 65536);
  double total() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
  double areaBelow(double level) const;
  // The lowest level with `fraction` (clamped to [0, 1]) of the total area below it; within a
  // strip the area is taken as linear in y (the chord at the strip's midpoint).
  double levelForFraction(double fraction) const;
  double bottom() const { return y0_; }
  double top() const { return y0_ + dy_ * static_cast<double>(chord_.size()); }

 private:
  double y0_ = 0.0, dy_ = 0.0;
  std::vector<double> chord_;       // chord length at each strip's midpoint
  std::vector<double> cumulative_;  // area below the top of strip k
};

// The interlayer fill of a body whose (single) add shape is an annulus; see SCHEMA.md, `fill`.
// Applies `body.fill` to the body: the bottom readings set fill_below_y_m (the level, absolute
// y), the layer readings replace the annulus radii by the layer's. `planes` are the scene's
// symmetry planes (the modelled reading's area is that of the kept side). Fractions in [0, 1];
// the caller checks the shape and the fraction.
void applyFill(Body& body, const std::vector<SymmetryPlane>& planes);

}  // namespace undex
