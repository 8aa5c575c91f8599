// See problems.hpp. The set-ups and error measures are those of the verification tests; their
// reasoning (why h/dx = 2, how L1 is weighted, where plateaus are read) is in those tests.
#include "verification/problems.hpp"

#include <chrono>
#include <cmath>
#include <functional>
#include <numbers>

#include "analysis/free_field.hpp"
#include "case/case_file.hpp"
#include "case/presets.hpp"
#include "core/error.hpp"
#include "geometry/lattice.hpp"
#include "sph/scene_setup.hpp"
#include "verification/exact/riemann.hpp"
#include "verification/exact/shock.hpp"
#include "verification/spherical_charge.hpp"
#include "verification/tube1d.hpp"

namespace undex::verification {
namespace {

using Clock = std::chrono::steady_clock;

// Runs `sim` to t_end and fills the cost and energy fields of `r` (SolverError: blew_up).
// energy_scale: the drift's denominator where E_0 itself is ~0 (a box whose energy is all in
// the elastic state the EOS holds, not in e or v). With `observe`, it is called after every
// `every_s` of simulated time (0: after every step); with `stop`, the run ends early once it
// returns true.
template <class Sim>
bool advance(Sim& sim, double t_end, ProblemResult& r, double energy_scale = 0.0,
             const std::function<void()>& observe = {}, double every_s = 0.0,
             const std::function<bool()>& stop = {}) {
  const double E0 = sim.energy().total();
  const auto t0 = Clock::now();
  try {
    if (!observe) sim.advanceTo(t_end);
    while (observe && sim.time() < t_end * (1.0 - 1e-12) && !(stop && stop())) {
      if (every_s > 0.0)
        sim.advanceTo(std::min(sim.time() + every_s, t_end));
      else
        sim.step();
      observe();
    }
  } catch (const SolverError&) {
    r.blew_up = true;
  }
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.steps = sim.stepCount();
  r.particles = sim.particles().n_real;
  if (!r.blew_up)
    r.energy_drift = (sim.energy().total() - E0) / std::max(std::abs(E0), energy_scale);
  return !r.blew_up;
}

}  // namespace

Method caseMethod() {
  Method m;
  m.name = "case";
  m.h_over_dx = 1.3;
  return m;
}

void Method::applyTo(Numerics& num) const {
  num.kernel = kernel;
  num.density = density;
  num.density_weighted_stress = density_weighted_stress;
  num.cfl = cfl;
  num.h_over_dx = h_over_dx;
  num.pair_precision = pair_precision;
}

Material gas(const char* name, double gamma, double p_inf) {
  Material m;
  m.name = name;
  if (p_inf == 0.0)
    m.eos = eos::IdealGas{gamma};
  else
    m.eos = eos::StiffenedGas{gamma, p_inf};
  m.adaptive_h = true;  // gases expand and compress by large factors
  return m;
}

double specificEnergy(double gamma, double p_inf, double rho, double p) {
  return (p + gamma * p_inf) / ((gamma - 1.0) * rho);
}

ProblemResult sodTube(int cells_per_unit, const Method& method) {
  std::vector<Material> mats = {gas("left", 1.4), gas("right", 1.4)};
  for (Material& m : mats) m.adaptive_h = method.adaptive_h;
  Numerics num;
  num.dx_m = 1.0 / cells_per_unit;
  method.applyTo(num);
  num.adaptive_h_max_ratio = 4.0;
  num.symmetry = {{0, -0.8}, {0, 0.8}};
  auto init = layTube({{-0.8, 0.0, 0, 1.0, specificEnergy(1.4, 0, 1.0, 1.0), 0.0},
                       {0.0, 0.8, 1, 0.125, specificEnergy(1.4, 0, 0.125, 0.1), 0.0}},
                      num.dx_m);
  ProblemResult res;
  Simulation<1> sim(mats, num, init);
  if (!advance(sim, 0.2, res)) return res;
  const auto exact = exact::solveRiemann({1.0, 0.0, 1.0, 1.4}, {0.125, 0.0, 0.1, 1.4});
  const Profile pr = profileOf(sim);
  // L1 as an integral: each particle weighted by half the distance between its neighbours; the
  // exact solution sampled at the particle positions at the solver's actual time.
  const double x_contact = exact.u_star * sim.time();
  const double band = 0.01;
  double err = 0.0, err_band = 0.0;
  for (std::size_t k = 1; k + 1 < pr.x.size(); ++k) {
    if (std::abs(pr.x[k]) >= 0.5) continue;
    const double w = 0.5 * (pr.x[k + 1] - pr.x[k - 1]);
    const double e = w * std::abs(pr.rho[k] - exact.sample(pr.x[k] / sim.time()).rho);
    (std::abs(pr.x[k] - x_contact) < band ? err_band : err) += e;
  }
  res.error = err;
  res.band_error = err_band;
  return res;
}

ProblemResult waterGasTube(int cells_per_unit, const Method& method, double gas_density) {
  std::vector<Material> mats = {gas("water", 4.4, 6e8), gas("air", 1.4)};
  for (Material& m : mats) m.adaptive_h = method.adaptive_h;
  Numerics num;
  num.dx_m = 1.0 / cells_per_unit;
  method.applyTo(num);
  num.adaptive_h_max_ratio = 4.0;
  num.symmetry = {{0, -1.0}, {0, 1.0}};
  auto init = layTube({{-1.0, 0.0, 0, 1000.0, specificEnergy(4.4, 6e8, 1000.0, 1e9), 0.0},
                       {0.0, 1.0, 1, gas_density, specificEnergy(1.4, 0, gas_density, 1e5), 0.0}},
                      num.dx_m);
  ProblemResult res;
  Simulation<1> sim(mats, num, init);
  if (!advance(sim, 2.0e-4, res)) return res;
  const auto exact =
      exact::solveRiemann({1000.0, 0.0, 1e9, 4.4, 6e8}, {gas_density, 0.0, 1e5, 1.4, 0.0});
  const Profile pr = profileOf(sim);
  double sum = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < pr.x.size(); ++k)
    if (pr.mat[k] == 1 && pr.rho[k] > 2.0 * gas_density) sum += pr.p[k], ++count;
  res.error = count > 0 ? (sum / count - exact.p_star) / exact.p_star : NAN;
  // Interpenetration: water particles right of the leftmost gas particle (the interface must
  // stay a clean line; blown-off gas or injected water both show here).
  double x_gas = INFINITY;
  for (std::size_t k = 0; k < pr.x.size(); ++k)
    if (pr.mat[k] == 1) x_gas = std::min(x_gas, pr.x[k]);
  for (std::size_t k = 0; k < pr.x.size(); ++k)
    res.interpenetrated += pr.mat[k] == 0 && pr.x[k] > x_gas;
  return res;
}

