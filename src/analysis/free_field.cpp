#include "analysis/free_field.hpp"

#include <cmath>
#include <limits>

namespace undex::analysis {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;
// Least-squares slope b of ln p against t over the samples [first, last) (p > 0 there); returns
// the time constant −1/b, NaN for fewer than 3 samples or a slope that is not a decay.
double decayFitTimeConstant(const std::vector<double>& ts, const std::vector<double>& ps,
                            std::size_t first, std::size_t last) {
  if (last < first + 3) return kNaN;
  const double n = double(last - first);
  double mt = 0.0, my = 0.0;
  for (std::size_t k = first; k < last; ++k) mt += ts[k], my += std::log(ps[k]);
  mt /= n, my /= n;
  double stt = 0.0, sty = 0.0;
  for (std::size_t k = first; k < last; ++k) {
    const double dt = ts[k] - mt;
    stt += dt * dt;
    sty += dt * (std::log(ps[k]) - my);
  }
  const double b = sty / stt;
  return b < 0.0 ? -1.0 / b : kNaN;
}

}  // namespace

PulseMetrics measurePulse(const std::vector<double>& t, const std::vector<double>& p,
                          double arrival_fraction) {
  PulseMetrics m{kNaN, kNaN, kNaN, kNaN, kNaN, false};
  std::vector<double> ts, ps;
  for (std::size_t k = 0; k < t.size() && k < p.size(); ++k)
    if (std::isfinite(t[k]) && std::isfinite(p[k])) ts.push_back(t[k]), ps.push_back(p[k]);
  std::size_t kp = 0;
  for (std::size_t k = 0; k < ps.size(); ++k)
    if (ps[k] > ps[kp]) kp = k;
  if (ps.empty() || !(ps[kp] > 0.0)) return m;
  m.p_peak_pa = ps[kp];
  m.t_peak_s = ts[kp];
  // Crossing of `level` between samples k−1 and k, linear in between.
  auto cross = [&](std::size_t k, double level) {
    const double f = (level - ps[k - 1]) / (ps[k] - ps[k - 1]);
    return ts[k - 1] + f * (ts[k] - ts[k - 1]);
  };
  const double a = arrival_fraction * m.p_peak_pa;
  for (std::size_t k = 0; k <= kp; ++k)
    if (ps[k] >= a) {
      m.t_arrival_s = k == 0 ? ts[0] : cross(k, a);
      break;
    }
  for (std::size_t k = kp + 1; k < ps.size(); ++k)
    m.peak_passed = m.peak_passed || ps[k] < 0.9 * m.p_peak_pa;
  const double decay = m.p_peak_pa / std::exp(1.0);
  for (std::size_t k = kp + 1; k < ps.size(); ++k)
    if (ps[k] <= decay) {
      m.theta_s = cross(k, decay) - m.t_peak_s;
      m.theta_fit_s = decayFitTimeConstant(ts, ps, kp, k);
      break;
    }
  return m;
}

EmpiricalPulse zamyshlyayev(double w, double r) {
  EmpiricalPulse e;
  e.formula = "Zamyshlyayev";
  const double w3 = std::cbrt(w), r0 = 0.053 * w3;
  e.r_over_r0 = r / r0;
  const double z = w3 / r;
  e.p_m_pa = (e.r_over_r0 <= 12.0 ? 44.1 * std::pow(z, 1.5) : 52.4 * std::pow(z, 1.13)) * 1e6;
  e.theta_s = 0.45 * r0 * std::pow(e.r_over_r0, 0.45) * 1e-3;
  e.in_range = e.r_over_r0 >= 6.0 && e.r_over_r0 <= 30.0;  // both fits: 6 ≤ R/R0 ≤ 30 (θ)
  return e;
}

EmpiricalPulse cole(double w, double r) {
  EmpiricalPulse e;
  e.formula = "Cole";
  const double w3 = std::cbrt(w);
  e.r_over_r0 = r / (0.053 * w3);
  const double z = w3 / r;
  e.p_m_pa = 52.4 * std::pow(z, 1.13) * 1e6;
  e.theta_s = 0.084 * w3 * std::pow(z, -0.23) * 1e-3;
  e.in_range = e.p_m_pa >= 3.4e6 && e.p_m_pa <= 138e6;
  return e;
}

double empiricalPressure(const EmpiricalPulse& e, double t_a, double t) {
  return t < t_a ? 0.0 : e.p_m_pa * std::exp(-(t - t_a) / e.theta_s);
}

double lineChargeMassPerLength(double radius, double rho) {
  return kPi * radius * radius * rho;
}

double LineCharge::massPerLength() const {
  return found ? lineChargeMassPerLength(radius_m, density_kg_m3) : 0.0;
}

LineCharge lineChargeOf(const Scene& scene) {
  LineCharge c;
  for (const Body& b : scene.bodies) {
    const Material& m = scene.materials[static_cast<std::size_t>(b.material)];
    if (m.explosive && b.add[0].kind == Shape::Kind::Disk) {
      c.found = true;
      c.center_m = xy(b.add[0].center_m);
      c.radius_m = b.add[0].radius_m;
      c.density_kg_m3 = m.density0_kg_m3;
      return c;
    }
  }
  c.center_m = xy(scene.detonation.point_m);
  c.radius_m = scene.charge_radius_m;
  return c;
}

LineChargeReference lineChargeReference(double r) {
  // Converged values (finest levels of `exact_report --converge`, instantaneous and programmed
  // burn); tests/unit/test_exact.cpp checks the solver at dr = 1 mm against
  // 333.2 / 250.2 MPa, within 1.2 % of these.
  if (std::abs(r - 1.5) < 1e-9) return {r, 337.0e6, 319.5e6};
  if (std::abs(r - 2.0) < 1e-9) return {r, 253.3e6, 244.6e6};
  return {r, kNaN, kNaN};
}

}  // namespace undex::analysis
