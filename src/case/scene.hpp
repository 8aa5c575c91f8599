// A scene as described by a case file, validated: materials, bodies built from shapes, detonation,
// probes, numerics and outputs. Plain data; src/case/case_file parses TOML into it and
// src/geometry turns bodies into particles. SI units throughout.
#pragma once
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "materials/material.hpp"

namespace undex {

// A shape of the case file. Points are 3D throughout (z = 0 in the plane scenes): the plane
// shapes (disk, annulus, rectangle) test x and y only, the solid ones (sphere, box, cylinder) all
// three.
struct Shape {
  enum class Kind { Disk, Annulus, Rectangle, Sphere, Box, Cylinder };
  Kind kind = Kind::Disk;
  Vec3 center_m = Vec3::Zero();  // disk, annulus, sphere; cylinder: a point on its axis
  double radius_m = 0.0;         // disk, sphere, cylinder; annulus outer radius
  // Annulus; sphere and cylinder: > 0 makes a spherical shell or a pipe (r_in ≤ r < r_out).
  double inner_radius_m = 0.0;
  Vec3 min_m = Vec3::Zero(), max_m = Vec3::Zero();  // rectangle (x, y), box
  int axis = 2;                               // cylinder: the axis it runs along (0 x ... 2 z)
  double axis_min_m = 0.0, axis_max_m = 0.0;  // cylinder: its extent along that axis
  bool isSolid() const {
    return kind == Kind::Sphere || kind == Kind::Box || kind == Kind::Cylinder;
  }
  bool contains(const Vec3& p) const;
  bool contains(const Vec2& p) const { return contains(Vec3(p.x(), p.y(), 0.0)); }
  // Axis-aligned bounds, for domain checks (z = 0 for the plane shapes).
  void bounds(Vec3& lo, Vec3& hi) const;
  void bounds(Vec2& lo, Vec2& hi) const {
    Vec3 l, h;
    bounds(l, h);
    lo = l.head<2>(), hi = h.head<2>();
  }
};

struct Body {
  std::string name;
  int material = 0;             // index into Scene::materials
  std::vector<Shape> add;       // union of these...
  std::vector<Shape> subtract;  // ...minus these
  // ...and inside every one of these: the domain trimmed to what the waves reach in the simulated
  // time ("model no more than a scene needs"; e.g. water within c·t_end of the charge).
  std::vector<Shape> within;
  // "Fill to level" (paper Fig. 2, interlayer water): keep only the part below y = fill_level_y.
  std::optional<double> fill_below_y_m;
  // The case key `fill` (SCHEMA.md; geometry/fill_level.hpp applyFill): a fraction of an annulus
  // and how it is read, as given. What it does is already applied when the scene is parsed: the
  // bottom readings set fill_below_y_m, the layer readings the annulus radii of add[0].
  struct Fill {
    // WholeGap: that fraction of the whole annulus area, filled from the bottom. Modelled: of the
    // area actually modelled (the annulus after subtract, within and the symmetry planes), from
    // the bottom. LayerInner / LayerOuter: a layer of that fraction of the annulus thickness, all
    // around, against its inner / outer radius.
    enum class Reading { WholeGap, Modelled, LayerInner, LayerOuter };
    Reading reading = Reading::WholeGap;
    double fraction = 1.0;
    double annulus_inner_m = 0.0, annulus_outer_m = 0.0;  // the annulus before a layer reading
  };
  std::optional<Fill> fill;
  Vec3 initial_velocity_m_s = Vec3::Zero();
  // Square: the scene-wide lattice of spacing dx. Polar: concentric rings about the centre of each
  // disk/annulus in `add` (smooth shells; src/geometry/lattice).
  enum class Lattice { Square, Polar };
  Lattice lattice = Lattice::Square;
  int case_line = 0;  // where it was defined, for messages
  bool contains(const Vec3& p) const;
  bool contains(const Vec2& p) const { return contains(Vec3(p.x(), p.y(), 0.0)); }
};

struct Detonation {
  enum class Mode { None, Programmed, Instantaneous };
  Mode mode = Mode::None;
  Vec3 point_m = Vec3::Zero();  // z = 0 in the plane scenes
  // Programmed burn (Wilkins 1969; AUTODYN/LS-DYNA "programmed burn"): a particle lights at
  // t_L = |x − x_d| / D and its burn fraction rises linearly over `burn_width_h` smoothing lengths.
  double burn_width_h = 1.5;
};

struct Probe {
  std::string name;
  Vec3 position_m = Vec3::Zero();  // z = 0 in the plane scenes
  // "pressure" samples the field at a fixed point (SPH interpolation); "displacement" tracks the
  // material particle nearest the point at t = 0 (deflection at points A and B).
  std::string quantity = "pressure";
  int case_line = 0;
};

enum class KernelKind { CubicSpline, WendlandC2 };
// Continuity equation: the paper's Eq. 6 (dρ_i/dt = m_i Σ v_ij·∇W), the paper's Eq. 3 before its
// equal-volume step (dρ_i/dt = ρ_i Σ V_j v_ij·∇W), or the standard dρ_i/dt = Σ m_j v_ij·∇W.
enum class DensityForm { PaperOwnMass, PaperVolume, StandardSumMj };
// Arithmetic of the pair loop (the solver's other arithmetic, the state and its integration are
// double either way): float32 halves the pair working set (about 100 B per particle less) and its
// memory traffic; `undex study speed-accuracy` charts what it costs in accuracy.
enum class PairPrecision { Float64, Float32 };
// The pair loop's code: one pair at a time (scalar), or batches of pairs in the vector units
// (sph/pair_batch.hpp); both give the same bits in 1D, plane strain and r–z, and agree to round-off
// in 3D. Auto (the default) takes the vector loop, which has every setting's physics (the
// conjugate solid gradients too): usesVectorPairLoop below.
enum class PairKernel { Auto, Scalar, Vector };
// The stress divergence between two particles that both carry strength (sph/solid_stress.hpp):
// the SPH pair form of the rest of the solver (kernel), or the energy-conjugate force of a
// consistent velocity gradient, exact for linear fields (linear: Bonet & Lok 1999's corrected
// kernel gradient) or for quadratic ones (quadratic: a least-squares fit on the second-order
// Taylor basis), which is what lets a plate a few particles thick bend as a plate.
enum class SolidGradient { Kernel, Linear, Quadratic };
// The time-step bound of a conjugate solid gradient's particles (PairRates::scatterRates): from
// the row sum of their gradient weights alone (RowSum), or also from the two-hop sum of the
// elastic operator GᵀG where that allows a longer step (TwoHop; README, "The time step").
enum class SolidDtBound { RowSum, TwoHop };

struct SymmetryPlane {
  int axis = 0;  // 0: plane x = offset (normal along x); 1: plane y = offset; 2 (3D): z = offset
  double offset_m = 0.0;
  // The kept side: coordinate ≤ offset (the case file's planes: the half model keeps x < 0), or
  // ≥ offset (the r–z axis: r ≥ 0).
  bool keep_upper = false;
  bool keeps(double coord) const { return keep_upper ? coord >= offset_m : coord <= offset_m; }
  // Clip the interval [lo, hi] of this plane's axis to the kept side.
  void clip(double& lo, double& hi) const {
    if (keep_upper)
      lo = std::max(lo, offset_m);
    else
      hi = std::min(hi, offset_m);
  }
};

// What the model stands for (sph/geometry.hpp): a plane-strain section of unit depth (the
// paper's), the r–z half-plane of an axisymmetric scene (x = r ≥ 0, y = z), or a 3D volume.
enum class GeometryKind { PlaneStrain, Axisymmetric, ThreeD };

// r–z: the axial force of a ring farther than 2h from the axis (sph/geometry.hpp, ringRates).
// Compatible: the ring sum that keeps the rings' axial momentum exact; AreaWeighted: the pair
// loop's area-mass force with the analytic S_rz/(ρr), as within 2h of the axis (Petschek &
// Libersky 1993). The energy is exact in both.
enum class AxialForce { Compatible, AreaWeighted };

struct Numerics {
  GeometryKind geometry = GeometryKind::PlaneStrain;
  AxialForce rz_axial_force = AxialForce::Compatible;
  double dx_m = 0.01;
  int dx_case_line = 0;  // for messages about the particle count
  double h_over_dx = 1.3;
  KernelKind kernel = KernelKind::CubicSpline;
  DensityForm density = DensityForm::PaperOwnMass;
  PairPrecision pair_precision = PairPrecision::Float64;
  PairKernel pair_kernel = PairKernel::Auto;
  // Materials with strength: the velocity gradient normalised by M_i = −Σ (w_i/V_i) x_ij ⊗ ∇W
  // (Randles & Libersky 1996), exact for linear fields at free surfaces. Off by default (the
  // paper's scheme); `undex study stability --only shell` charts what it does to a thin plate.
  bool gradient_correction = false;
  // Kernel here (the paper's scheme, what a scene built in code gets); a case file's default is
  // Quadratic with solid_kernel Wendland C2 wherever a material has strength, in plane strain
  // and 3D (case_file.cpp, settleSolidGradient).
  SolidGradient solid_gradient = SolidGradient::Kernel;
  // With solid_gradient ≠ kernel: the kernel of the pairs of two strong particles of one material
  // (their fit's weight, their artificial viscosity and stress), whatever `kernel` the rest of the
  // scene uses. Wendland C2 bends a plate 4 particles thick within 4.7 % of beam theory, the cubic
  // spline within 5.0 % (sph/solid_stress.hpp). Empty: `kernel` (solidKernel below).
  std::optional<KernelKind> solid_kernel = std::nullopt;
  SolidDtBound solid_dt_bound = SolidDtBound::RowSum;
  // Pair stress: each particle's own (false) or the Hu & Adams (2006) density-weighted average.
  bool density_weighted_stress = true;
  double av_alpha = 1.0, av_beta = 2.0;  // Monaghan artificial viscosity
  double artificial_stress_eps = 0.3;    // Monaghan (2000) ε; exponent n below
  double artificial_stress_n = 4.0;
  double cfl = 0.3;
  double end_time_s = 1e-4;
  long max_steps = 100000000;
  double adaptive_h_max_ratio = 2.0;  // h ≤ ratio · h0
  double min_density_ratio = 1e-3;    // ρ ≥ ratio · ρ0 of the material (expanding products)
  double dt_floor_s = 1e-13;          // below this the run is stopped as a blow-up
  // Total energy (kinetic + internal incl. the explosive's chemical energy) may drift this far
  // from its start before the run is stopped as unstable: stable runs drift 3e-5 … 7e-4, an
  // over-large CFL factor can run on to the end with several % (undex study stability).
  double energy_drift_limit = 0.01;
  std::vector<SymmetryPlane> symmetry;
  int sort_interval = 20;  // steps between cell re-sorts of the particle arrays
  // MPI: the regions are cut again when the most loaded rank carries more than this multiple of
  // the mean load (cost weights, Simulation::costWeight); otherwise particles only migrate.
  double rebalance_imbalance = 1.1;
  // Skip cell pairs whose particles are all quiescent: every velocity component ≤ tol·c0 and every
  // stress component ≤ tol·ρ0c0² of the particle's material (c0 its sound speed at ρ0, e0): water
  // no wave has reached. Exactly-zero pairs contribute nothing; the SPH stencil spreads a front's
  // exponentially small precursor by 2h per evaluation, so without a tolerance all water is
  // "moving" after a few hundred steps. Relative to each material's own scale, so that it holds in
  // any units (a Sod tube at p = 1 is not quiescent). Dropped terms: of relative size tol.
  bool skip_quiescent = true;
  double quiescent_tolerance = 1e-9;  // water: 1.6e-6 m/s, 2.7 Pa
  // With skip_quiescent, in one process: a fluid particle at exact rest that no pair reaches is
  // dormant, and its predictor, EOS, gather, scatter and corrector are skipped (PairRates::
  // evaluate). The same bits either way; false computes every particle (for comparison).
  bool skip_dormant = true;
  int threads = 0;  // 0: OpenMP default
};

// Whether the pair loop runs batched in the vector units (numerics.pair_kernel): "auto" and
// "vector" take it.
inline bool usesVectorPairLoop(const Numerics& num) {
  return num.pair_kernel != PairKernel::Scalar;
}

// The kernel of the strong pairs under a conjugate solid gradient (Numerics::solid_kernel).
inline KernelKind solidKernel(const Numerics& num) {
  return num.solid_kernel.value_or(num.kernel);
}

struct RenderRegion {
  enum class Kind { Circle, Rectangle };
  Kind kind = Kind::Circle;
  Vec2 center_m = Vec2::Zero();
  double radius_m = 1.0;
  Vec2 min_m = Vec2::Zero(), max_m = Vec2::Zero();
};

struct Outputs {
  double interval_s = 1e-5;
  // Probes are sampled every probe_interval_s of simulated time (the first step at or after each
  // multiple, as the outputs); 0: after every solver step (the default: a shock's rise at a
  // pressure probe is shorter than an output interval).
  double probe_interval_s = 0.0;
  // r–z only: besides the half-plane series, a revolved 3D series with each ring as this many
  // points about the axis (render/poly_data.hpp revolveAboutAxis); 0: none.
  int revolve_sectors = 0;
  bool vtp = true;
  // The .vtp arrays' compressor (render::VtpCompression): zlib, which every VTK reader decodes,
  // or LZ4, faster to write and 1.5 times the size (SCHEMA.md, [output]).
  enum class Compression { ZLib, LZ4 };
  Compression vtp_compression = Compression::ZLib;
  bool frames = true;
  bool mirror_full_model = false;
  // 3D: the frames show the particles whose centres lie within one spacing dx of this plane,
  // seen along its normal (z = c: x to the right, y up; y = c: x right, z up; x = c: y right, z
  // up); the regions below are in those two coordinates.
  struct CutPlane {
    int axis = 2;  // 0: x = offset, 1: y = offset, 2: z = offset
    double offset_m = 0.0;
  };
  CutPlane cut;
  RenderRegion pressure_region;
  double pressure_range_pa[2] = {0.0, 2.0e9};
  RenderRegion strain_region;
  double strain_range[2] = {0.0, 0.5};
  int image_px = 800;
  std::vector<double> montage_times_s;
};

// Where particles may go. A particle outside stops the run as a blow-up (runaway particles are
// the usual first sign of an unstable run). Either the box given in the case file (every body must
// lie inside it) or the bounding box of the initial particles grown by `margin_m` on every side.
struct Domain {
  bool given = false;                               // [numerics] domain = {min, max}
  Vec3 min_m = Vec3::Zero(), max_m = Vec3::Zero();  // z = 0 in the plane scenes
  double margin_m = -1.0;  // < 0: the larger side of the initial bounding box
  int case_line = 0;
};

// When the run writes output/<case>/checkpoint.h5 (besides on SIGINT/SIGTERM); 0 = never.
struct CheckpointSettings {
  double every_wall_s = 600.0;  // wall-clock seconds
  double every_sim_s = 0.0;     // simulated seconds
};

// Damage metrics (src/analysis/damage.hpp; README "Damage metrics"): which bodies are shells, the
// deflection test points and the thresholds. Case table [analysis]; every key has a default
// derived from the scene (src/case/case_file.cpp, SCHEMA.md).
struct AnalysisSettings {
  // Shell bodies (indices into Scene::bodies). Default: every annulus or rectangle body whose
  // material has strength (the steel hulls / plate), but for the plates below.
  std::vector<int> shell_bodies;
  // Axisymmetric scenes: plates on the axis (rectangles r ∈ [0, R] of a material with strength),
  // measured by hole radius, deflection on the axis and plastic-zone radius
  // (analysis::plateMetrics). Default: every such rectangle wider (in r) than thick that is not
  // listed in `shells`; those are then not default shells. Plane strain: none.
  std::vector<int> plate_bodies;
  struct Point {
    std::string name;
    Vec2 position_m = Vec2::Zero();
  };
  // Deflection points. Default: the scene's displacement probes (points A, B of paper Fig. 1).
  std::vector<Point> deflection_points;
  // Equivalent plastic strain above which shell material counts as plastically deformed (H).
  // 0.2 %: the conventional offset-yield strain.
  double plastic_strain_threshold = 2e-3;
  // Elastic limit and ultimate strength of the hull steel (paper §2.4): the peak pressure p_H a
  // shell particle has seen is compared with them for the elastic/plastic/hydrodynamic partition.
  double sigma_a_pa = 355e6;
  double sigma_b_pa = 600e6;
  // Two non-failed shell particles are bonded while their distance is below this many dx.
  double bond_distance_dx = 1.5;
};

struct Scene {
  std::string name;
  std::string source_file;  // path of the case file ("<built-in>" for the default scene)
  std::string source_text;  // its text, for checkpoints
  std::vector<Material> materials;
  std::vector<Body> bodies;
  Detonation detonation;
  std::vector<Probe> probes;
  Numerics numerics;
  Outputs outputs;
  Domain domain;
  CheckpointSettings checkpoint;
  double charge_radius_m = 0.1;  // for normalised damage metrics (K, N, H)
  AnalysisSettings analysis;
};

}  // namespace undex