ProblemResult cjProductsIntoWater(double dx_m, const Method& method) {
  Material tnt = materialPreset("tnt");
  tnt.adaptive_h = method.adaptive_h;
  const Material water = materialPreset("water");
  const auto& jwl = std::get<eos::Jwl>(tnt.eos);
  const auto exact = exact::detonationIntoMaterial(jwl, std::get<eos::MieGruneisen>(water.eos));
  Numerics num;
  num.dx_m = dx_m;
  method.applyTo(num);
  auto init = layTube({{-0.05, 0.0, 0, exact.cj.rho, exact.cj.e, exact.cj.u},
                       {0.0, 0.05, 1, water.density0_kg_m3, water.e0_J_kg, 0.0}},
                      num.dx_m);
  DetonationSetup<1> det;
  det.mode = Detonation::Mode::Instantaneous;
  ProblemResult res;
  Simulation<1> sim({tnt, water}, num, init, det);
  if (!advance(sim, 4e-6, res)) return res;
  const Profile pr = profileOf(sim);
  const double x_c = exact.contact.u * sim.time();
  double sw = 0;
  int nw = 0;
  for (std::size_t k = 0; k < pr.x.size(); ++k)
    if (pr.mat[k] == 1 && pr.x[k] > x_c + 0.002 && pr.x[k] < x_c + 0.008) sw += pr.p[k], ++nw;
  res.error = nw > 0 ? (sw / nw - exact.contact.p) / exact.contact.p : NAN;
  return res;
}

namespace {
// A case file's scene at spacing dx with the method's choices (the explosive's adaptive h too).
Scene caseWithMethod(const std::string& case_path, double dx_m, const Method& method) {
  Scene scene = loadCase(case_path);
  scene.numerics.dx_m = dx_m;
  method.applyTo(scene.numerics);
  for (Material& m : scene.materials)
    if (m.explosive) m.adaptive_h = method.adaptive_h;
  return scene;
}
}  // namespace

