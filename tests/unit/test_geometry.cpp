// Shapes, lattices, fill levels and the particle counts of the paper's scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <numeric>

#include "case/case_file.hpp"
#include "core/error.hpp"
#include "geometry/fill_level.hpp"
#include "geometry/lattice.hpp"
#include "geometry/lattice3d.hpp"

#ifndef UNDEX_SOURCE_DIR
#error "define UNDEX_SOURCE_DIR (the repository root) for the test"
#endif

namespace undex {
namespace {

constexpr double kPi = std::numbers::pi;

Shape disk(Vec2 c, double r) {
  Shape s;
  s.kind = Shape::Kind::Disk;
  s.center_m = xyz(c);
  s.radius_m = r;
  return s;
}
Shape annulus(Vec2 c, double r_in, double r_out) {
  Shape s = disk(c, r_out);
  s.kind = Shape::Kind::Annulus;
  s.inner_radius_m = r_in;
  return s;
}
Shape rectangle(Vec2 lo, Vec2 hi) {
  Shape s;
  s.kind = Shape::Kind::Rectangle;
  s.min_m = xyz(lo);
  s.max_m = xyz(hi);
  return s;
}

// A one-material scene with the given bodies (material 0 for all).
Scene sceneOf(std::vector<Body> bodies, double dx, bool half = false) {
  Scene sc;
  sc.source_file = "test.toml";
  sc.materials.push_back(Material{});
  sc.numerics.dx_m = dx;
  if (half) sc.numerics.symmetry.push_back(SymmetryPlane{0, 0.0});
  sc.bodies = std::move(bodies);
  return sc;
}
Body bodyOf(const std::string& name, Shape s, int line = 1) {
  Body b;
  b.name = name;
  b.add.push_back(s);
  b.case_line = line;
  return b;
}
double totalArea(const ParticleLattice& p) {
  return std::accumulate(p.area_m2.begin(), p.area_m2.end(), 0.0);
}

TEST(Shapes, HalfOpenMembershipAndBounds) {
  const Shape a = annulus(Vec2(0, 0), 1.0, 2.0);
  EXPECT_TRUE(a.contains(Vec2(1.0, 0.0)));   // r = r_in belongs to the annulus
  EXPECT_FALSE(a.contains(Vec2(2.0, 0.0)));  // r = r_out does not
  EXPECT_FALSE(a.contains(Vec2(0.5, 0.0)));
  const Shape d = disk(Vec2(2.0, 0.0), 0.5);
  EXPECT_TRUE(d.contains(Vec2(2.4, 0.0)));
  EXPECT_FALSE(d.contains(Vec2(2.5, 0.0)));
  const Shape r = rectangle(Vec2(-1, -1), Vec2(1, 2));
  EXPECT_TRUE(r.contains(Vec2(-1, -1)));
  EXPECT_FALSE(r.contains(Vec2(1, 0)));
  Vec2 lo, hi;
  a.bounds(lo, hi);
  EXPECT_EQ(lo, Vec2(-2, -2));
  EXPECT_EQ(hi, Vec2(2, 2));
  r.bounds(lo, hi);
  EXPECT_EQ(lo, Vec2(-1, -1));
  EXPECT_EQ(hi, Vec2(1, 2));
}

TEST(Shapes, BodySubtractAndFillLevel) {
  Body b = bodyOf("w", annulus(Vec2::Zero(), 1.0, 2.0));
  b.subtract.push_back(disk(Vec2(0, -1.5), 0.2));
  b.fill_below_y_m = 0.5;
  EXPECT_TRUE(b.contains(Vec2(-1.5, 0.0)));
  EXPECT_FALSE(b.contains(Vec2(0, -1.5)));  // subtracted
  EXPECT_FALSE(b.contains(Vec2(0, 1.5)));   // above the fill level
  EXPECT_TRUE(b.contains(Vec2(-1.4, 0.4)));
}

// `within` keeps only the part inside every trim shape; the lattice area is the intersection's.
TEST(Shapes, WithinTrimsToIntersection) {
  Body b = bodyOf("w", disk(Vec2::Zero(), 1.0));
  b.within.push_back(disk(Vec2(1.0, 0.0), 1.0));
  EXPECT_TRUE(b.contains(Vec2(0.5, 0.0)));
  EXPECT_FALSE(b.contains(Vec2(-0.5, 0.0)));  // in the body, outside the trim disk
  EXPECT_FALSE(b.contains(Vec2(1.5, 0.0)));   // in the trim disk, outside the body
  // Lens of two unit disks a distance 1 apart: 2π/3 − √3/2.
  const double lens = 2.0 * kPi / 3.0 - std::sqrt(3.0) / 2.0, dx = 0.01;
  const ParticleLattice p = buildParticles(sceneOf({b}, dx));
  EXPECT_NEAR(totalArea(p), lens, 0.005 * lens);  // boundary staircase, ≥ 100 spacings across
  EXPECT_NEAR(static_cast<double>(estimateParticleCount(sceneOf({b}, dx)).particles),
              lens / (dx * dx), 0.01 * lens / (dx * dx));
}

// Square-lattice counts equal area / dx² within 0.5 % (boundary staircase; the shapes are ≥ 100
// spacings across) for a disk, an annulus and a rectangle.
TEST(Lattice, SquareCountsMatchArea) {
  const double dx = 0.01;
  struct Case {
    Shape s;
    double area;
  } cases[] = {
      {disk(Vec2(0.123, -0.456), 0.6), kPi * 0.36},
      {annulus(Vec2(0.01, 0.02), 0.5, 0.8), kPi * (0.64 - 0.25)},
      {rectangle(Vec2(-0.5, -0.3), Vec2(0.7, 0.4)), 1.2 * 0.7},
  };
  for (const auto& c : cases) {
    const ParticleLattice p = buildParticles(sceneOf({bodyOf("b", c.s)}, dx));
    const double expected = c.area / (dx * dx);
    EXPECT_NEAR(static_cast<double>(p.size()), expected, 0.005 * expected);
    EXPECT_NEAR(totalArea(p), c.area, 0.005 * c.area);
    EXPECT_NEAR(
        static_cast<double>(estimateParticleCount(sceneOf({bodyOf("b", c.s)}, dx)).particles),
        expected, 0.01 * expected);
  }
}

TEST(Lattice, HalfModelKeepsOnlyNegativeXAtHalfOffsets) {
  const double dx = 0.01;
  const Shape d = disk(Vec2::Zero(), 0.5);
  const ParticleLattice full = buildParticles(sceneOf({bodyOf("b", d)}, dx));
  const ParticleLattice half = buildParticles(sceneOf({bodyOf("b", d)}, dx, true));
  EXPECT_EQ(2 * half.size(), full.size());  // the plane falls midway between columns
  double max_x = -1e9;
  for (const Vec2& p : half.position_m) max_x = std::max(max_x, p.x());
  EXPECT_NEAR(max_x, -0.5 * dx, 1e-12);
  // Points at (i + ½) dx.
  for (const Vec2& p : half.position_m) {
    EXPECT_NEAR(std::fmod(std::abs(p.x()) / dx, 1.0), 0.5, 1e-9);
    EXPECT_NEAR(std::fmod(std::abs(p.y()) / dx, 1.0), 0.5, 1e-9);
  }
  // Symmetry plane away from the origin: the lattice follows it.
  Scene sc = sceneOf({bodyOf("b", d)}, dx, true);
  sc.numerics.symmetry[0].offset_m = 0.1234;
  const ParticleLattice off = buildParticles(sc);
  max_x = -1e9;
  for (const Vec2& p : off.position_m) max_x = std::max(max_x, p.x());
  EXPECT_NEAR(max_x, 0.1234 - 0.5 * dx, 1e-12);
}

TEST(Lattice, PolarRingsSumToAnnulusArea) {
  const double dx = 0.005;
  Body shell = bodyOf("shell", annulus(Vec2::Zero(), 3.5, 3.528));
  shell.lattice = Body::Lattice::Polar;
  const double area = kPi * (3.528 * 3.528 - 3.5 * 3.5);
  const ParticleLattice full = buildParticles(sceneOf({shell}, dx));
  EXPECT_NEAR(totalArea(full), area, 0.01 * area);
  EXPECT_NEAR(totalArea(full), area, 1e-9 * area);  // midpoint rule is exact here
  const ParticleLattice half = buildParticles(sceneOf({shell}, dx, true));
  EXPECT_EQ(2 * half.size(), full.size());
  EXPECT_NEAR(totalArea(half), 0.5 * area, 0.01 * area);
  for (const Vec2& p : half.position_m) {
    EXPECT_LT(p.x(), 0.0);
    const double r = p.norm();
    EXPECT_GT(r, 3.5);
    EXPECT_LT(r, 3.528);
  }
  // 28 mm at 5 mm: round(5.6) = 6 rings, each ≈ 2πr/dx particles.
  EXPECT_NEAR(static_cast<double>(full.size()), 6 * 2 * kPi * 3.514 / dx, 12.0);
  // A polar disk too.
  Body charge = bodyOf("charge", disk(Vec2(0.0, -3.628), 0.1));
  charge.lattice = Body::Lattice::Polar;
  const ParticleLattice c = buildParticles(sceneOf({charge}, dx, true));
  EXPECT_NEAR(totalArea(c), 0.5 * kPi * 0.01, 1e-9);
}

TEST(Lattice, InitialVelocityMaterialAndBodyIndices) {
  Scene sc =
      sceneOf({bodyOf("a", disk(Vec2(-1, 0), 0.1)), bodyOf("b", disk(Vec2(1, 0), 0.1))}, 0.01);
  sc.materials.push_back(Material{});
  sc.bodies[1].material = 1;
  sc.bodies[1].initial_velocity_m_s = Vec3(0, 100, 0);
  const ParticleLattice p = buildParticles(sc);
  ASSERT_EQ(p.material.size(), p.size());
  ASSERT_EQ(p.velocity_m_s.size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.material[i], p.body[i]);
    EXPECT_EQ(p.velocity_m_s[i], p.body[i] == 1 ? Vec2(0, 100) : Vec2(0, 0));
    EXPECT_EQ(p.position_m[i].x() > 0, p.body[i] == 1);
  }
}

TEST(Lattice, OverlapIsInputErrorOnLaterBody) {
  Scene sc = sceneOf({bodyOf("water", disk(Vec2::Zero(), 0.5), 10),
                      bodyOf("charge", disk(Vec2(0.0, -0.2), 0.1), 17)},
                     0.01);
  try {
    buildParticles(sc);
    FAIL() << "overlap not detected";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "test.toml");
    EXPECT_EQ(e.line(), 17);
    EXPECT_EQ(e.key(), "bodies[1]");
    EXPECT_NE(std::string(e.what()).find("bodies 'water' and 'charge' overlap near ("),
              std::string::npos)
        << e.what();
  }
  // Subtracting the charge resolves it.
  sc.bodies[0].subtract.push_back(sc.bodies[1].add[0]);
  EXPECT_NO_THROW(buildParticles(sc));
  // A polar body overlapping a square one.
  sc.bodies[0].subtract.clear();
  sc.bodies[1].lattice = Body::Lattice::Polar;
  EXPECT_THROW(buildParticles(sc), InputError);
}

