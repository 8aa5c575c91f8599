// Fill levels of a partly filled annulus (the interlayer water of the double hull, paper Fig. 2:
// the interlayer is filled from the bottom).
#pragma once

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

}  // namespace undex