ProblemResult freeFieldLineCharge(const std::string& case_path, double dx_m, const Method& method,
                                  double end_time_s) {
  Scene scene = caseWithMethod(case_path, dx_m, method);
  const analysis::LineCharge charge = analysis::lineChargeOf(scene);
  struct Point {
    Vec2 x;
    double ref, peak = 0.0;
  };
  std::vector<Point> points;
  for (const Probe& p : scene.probes)
    if (p.quantity == "pressure") {
      const double r = (xy(p.position_m) - charge.center_m).norm();
      points.push_back({xy(p.position_m), analysis::lineChargeReference(r).p_peak_programmed_pa});
    }
  ProblemResult res;
  Simulation<2> sim = makeSimulation(scene, buildParticles(scene));
  const auto sample = [&] {
    for (Point& p : points) p.peak = std::max(p.peak, sim.samplePressure(p.x));
  };
  if (!advance(sim, end_time_s, res, 0.0, sample, 2e-6)) return res;
  double sum = 0.0;
  for (const Point& p : points) sum += std::abs(p.peak - p.ref) / p.ref;
  res.error = points.empty() ? NAN : sum / double(points.size());
  if (!points.empty()) res.band_error = (points[0].peak - points[0].ref) / points[0].ref;
  return res;
}

SphericalFreeFieldResult freeFieldSphericalCharge(const std::string& case_path, double dx_m,
                                                  const Method& method, double end_time_s,
                                                  double max_probe_radius_m, double water_radius_m,
                                                  double sample_every_s) {
  Scene scene = caseWithMethod(case_path, dx_m, method);
  if (end_time_s <= 0.0) end_time_s = scene.numerics.end_time_s;
  const analysis::LineCharge charge = analysis::lineChargeOf(scene);  // the disk: a sphere in r–z
  SphericalFreeFieldResult out;
  out.charge_radius_m = charge.radius_m;
  out.charge_mass_kg = sphereMass(charge.radius_m, charge.density_kg_m3);
  const auto reference = [&](double r) {
    return tabulatedSphericalChargeReference(out.charge_mass_kg, r);
  };
  if (water_radius_m > 0.0)
    for (Body& b : scene.bodies)
      if (!scene.materials[static_cast<std::size_t>(b.material)].explosive) {
        Shape s;
        s.kind = Shape::Kind::Disk;
        s.center_m = xyz(charge.center_m);
        s.radius_m = water_radius_m;
        b.within.push_back(s);
      }
  for (const Probe& p : scene.probes) {
    if (p.quantity != "pressure") continue;
    const double r = (xy(p.position_m) - charge.center_m).norm();
    if (r > max_probe_radius_m) continue;
    SphericalFreeFieldProbe q;
    q.name = p.name;
    q.position_m = xy(p.position_m);
    q.r_m = r;
    const SphericalPulse ref = reference(std::round(r * 1e3) / 1e3);
    q.ref_p_peak_pa = ref.p_peak_pa;
    q.ref_t_arrival_s = ref.t_arrival_s;
    q.ref_theta_s = ref.theta_s;
    q.ref_theta_fit_s = ref.theta_fit_s;
    const analysis::EmpiricalPulse c = analysis::cole(out.charge_mass_kg, r);
    const analysis::EmpiricalPulse z = analysis::zamyshlyayev(out.charge_mass_kg, r);
    q.cole_p_pa = c.p_m_pa, q.cole_theta_s = c.theta_s;
    q.zam_p_pa = z.p_m_pa, q.zam_theta_s = z.theta_s;
    out.probes.push_back(std::move(q));
  }
  Simulation<2> sim = makeSimulation(scene, buildParticles(scene));
  const auto sample = [&] {
    for (SphericalFreeFieldProbe& q : out.probes) {
      q.t_s.push_back(sim.time());
      q.p_pa.push_back(sim.samplePressure(q.position_m));
    }
  };
  if (!advance(sim, end_time_s, out.run, 0.0, sample, std::min(sample_every_s, 2e-6))) return out;
  double sum = 0.0;
  for (SphericalFreeFieldProbe& q : out.probes) {
    const analysis::PulseMetrics m = analysis::measurePulse(q.t_s, q.p_pa);
    q.p_peak_pa = m.p_peak_pa;
    q.t_arrival_s = m.t_arrival_s;
    q.theta_s = m.theta_s;
    q.theta_fit_s = m.theta_fit_s;
    q.peak_passed = m.peak_passed;
    sum += std::abs(q.peakError());
  }
  out.run.error = out.probes.empty() ? NAN : sum / double(out.probes.size());
  if (!out.probes.empty()) out.run.band_error = out.probes[0].peakError();
  return out;
}