TEST(Lattice, UnderResolvedBodyNamesCountAcross) {
  Scene sc = sceneOf({bodyOf("shell", annulus(Vec2::Zero(), 1.0, 1.012), 23)}, 0.005);
  try {
    buildParticles(sc);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 23);
    EXPECT_EQ(e.key(), "bodies[0]");
    EXPECT_NE(std::string(e.what()).find("only 2.40 particles across"), std::string::npos)
        << e.what();
  }
  sc.bodies[0].add[0] = disk(Vec2::Zero(), 0.007);  // 2.8 across
  EXPECT_THROW(buildParticles(sc), InputError);
}

TEST(Lattice, BodyOnDiscardedSideIsInputError) {
  Scene sc = sceneOf({bodyOf("a", disk(Vec2(-1, 0), 0.1)), bodyOf("b", disk(Vec2(1, 0), 0.1), 9)},
                     0.01, true);
  try {
    buildParticles(sc);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 9);
    EXPECT_NE(std::string(e.what()).find("no particles"), std::string::npos);
  }
}

TEST(FillLevel, FractionsOfTheInterlayer) {
  const double ri = 3.528, ro = 4.3;
  const double total = kPi * (ro * ro - ri * ri);
  EXPECT_DOUBLE_EQ(fillLevelForFraction(ri, ro, 0.0), -ro);
  EXPECT_DOUBLE_EQ(fillLevelForFraction(ri, ro, 1.0), ro);
  EXPECT_NEAR(fillLevelForFraction(ri, ro, 0.5), 0.0, 1e-9);
  double prev = -ro;
  for (double f : {0.1, 0.25, 0.5, 0.75, 0.9}) {
    const double y = fillLevelForFraction(ri, ro, f);
    EXPECT_GT(y, prev);
    prev = y;
    EXPECT_NEAR(annulusAreaBelow(ri, ro, y), f * total, 1e-9 * total);
  }
  // The numbers written in cases/double_hull_{25,50,75}.toml.
  const double y25 = fillLevelForFraction(ri, ro, 0.25);
  const double y75 = fillLevelForFraction(ri, ro, 0.75);
  std::printf("interlayer fill levels: 25%% y = %.6f m, 50%% y = %.6f m, 75%% y = %.6f m\n", y25,
              fillLevelForFraction(ri, ro, 0.5), y75);
  EXPECT_NEAR(y25, -2.763017, 5e-7);
  EXPECT_NEAR(y75, 2.763017, 5e-7);
  // Segment formula against a direct count: the half disk below y = 0.
  EXPECT_NEAR(diskAreaBelow(2.0, 0.0), 2.0 * kPi, 1e-12);
  EXPECT_NEAR(diskAreaBelow(2.0, -2.5), 0.0, 1e-12);
  EXPECT_NEAR(diskAreaBelow(2.0, 2.5), 4.0 * kPi, 1e-12);
}

