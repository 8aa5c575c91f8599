// A small synthetic particle state with analytic fields, for the render regression tests.
// Half model on x <= 0 (like the solver's): water above, a steel plate, a TNT disc under the
// plate touching it at the symmetry plane; a Gaussian pressure bump at a known point.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "sph/particle_view.hpp"

namespace undex::test {

struct SyntheticState {
  static constexpr double kDx = 0.02;  // [m]; 30 × 70 = 2100 particles
  static constexpr double kXmin = -0.6, kXmax = 0.0;
  static constexpr double kYmin = -0.7, kYmax = 0.7;
  static constexpr double kPlateYmin = -0.1, kPlateYmax = 0.1;  // steel
  static constexpr double kChargeY = -0.3, kChargeR = 0.2;      // TNT disc centre (0, -0.3)
  static constexpr double kPeakPressurePa = 2.0e9;
  static constexpr double kBumpSigmaM = 0.08;

  double time_s = 0.0;
  long step = 0;
  double bump_x_m = -0.3, bump_y_m = 0.35;  // pressure maximum
  std::vector<double> position, pressure, density, velocity, displacement, energy, plastic,
      von_mises, stress, damage, h;
  std::vector<int> material, body, failed;

  std::size_t count() const { return material.size(); }

  // Fills all arrays; `phase` varies the analytic fields between output steps.
  explicit SyntheticState(int phase = 0, double time = 0.0, long step_number = 0)
      : time_s(time), step(step_number) {
    bump_y_m += 0.05 * phase;
    const int nx = static_cast<int>(std::lround((kXmax - kXmin) / kDx));
    const int ny = static_cast<int>(std::lround((kYmax - kYmin) / kDx));
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) {
        const double x = kXmin + (i + 0.5) * kDx, y = kYmin + (j + 0.5) * kDx;
        const double r2 = (x - bump_x_m) * (x - bump_x_m) + (y - bump_y_m) * (y - bump_y_m);
        const double dc = std::hypot(x, y - kChargeY);
        const bool plate = y >= kPlateYmin && y <= kPlateYmax;
        const int m = plate ? 2 : (dc <= kChargeR ? 0 : 1);  // 0 TNT, 1 water, 2 steel
        position.insert(position.end(), {x, y, 0.0});
        pressure.push_back(kPeakPressurePa * std::exp(-r2 / (2 * kBumpSigmaM * kBumpSigmaM)));
        density.push_back((m == 2 ? 7850.0 : (m == 1 ? 1000.0 : 1630.0)) + 10 * x);
        velocity.insert(velocity.end(), {10.0 * x + phase, -5.0 * y, 0.0});
        displacement.insert(displacement.end(), {1e-3 * x * y, 2e-3 * x, 0.0});
        energy.push_back(4.29e6 * (m == 0) + 1e3 * y);
        // Plastic strain in the plate, largest at the contact point (x = 0), growing with time.
        const double eps = plate ? (0.1 + 0.1 * phase) * std::exp(-x * x / 0.02) : 0.0;
        plastic.push_back(eps);
        von_mises.push_back(plate ? 3.5e8 * std::exp(-x * x / 0.05) : 0.0);
        stress.insert(stress.end(), {-1e8 + x, -2e8 + y, -3e8, 1e7 * (x + 1), 2e6 * y, 3e6 * x});
        damage.push_back(std::min(1.0, eps / 0.3));
        h.push_back(1.3 * kDx);
        material.push_back(m);
        body.push_back(m == 2 ? 1 : 0);
        failed.push_back(plate && x > -0.06 && phase >= 1 ? 1 : 0);
      }
    }
  }

  ParticleView view() const {
    ParticleView v;
    v.count = count();
    v.dim = 2;
    v.time_s = time_s;
    v.step = step;
    v.position_m = position.data();
    v.fields = {{"pressure_Pa", 1, pressure.data()},
                {"density_kg_m3", 1, density.data()},
                {"velocity_m_s", 3, velocity.data()},
                {"displacement_m", 3, displacement.data()},
                {"internal_energy_J_kg", 1, energy.data()},
                {"plastic_strain", 1, plastic.data()},
                {"von_mises_Pa", 1, von_mises.data()},
                {"stress_Pa", 6, stress.data()},
                {"damage", 1, damage.data()},
                {"smoothing_length_m", 1, h.data()}};
    v.int_fields = {
        {"material_id", material.data()}, {"body_id", body.data()}, {"failed", failed.data()}};
    v.material_names = {"TNT", "water", "steel"};
    v.body_names = {"fluid", "plate"};
    v.particle_spacing_m = kDx;
    v.case_name = "synthetic";
    return v;
  }
};

}  // namespace undex::test