ProblemResult steelTensionBox(int across, bool artificial_stress, double cfl, SolidGradient solid,
                              KernelKind kernel, std::optional<KernelKind> solid_kernel) {
  Material steel = materialPreset("steel");
  steel.strength = StrengthModel::Elastic;
  steel.failure.model = failure::Model::None;
  steel.artificial_stress = artificial_stress;
  Numerics num;
  num.dx_m = 1e-3;
  num.cfl = cfl;
  num.solid_gradient = solid;
  num.kernel = kernel;
  num.solid_kernel = solid_kernel;
  const double L = across * num.dx_m;
  // Mirror walls on all four sides: the tension cannot relax, as in a periodic box.
  num.symmetry = {{0, -0.5 * L}, {0, 0.5 * L}, {1, -0.5 * L}, {1, 0.5 * L}};
  InitialParticles<2> init;
  for (int i = 0; i < across; ++i)
    for (int j = 0; j < across; ++j) {
      // A 1 % dx deterministic jitter seeds the instability (a perfect lattice in uniform
      // tension stays symmetric whatever the scheme).
      const double jx = 0.01 * std::sin(12.9898 * i + 78.233 * j);
      const double jy = 0.01 * std::cos(39.3468 * i + 11.135 * j);
      init.x.push_back(
          Vec2((i + 0.5 + jx) * num.dx_m - 0.5 * L, (j + 0.5 + jy) * num.dx_m - 0.5 * L));
      init.volume.push_back(num.dx_m * num.dx_m);
      init.mat.push_back(0);
      init.body.push_back(0);
      init.rho.push_back(0.9 * steel.density0_kg_m3);  // 10 % dilated: p ≈ −15 GPa
      init.e.push_back(0.0);
    }
  // Elastic energy of the dilation, ½ K δ² · area (K = ρ0 c0²): the drift's scale (E_0 = 0).
  const double K =
      steel.density0_kg_m3 * eos::evaluate(steel.eos, steel.density0_kg_m3, 0.0).sound_speed2;
  ProblemResult res;
  Simulation<2> sim({steel}, num, init);
  if (!advance(sim, 50e-6, res, 0.5 * K * 0.01 * L * L)) return res;
  const auto& P = sim.particles();
  double dmin = INFINITY;
  for (std::size_t i = 0; i < P.n_real; ++i)
    for (std::size_t j = i + 1; j < P.n_real; ++j) dmin = std::min(dmin, (P.x[i] - P.x[j]).norm());
  res.error = dmin / num.dx_m;
  res.min_distance_dx = res.error;
  return res;
}