TEST(FillLevel, LatticeParticlesBelowLevelMatchFraction) {
  const double ri = 3.528, ro = 4.3, dx = 0.02;
  for (double f : {0.25, 0.5, 0.75}) {
    Body w = bodyOf("inter", annulus(Vec2::Zero(), ri, ro));
    w.fill_below_y_m = fillLevelForFraction(ri, ro, f);
    const ParticleLattice half = buildParticles(sceneOf({w}, dx, true));
    const double expected = f * 0.5 * kPi * (ro * ro - ri * ri);
    EXPECT_NEAR(totalArea(half), expected, 0.01 * expected) << f;
  }
}

// Area of the intersection of two disks of radii a and b whose centres are d apart (the lens).
double lensArea(double a, double b, double d) {
  if (d >= a + b) return 0.0;
  if (d <= std::abs(a - b)) return kPi * std::min(a, b) * std::min(a, b);
  const double ca = (d * d + a * a - b * b) / (2.0 * d * a);
  const double cb = (d * d + b * b - a * a) / (2.0 * d * b);
  return a * a * std::acos(ca) + b * b * std::acos(cb) -
         0.5 * std::sqrt((-d + a + b) * (d + a - b) * (d - a + b) * (d + a + b));
}

const std::vector<SymmetryPlane> kHalf = {SymmetryPlane{0, 0.0}};  // x = 0, x < 0 kept

