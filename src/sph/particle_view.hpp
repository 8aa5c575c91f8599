// A read-only view of the particle state handed to observers (render/, io/, analysis/) at output
// times. The solver fills it; observers never touch solver internals. Ghost (mirror) particles are
// never in a view. All arrays hold `count` tuples of `components` doubles, interleaved.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace undex {

struct FieldRef {
  std::string name;    // array name with unit, e.g. "pressure_Pa", "velocity_m_s"
  int components = 1;  // 1 scalar, 3 vector (z = 0 in 2D), 6 symmetric tensor (xx yy zz xy yz xz)
  const double* data = nullptr;
};

struct IntFieldRef {
  std::string name;  // e.g. "material_id", "body_id", "failed"
  const int* data = nullptr;
};

struct ParticleView {
  std::size_t count = 0;
  int dim = 2;
  double time_s = 0.0;
  long step = 0;
  const double* position_m = nullptr;  // count × 3 (z = 0 in 2D)
  std::vector<FieldRef> fields;
  std::vector<IntFieldRef> int_fields;
  std::vector<std::string> material_names;  // index = material_id
  std::vector<std::string> body_names;      // index = body_id
  double particle_spacing_m = 0.0;          // initial dx (for splat sizes)
  std::string case_name;

  const FieldRef* field(const std::string& name) const {
    for (const auto& f : fields)
      if (f.name == name) return &f;
    return nullptr;
  }
  const IntFieldRef* int_field(const std::string& name) const {
    for (const auto& f : int_fields)
      if (f.name == name) return &f;
    return nullptr;
  }
};

}  // namespace undex