ProblemResult steelPlateBending(int across, bool artificial_stress, bool gradient_correction,
                                double v0, SolidGradient solid, KernelKind kernel,
                                std::optional<KernelKind> solid_kernel, SolidDtBound dt_bound,
                                double cfl) {
  Material steel = materialPreset("steel");
  steel.strength = StrengthModel::Elastic;
  steel.failure.model = failure::Model::None;
  steel.artificial_stress = artificial_stress;
  const double t = 8e-3, L = 10.0 * t;
  Numerics num;
  num.dx_m = t / across;
  num.cfl = cfl;
  num.solid_dt_bound = dt_bound;
  num.gradient_correction = gradient_correction;
  num.solid_gradient = solid;
  num.kernel = kernel;
  num.solid_kernel = solid_kernel;
  num.symmetry = {{0, -0.5 * L}, {0, 0.5 * L}};
  const int along = 10 * across;
  InitialParticles<2> init;
  const double kPi = std::numbers::pi;
  for (int i = 0; i < along; ++i)
    for (int j = 0; j < across; ++j) {
      const Vec2 x((i + 0.5) * num.dx_m - 0.5 * L, (j + 0.5) * num.dx_m - 0.5 * t);
      init.x.push_back(x);
      init.v.push_back(Vec2(0.0, v0 * std::cos(2.0 * kPi * x.x() / L)));
      init.volume.push_back(num.dx_m * num.dx_m);
      init.mat.push_back(0);
      init.body.push_back(0);
    }
  // Reference: plane-strain modulus E' = E/(1 − ν²) from K = ρ0 c0² and G.
  const double rho = steel.density0_kg_m3, G = steel.shear_modulus_pa;
  const double K = rho * eos::evaluate(steel.eos, rho, steel.e0_J_kg).sound_speed2;
  const double E = 9.0 * K * G / (3.0 * K + G), nu = (3.0 * K - 2.0 * G) / (2.0 * (3.0 * K + G));
  const double Ep = E / (1.0 - nu * nu);
  const double k = 2.0 * kPi / L, r = t / std::sqrt(12.0);
  const double omega_eb = k * k * r * std::sqrt(Ep / rho);
  const double omega = omega_eb / std::sqrt(1.0 + k * k * r * r * (1.0 + Ep / (5.0 / 6.0 * G)));
  const double T = 2.0 * kPi / omega;
  ProblemResult res;
  Simulation<2> sim({steel}, num, init);
  // The mode's amplitude a(t) = ∫ P dt, P = Σ m v_y cos(kx) its modal momentum (trapezoidal in
  // time): a rises from 0, peaks at T/4 and is back at 0 at T/2. The uniform-through-thickness
  // start also excites the plate's thickness modes (~17× the frequency); in a they are 17×
  // weaker than in P or in the kinetic energy, whose shallow minimum at T/4 they shifted by up
  // to 4 % of T/4 (the kernel form read 2.9 % at 16 across by the KE minimum, 6.3 % by a).
  const auto modal_momentum = [&] {
    const auto& Q = sim.particles();
    double p = 0.0;
    for (std::size_t i = 0; i < Q.n_real; ++i) p += Q.m[i] * Q.v[i].y() * std::cos(k * Q.x[i].x());
    return p;
  };
  double p_prev = modal_momentum(), t_prev = 0.0, amplitude = 0.0, t_half = NAN;
  const auto track = [&] {
    const double p = modal_momentum(), t_now = sim.time();
    const double a = amplitude + 0.5 * (p_prev + p) * (t_now - t_prev);
    if (amplitude > 0.0 && a <= 0.0)
      t_half = t_prev + (t_now - t_prev) * amplitude / (amplitude - a);
    amplitude = a, p_prev = p, t_prev = t_now;
  };
  // Up to 1.5 T: a plate twice too soft still returns within the run.
  if (!advance(sim, 1.5 * T, res, 0.0, track, 0.0, [&] { return !std::isnan(t_half); })) return res;
  res.error = (t_half - 0.5 * T) / (0.5 * T);
  const auto& P = sim.particles();
  double dmin = INFINITY, gap = 0.0;
  for (std::size_t i = 0; i < P.n_real; ++i) {
    double nearest = INFINITY;
    for (std::size_t j = 0; j < P.n_real; ++j)
      if (j != i) nearest = std::min(nearest, (P.x[i] - P.x[j]).norm());
    dmin = std::min(dmin, nearest);
    gap = std::max(gap, nearest);
  }
  res.min_distance_dx = dmin / num.dx_m;
  res.max_gap_dx = gap / num.dx_m;
  return res;
}

TaylorBarResult taylorBar(const std::string& case_path, int across, double end_time_s) {
  const analysis::TaylorTest ref = analysis::johnsonCook4340Taylor();
  Scene scene = loadCase(case_path);
  scene.numerics.dx_m = 0.5 * ref.diameter0_m / across;
  Simulation<2> sim = makeSimulation(scene, buildParticles(scene));
  TaylorBarResult out;
  out.across = across;
  if (!advance(sim, end_time_s, out.run)) return out;
  const auto& P = sim.particles();
  out.position_m.assign(P.x.begin(), P.x.begin() + static_cast<std::ptrdiff_t>(P.n_real));
  out.initial_position_m.assign(P.x0.begin(), P.x0.begin() + static_cast<std::ptrdiff_t>(P.n_real));
  out.spacing_m.resize(P.n_real);
  for (std::size_t i = 0; i < P.n_real; ++i)
    out.spacing_m[i] = analysis::axisymmetricSpacing(P.m[i], P.rho[i], P.x[i].x());
  out.shape = analysis::measureTaylorBar(out.position_m, out.spacing_m, 0.0);
  out.width_at_fifth_m = analysis::diameterAtHeight(out.position_m, out.spacing_m,
                                                    out.shape.face_z_m, 0.2 * ref.length0_m);
  out.run.error = out.shape.face_diameter_m / ref.face_diameter_m - 1.0;
  return out;
}

}  // namespace undex::verification