// The chord integral of a body's region against exact areas: an annulus below levels (segment
// formula), the paper's interlayer trimmed to a disk about the charge (lens formulas), a
// rectangle less a disk, the kept sides of an x and a y plane.
TEST(FillLevel, AreaProfileMatchesExactAreas) {
  const double ri = 3.528, ro = 4.3;
  const Body gap = bodyOf("gap", annulus(Vec2::Zero(), ri, ro));
  const BodyAreaProfile full(gap, {}), half(gap, kHalf);
  EXPECT_NEAR(full.total(), kPi * (ro * ro - ri * ri), 1e-6);
  EXPECT_NEAR(half.total(), 0.5 * kPi * (ro * ro - ri * ri), 1e-6);
  for (double y : {-4.2, -3.6, -2.0, 0.0, 1.3, 3.9}) {
    EXPECT_NEAR(full.areaBelow(y), annulusAreaBelow(ri, ro, y), 2e-6) << y;
    EXPECT_NEAR(half.areaBelow(y), 0.5 * annulusAreaBelow(ri, ro, y), 2e-6) << y;
  }
  // The paper's double hull: the interlayer within 3 m of the charge at (0, −4.418).
  Body trimmed = gap;
  trimmed.within.push_back(disk(Vec2(0.0, -4.418), 3.0));
  const double lens = lensArea(3.0, ro, 4.418) - lensArea(3.0, ri, 4.418);
  EXPECT_NEAR(BodyAreaProfile(trimmed, {}).total(), lens, 1e-6);
  EXPECT_NEAR(BodyAreaProfile(trimmed, kHalf).total(), 0.5 * lens, 1e-6);
  // Holes and a plane y = c (kept below).
  Body plate = bodyOf("plate", rectangle(Vec2(-1.0, -0.5), Vec2(2.0, 0.5)));
  plate.subtract.push_back(disk(Vec2(0.2, 0.1), 0.3));
  EXPECT_NEAR(BodyAreaProfile(plate, {}).total(), 3.0 - kPi * 0.09, 1e-6);
  const std::vector<SymmetryPlane> below = {SymmetryPlane{1, -2.0}};
  EXPECT_NEAR(BodyAreaProfile(gap, below).total(), annulusAreaBelow(ri, ro, -2.0), 2e-6);
}

