// Material failure. The paper gives no criterion; two standard ones are offered:
//  - effective plastic strain: fail when εp ≥ εf (AUTODYN "Plastic Strain" failure; the usual
//    choice in contact-UNDEX studies of hull steel);
//  - Johnson & Cook (1985) cumulative damage D = Σ Δεp / εf(σ*, ε̇*, T*),
//    εf = [D1 + D2 exp(D3 σ*)](1 + D4 ln ε̇*)(1 + D5 T*), σ* = −p/σ_vM; fail at D ≥ 1.
// A failed particle keeps its EOS in compression but carries no deviatoric stress and no tension.
#pragma once
#include <algorithm>
#include <cmath>

namespace undex::failure {

enum class Model { None, PlasticStrain, JohnsonCookDamage };

struct Params {
  Model model = Model::None;
  double plastic_strain_limit = 0.3;                               // εf for Model::PlasticStrain
  double D1 = 0.05, D2 = 3.44, D3 = -2.12, D4 = 0.002, D5 = 0.61;  // 4340 steel, JC 1985
  double strain_rate0 = 1.0;                                       // s⁻¹
};

// Strain to fracture of Johnson & Cook (1985), floored at 1e-3 to keep D finite.
inline double jcFractureStrain(const Params& f, double triaxiality, double strain_rate,
                               double T_star) {
  const double rate = std::max(strain_rate / f.strain_rate0, 1.0);
  const double ef = (f.D1 + f.D2 * std::exp(f.D3 * triaxiality)) * (1.0 + f.D4 * std::log(rate)) *
                    (1.0 + f.D5 * std::clamp(T_star, 0.0, 1.0));
  return std::max(ef, 1e-3);
}

// Damage increment for one plastic strain increment; for PlasticStrain the damage is εp/εf.
inline double damageIncrement(const Params& f, double d_eps_p, double eps_p, double pressure_pa,
                              double von_mises_pa, double strain_rate, double T_star) {
  switch (f.model) {
    case Model::PlasticStrain:
      return d_eps_p / f.plastic_strain_limit;
    case Model::JohnsonCookDamage: {
      const double triax = von_mises_pa > 0.0 ? -pressure_pa / von_mises_pa : 0.0;
      return d_eps_p / jcFractureStrain(f, triax, strain_rate, T_star);
    }
    default:
      (void)eps_p;
      return 0.0;
  }
}

}  // namespace undex::failure
