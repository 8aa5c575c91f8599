// The time integrator: a predictor–corrector with one derivative evaluation per step (Monaghan
// 1989; as in SPHysics), holding the one thing it saves between its stages (ρⁿ).
//   predict:  q* = qⁿ + ½dt·q̇ (the previous evaluation's rates), x* = xⁿ + ½dt·vⁿ
//   (rates at q*; meanwhile each particle is taken back to qⁿ by revertToStart)
//   correct:  qⁿ⁺¹ = qⁿ + dt·q̇,  xⁿ⁺¹ = xⁿ + dt·(vⁿ + ½dt·v̇), then the constitutive update
// for q = (v, ρ, e, S). No copy of x, v, e and S is kept: the predictor's own increments are
// undone up to round-off. ρⁿ is kept, because the predictor floors the density and that cannot
// be undone.
#pragma once
#include <algorithm>
#include <vector>

#include "materials/constitutive.hpp"
#include "materials/material.hpp"
#include "sph/particles.hpp"

namespace undex {

template <int Dim>
class PredictorCorrector {
 public:
  // q* for the real particles [0, n_real). `min_density_ratio`: the density floor as a fraction of
  // each material's ρ0 (AUTODYN-style minimum density), held at the midpoint too: an expanding
  // products particle can overshoot below zero there (a coarse charge, 5 particles across, did).
  // `skip` (optional, per particle): particles whose step leaves them as they are (dormant,
  // PairRates::evaluate); their ρⁿ is still kept, for revertToStart once they wake.
  void predict(Particles<Dim>& P, double dt, const std::vector<Material>& mats,
               double min_density_ratio, const unsigned char* skip = nullptr) {
    const std::size_t n = P.n_real;
    const double hdt = 0.5 * dt;
    rho_n_.resize(n);
    // Dynamic: the skipped (dormant) particles lie in blocks, which static blocks would give one
    // thread.
#pragma omp parallel for schedule(dynamic, 4096)
    for (std::size_t i = 0; i < n; ++i) {
      rho_n_[i] = P.rho[i];
      if (skip && skip[i]) continue;
      P.x[i] += hdt * P.v[i];
      P.v[i] += hdt * P.dv[i];
      P.rho[i] =
          std::max(rho_n_[i] + hdt * P.drho[i], min_density_ratio * mats[P.mat[i]].density0_kg_m3);
      P.e[i] += hdt * P.de[i];
      P.S[i] += hdt * P.dS[i];
    }
  }

  // Particle i back at qⁿ = q* − ½dt·q̇ⁿ⁻½, while its old rates are still in P (the rates pass
  // calls this just before it overwrites them).
  void revertToStart(Particles<Dim>& P, std::size_t i, double hdt) const {
    const Vec<Dim> v_n = P.v[i] - hdt * P.dv[i];
    P.x[i] -= hdt * v_n;
    P.v[i] = v_n;
    P.e[i] -= hdt * P.de[i];
    P.S[i] -= hdt * P.dS[i];
    P.rho[i] = rho_n_[i];
  }

  // qⁿ⁺¹ from qⁿ with the midpoint rates, the density floor (mass stays on the particle, only its
  // EOS state is held at the floor: an isolated particle far out in expanding products has too
  // few neighbours for the continuity equation), then each particle's constitutive update.
  void correct(Particles<Dim>& P, double dt, const std::vector<Material>& mats,
               double min_density_ratio, const unsigned char* skip = nullptr) const {
    const std::size_t n = P.n_real;
    const double hdt = 0.5 * dt;
    // Dynamic, as predict.
#pragma omp parallel for schedule(dynamic, 4096)
    for (std::size_t i = 0; i < n; ++i) {
      if (skip && skip[i]) continue;
      const Vec<Dim> v_new = P.v[i] + dt * P.dv[i];
      P.x[i] += hdt * (P.v[i] + v_new);
      P.v[i] = v_new;
      P.rho[i] += dt * P.drho[i];
      P.e[i] += dt * P.de[i];
      const Material& mat = mats[P.mat[i]];
      P.rho[i] = std::max(P.rho[i], min_density_ratio * mat.density0_kg_m3);
      constitutive::updateStress<Dim>(mat, dt, P.dS[i], P.strain_rate[i], P.e[i], P.p[i],
                                      {P.S[i], P.eps_p[i], P.damage[i], P.failed[i]});
    }
  }

  void release() {
    std::vector<double>().swap(rho_n_);
  }
  std::size_t bytes() const {
    return rho_n_.capacity() * sizeof(double);
  }

 private:
  std::vector<double> rho_n_;  // ρⁿ of the step in progress
};

}  // namespace undex