// fill = {reading = "whole_gap"}: the level of fillLevelForFraction, shifted by the annulus
// centre; the trims do not change it.
TEST(FillLevel, WholeGapReadingIsTheAnnulusLevel) {
  Body b = bodyOf("gap", annulus(Vec2(0.3, -1.0), 3.528, 4.3));
  b.within.push_back(disk(Vec2(0.3, -5.418), 3.0));
  b.fill = Body::Fill{Body::Fill::Reading::WholeGap, 0.25};
  applyFill(b, kHalf);
  ASSERT_TRUE(b.fill_below_y_m.has_value());
  EXPECT_NEAR(*b.fill_below_y_m, -1.0 - 2.763017, 5e-7);
  EXPECT_DOUBLE_EQ(b.add[0].radius_m, 4.3);  // the shape is kept
}

// fill = {reading = "modelled"}: the level holds the fraction of the modelled area. Exact where the
// modelled region is itself an annulus below a level; the paper's trimmed interlayer against a
// count of lattice particles.
TEST(FillLevel, ModelledReadingHoldsFractionOfTrimmedArea) {
  const double ri = 3.528, ro = 4.3;
  for (double f : {0.25, 0.5, 0.75}) {
    // A concentric trim disk of radius 4.0: the modelled region is the annulus 3.528–4.0.
    Body c = bodyOf("gap", annulus(Vec2::Zero(), ri, ro));
    c.within.push_back(disk(Vec2::Zero(), 4.0));
    c.fill = Body::Fill{Body::Fill::Reading::Modelled, f};
    applyFill(c, kHalf);
    EXPECT_NEAR(*c.fill_below_y_m, fillLevelForFraction(ri, 4.0, f), 1e-5) << f;
    // A trim rectangle below y = −2: the modelled region is the annulus below −2.
    Body r = bodyOf("gap", annulus(Vec2::Zero(), ri, ro));
    r.within.push_back(rectangle(Vec2(-5.0, -5.0), Vec2(5.0, -2.0)));
    r.fill = Body::Fill{Body::Fill::Reading::Modelled, f};
    applyFill(r, {});
    EXPECT_NEAR(annulusAreaBelow(ri, ro, *r.fill_below_y_m), f * annulusAreaBelow(ri, ro, -2.0),
                1e-5)
        << f;
  }
  // The paper's interlayer trimmed to 3 m about the charge, half model, square lattice at 2 mm
  // (the region is 386 spacings across; the boundary staircase, as in SquareCountsMatchArea,
  // stays within 0.5 %): the particles below the level hold the fraction of the trimmed area.
  const double lens = 0.5 * (lensArea(3.0, ro, 4.418) - lensArea(3.0, ri, 4.418));
  double previous = -ro;
  for (double f : {0.25, 0.5, 0.75}) {
    Body b = bodyOf("inter", annulus(Vec2::Zero(), ri, ro));
    b.within.push_back(disk(Vec2(0.0, -4.418), 3.0));
    b.fill = Body::Fill{Body::Fill::Reading::Modelled, f};
    applyFill(b, kHalf);
    EXPECT_GT(*b.fill_below_y_m, previous);
    previous = *b.fill_below_y_m;
    // The same level in the full model (the trim is symmetric about x = 0).
    Body full = bodyOf("inter", annulus(Vec2::Zero(), ri, ro));
    full.within = b.within;
    full.fill = b.fill;
    applyFill(full, {});
    EXPECT_NEAR(*full.fill_below_y_m, *b.fill_below_y_m, 1e-5);
    const double dx = 0.002;
    const ParticleLattice p = buildParticles(sceneOf({b}, dx, true));
    // The lattice rows at (j + ½) dx below the level stand for the strips up to the row edge
    // above it, y_q = ceil(level/dx − ½) dx; the rest of the difference is the staircase along
    // the circles (measured: 2e-5 of the area).
    const double y_q = std::ceil(*b.fill_below_y_m / dx - 0.5) * dx;
    Body region = b;
    region.fill_below_y_m.reset();
    const BodyAreaProfile profile(region, kHalf);
    EXPECT_NEAR(profile.areaBelow(*b.fill_below_y_m), f * lens, 1e-6);
    EXPECT_NEAR(totalArea(p), profile.areaBelow(y_q), 2e-4 * f * lens) << f;
    EXPECT_NEAR(totalArea(p), f * lens, 0.005 * f * lens) << f;
    std::printf(
        "modelled fill %.0f %%: level y = %.4f m; lattice %.5f, exact %.5f at the row edge, %.5f "
        "of %.5f m^2 at the level (half model)\n",
        100 * f, *b.fill_below_y_m, totalArea(p), profile.areaBelow(y_q), f * lens, lens);
  }
  // A fraction of 1 keeps the whole modelled region.
  Body all = bodyOf("inter", annulus(Vec2::Zero(), ri, ro));
  all.within.push_back(disk(Vec2(0.0, -4.418), 3.0));
  all.fill = Body::Fill{Body::Fill::Reading::Modelled, 1.0};
  applyFill(all, kHalf);
  EXPECT_NEAR(totalArea(buildParticles(sceneOf({all}, 0.002, true))), lens, 0.005 * lens);
}

// fill = {reading = "layer_inner" | "layer_outer"}: an annulus of the fraction of the thickness
// against the inner / outer radius; exact ring areas, and the paper's trimmed interlayer against
// the lens formulas, on the square and the polar lattice.
TEST(FillLevel, LayerReadingsAreAnnuliOfPartOfTheThickness) {
  const double ri = 3.528, ro = 4.3, t = ro - ri;
  for (double f : {0.25, 0.5, 0.75, 1.0}) {
    Body in = bodyOf("in", annulus(Vec2::Zero(), ri, ro));
    in.fill = Body::Fill{Body::Fill::Reading::LayerInner, f};
    applyFill(in, kHalf);
    EXPECT_DOUBLE_EQ(in.add[0].inner_radius_m, ri);
    EXPECT_NEAR(in.add[0].radius_m, ri + f * t, 1e-12);
    EXPECT_FALSE(in.fill_below_y_m.has_value());
    Body out = bodyOf("out", annulus(Vec2::Zero(), ri, ro));
    out.fill = Body::Fill{Body::Fill::Reading::LayerOuter, f};
    applyFill(out, kHalf);
    EXPECT_NEAR(out.add[0].inner_radius_m, ro - f * t, 1e-12);
    EXPECT_DOUBLE_EQ(out.add[0].radius_m, ro);
    EXPECT_DOUBLE_EQ(out.fill->annulus_inner_m, ri);
    // Whole rings, polar lattice: their areas sum to the ring area exactly.
    in.lattice = Body::Lattice::Polar;
    EXPECT_NEAR(totalArea(buildParticles(sceneOf({in}, 0.02, true))),
                0.5 * kPi * ((ri + f * t) * (ri + f * t) - ri * ri), 1e-9);
    // Trimmed to 3 m about the charge, square lattice at 2 mm (≥ 96 spacings across).
    for (Body* b : {&in, &out}) {
      b->lattice = Body::Lattice::Square;
      b->within = {disk(Vec2(0.0, -4.418), 3.0)};
      const double a = b->add[0].inner_radius_m, c = b->add[0].radius_m;
      const double exact = 0.5 * (lensArea(3.0, c, 4.418) - lensArea(3.0, a, 4.418));
      EXPECT_NEAR(BodyAreaProfile(*b, kHalf).total(), exact, 1e-6);
      EXPECT_NEAR(totalArea(buildParticles(sceneOf({*b}, 0.002, true))), exact, 0.005 * exact)
          << b->name << " " << f;
    }
  }
}

// Particle counts of the paper's half models at dx = 5 mm, printed against the paper's.
TEST(Lattice, PaperSceneParticleCounts) {
  struct Row {
    const char* file;
    long paper;
  } rows[] = {{"single_hull.toml", 689119},
              {"double_hull_0.toml", 603247},
              {"double_hull_100.toml", 698725}};
  for (const Row& row : rows) {
    const auto t0 = std::chrono::steady_clock::now();
    const Scene sc = loadCase(std::string(UNDEX_SOURCE_DIR) + "/cases/" + row.file);
    ASSERT_DOUBLE_EQ(sc.numerics.dx_m, 0.005);
    const ParticleLattice p = buildParticles(sc);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const ParticleEstimate est = estimateParticleCount(sc);
    Scene coarse = sc;
    coarse.numerics.dx_m = 0.01;
    const ParticleEstimate est10 = estimateParticleCount(coarse);
    std::vector<long> per_body(sc.bodies.size(), 0);
    for (int b : p.body) ++per_body[static_cast<std::size_t>(b)];
    std::printf(
        "%-22s dx 5 mm: %8zu particles (estimate %lld, %.0f MB at 600 B); paper %ld; "
        "ratio %.3f; at dx 10 mm ~%lld (%.3f of paper); built in %.2f s\n",
        row.file, p.size(), est.particles, est.bytes / 1e6, row.paper,
        static_cast<double>(p.size()) / row.paper, est10.particles,
        static_cast<double>(est10.particles) / row.paper, secs);
    for (std::size_t b = 0; b < sc.bodies.size(); ++b)
      std::printf("    %-18s %8ld\n", sc.bodies[b].name.c_str(), per_body[b]);
    EXPECT_NEAR(static_cast<double>(est.particles), static_cast<double>(p.size()),
                0.01 * static_cast<double>(p.size()));
    // Area conservation: the particles tile the half model's material area.
    double area = 0.0;
    for (double a : p.area_m2) area += a;
    EXPECT_NEAR(area, static_cast<double>(p.size()) * 25e-6, 0.01 * area);
  }
}

// --- 3D scenes (geometry/lattice3d) ---------------------------------------------------------

namespace {
Scene scene3d(std::vector<Body> bodies, double dx, std::vector<SymmetryPlane> planes = {}) {
  Scene sc = sceneOf(std::move(bodies), dx);
  sc.numerics.geometry = GeometryKind::ThreeD;
  sc.numerics.symmetry = std::move(planes);
  return sc;
}
Shape sphere(Vec3 c, double r, double r_in = 0.0) {
  Shape s;
  s.kind = Shape::Kind::Sphere;
  s.center_m = c, s.radius_m = r, s.inner_radius_m = r_in;
  return s;
}
Shape box(Vec3 lo, Vec3 hi) {
  Shape s;
  s.kind = Shape::Kind::Box;
  s.min_m = lo, s.max_m = hi;
  return s;
}
double volumeOf(const ParticleLattice3& lat) {
  double v = 0.0;
  for (double x : lat.volume_m3) v += x;
  return v;
}
}  // namespace

TEST(Lattice3d, BoxHoldsItsVolumeExactlyAndSpheresConverge) {
  const double dx = 0.01;
  // A box whose faces lie on the lattice's cell faces: (0.1 / dx)³ particles exactly.
  const ParticleLattice3 b =
      buildParticles3d(scene3d({bodyOf("b", box(Vec3(0, 0, 0), Vec3(0.1, 0.2, 0.05)))}, dx));
  EXPECT_EQ(b.size(), 10u * 20u * 5u);
  EXPECT_NEAR(volumeOf(b), 0.1 * 0.2 * 0.05, 1e-15);
  // A sphere of 10 dx radius: the lattice points inside it are its volume within 1.5 % (the
  // lattice-point count of a ball deviates from its volume by a fraction of the surface layer
  // 4πR² dx, i.e. of 3 dx/R = 30 %; 4224 points, +0.84 %, at this R); the estimate (sampled on
  // a coarser grid) within 5 % of the count.
  const double R = 0.1;
  const Scene s = scene3d({bodyOf("s", sphere(Vec3::Zero(), R))}, dx);
  const ParticleLattice3 full = buildParticles3d(s);
  const double exact = 4.0 / 3.0 * std::numbers::pi * R * R * R;
  EXPECT_NEAR(volumeOf(full) / exact, 1.0, 0.015);
  EXPECT_NEAR(estimateParticleCount3d(s).total / double(full.size()), 1.0, 0.05);
  // The octant model (three mirror planes through the centre; half offsets about each) holds
  // exactly an eighth of the full sphere's points, all on the kept side.
  const ParticleLattice3 oct = buildParticles3d(scene3d(
      {bodyOf("s", sphere(Vec3::Zero(), R))}, dx,
      {SymmetryPlane{0, 0.0, false}, SymmetryPlane{1, 0.0, false}, SymmetryPlane{2, 0.0, true}}));
  EXPECT_EQ(8 * oct.size(), full.size());
  for (const Vec3& p : oct.position_m) {
    EXPECT_LT(p.x(), 0.0);
    EXPECT_LT(p.y(), 0.0);
    EXPECT_GT(p.z(), 0.0);
  }
  // A spherical shell: the hollow sphere's points are the outer ball's minus the inner ball's.
  const ParticleLattice3 inner =
      buildParticles3d(scene3d({bodyOf("s", sphere(Vec3::Zero(), 0.05))}, dx));
  const ParticleLattice3 shell =
      buildParticles3d(scene3d({bodyOf("s", sphere(Vec3::Zero(), R, 0.05))}, dx));
  EXPECT_EQ(shell.size(), full.size() - inner.size());
}

TEST(Lattice3d, SlabBetweenTwoPlanesHasWholeLayersAtHalfOffsets) {
  const double dx = 0.01;
  const Scene s = scene3d({bodyOf("b", box(Vec3(-0.05, -0.05, -1), Vec3(0.05, 0.05, 1)))}, dx,
                          {SymmetryPlane{2, 0.0, true}, SymmetryPlane{2, 0.04, false}});
  const ParticleLattice3 lat = buildParticles3d(s);
  EXPECT_EQ(lat.size(), 10u * 10u * 4u);  // 4 layers between z = 0 and z = 0.04
  std::vector<double> zs;
  for (const Vec3& p : lat.position_m) zs.push_back(p.z());
  std::sort(zs.begin(), zs.end());
  EXPECT_NEAR(zs.front(), 0.005, 1e-15);
  EXPECT_NEAR(zs.back(), 0.035, 1e-15);
}

TEST(Lattice3d, OverlapAndEmptyBodiesAreInputErrors) {
  const double dx = 0.01;
  Scene s = scene3d({bodyOf("a", sphere(Vec3::Zero(), 0.05), 3),
                     bodyOf("b", box(Vec3(0, 0, 0), Vec3(0.1, 0.1, 0.1)), 7)},
                    dx);
  try {
    buildParticles3d(s);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 7);
    EXPECT_EQ(e.key(), "bodies[1]");
    EXPECT_NE(std::string(e.what()).find("overlap near ("), std::string::npos) << e.what();
  }
  // Entirely on the discarded side of z >= 0.
  Scene gone = scene3d({bodyOf("a", box(Vec3(0, 0, -0.1), Vec3(0.1, 0.1, -0.05)), 4)}, dx,
                       {SymmetryPlane{2, 0.0, true}});
  EXPECT_THROW(buildParticles3d(gone), InputError);
  // Under-resolved: a pipe wall 2 dx thick.
  Shape pipe;
  pipe.kind = Shape::Kind::Cylinder;
  pipe.radius_m = 0.1, pipe.inner_radius_m = 0.08, pipe.axis = 2, pipe.axis_min_m = 0.0,
  pipe.axis_max_m = 0.1;
  try {
    buildParticles3d(scene3d({bodyOf("p", pipe, 9)}, dx));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 9);
    EXPECT_NE(std::string(e.what()).find("pipe wall thickness"), std::string::npos) << e.what();
  }
}

TEST(Lattice3d, PolarPipeHoldsItsVolumeExactlyInLayersBetweenThePlanes) {
  // A pipe along z (r 0.10 … 0.13 m, z 0 … 0.1 m) as a half model (x <= 0) cut by z >= 0: the
  // rings' areas sum to the annulus exactly and the layers of spacing dx fill the span, so the
  // volume is exact to round-off; no particle lies on the mirror plane x = 0.
  const double dx = 0.01;
  Shape pipe;
  pipe.kind = Shape::Kind::Cylinder;
  pipe.radius_m = 0.13, pipe.inner_radius_m = 0.10, pipe.axis = 2;
  pipe.axis_min_m = -0.1, pipe.axis_max_m = 0.1;
  Body b = bodyOf("pipe", pipe);
  b.lattice = Body::Lattice::Polar;
  const ParticleLattice3 lat = buildParticles3d(
      scene3d({b}, dx, {SymmetryPlane{0, 0.0, false}, SymmetryPlane{2, 0.0, true}}));
  const double exact = 0.5 * std::numbers::pi * (0.13 * 0.13 - 0.10 * 0.10) * 0.1;
  EXPECT_NEAR(volumeOf(lat) / exact, 1.0, 1e-12);
  for (const Vec3& p : lat.position_m) {
    EXPECT_LT(p.x(), 0.0);
    EXPECT_GT(p.z(), 0.0);
    EXPECT_LT(p.z(), 0.1);
    const double r = std::hypot(p.x(), p.y());
    EXPECT_GT(r, 0.10);
    EXPECT_LT(r, 0.13);
  }
  // Three rings across the 30 mm wall, ten layers.
  std::vector<double> radii;
  for (const Vec3& p : lat.position_m) radii.push_back(std::round(std::hypot(p.x(), p.y()) * 1e9));
  std::sort(radii.begin(), radii.end());
  EXPECT_EQ(std::unique(radii.begin(), radii.end()) - radii.begin(), 3);
}

}  // namespace
}  // namespace undex
