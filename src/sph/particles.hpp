// Particle state as structure-of-arrays. Real particles occupy [0, n_real); mirror ghosts are
// appended after them for the duration of one derivative evaluation and never leave the solver.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace undex {

// How a mirror ghost (and, later, a halo copy from another process) gets a field: the pair loop
// reads it, so the ghost needs it, reflected as its kind says; or the ghost does not need it.
enum class GhostCopy {
  No,        // not read by the pair loop
  Plain,     // copied as it is (scalars, integers)
  Position,  // reflected: x_a → 2 c − x_a on each reflecting plane a = c
  Vector,    // reflected axes change sign
  Tensor,    // component ab changes sign with s_a s_b
};

struct FieldInfo {
  const char* name;  // checkpoint dataset name
  const char* unit;  // SI; "" for integers and flags
  GhostCopy ghost;
};

template <int Dim>
struct Particles {
  using V = Vec<Dim>;
  using M = Mat<Dim>;

  std::size_t n_real = 0;

  // --- evolved state ---
  std::vector<V> x;            // position [m]
  std::vector<V> v;            // velocity [m/s]
  std::vector<double> rho;     // density [kg/m³]
  std::vector<double> e;       // specific internal energy [J/kg]
  std::vector<M> S;            // in-plane deviatoric stress [Pa] (out-of-plane from tr S = 0)
  std::vector<double> eps_p;   // equivalent plastic strain
  std::vector<double> damage;  // failure measure, fails at 1
  // --- fixed per particle ---
  std::vector<V> x0;       // initial position, for displacement [m]
  std::vector<double> m;   // mass [kg per unit depth^(3−Dim)]
  std::vector<double> h0;  // initial smoothing length [m]
  std::vector<int> mat, body;
  std::vector<double> light_time;  // detonation lighting time [s] (+inf: never; explosive only)
  std::vector<int> id;             // original index, stable across re-sorts
  // --- per-evaluation derived values (recomputed from the state) ---
  std::vector<double> h;  // current smoothing length [m]
  std::vector<double> p;  // pressure [Pa]
  std::vector<double> c;  // signal speed (bulk + shear) [m/s]
  // --- evolved flag (set once by the failure model, never cleared; listed here only to keep the
  // checkpoint's array order) ---
  std::vector<int> failed;  // 1 once failed: no shear, no tension
  // --- rates of the last evaluation (the predictor of the next step reuses them) ---
  std::vector<V> dv;                // [m/s²]
  std::vector<double> drho, de;     // [kg/m³/s], [J/kg/s]
  std::vector<M> dS;                // Jaumann rate of S [Pa/s]
  std::vector<double> strain_rate;  // equivalent strain rate (Johnson–Cook rate term) [1/s]

  std::size_t size() const { return x.size(); }

  // The one list of the particle fields: every array above, once, with what the solver does with
  // it. Resizing, re-sorting, the checkpoint (one dataset per field, by `name`) and the mirror
  // ghosts (and, later, the halos between processes) all go through forEachField, so a new field
  // is one line here. `f(array, info)`; the order is the checkpoint's dataset order.
  template <class F>
  void forEachField(F&& f) {
    using enum GhostCopy;
    f(x, FieldInfo{"x", "m", Position}), f(v, FieldInfo{"v", "m/s", Vector});
    f(rho, FieldInfo{"rho", "kg/m3", Plain}), f(e, FieldInfo{"e", "J/kg", Plain});
    f(S, FieldInfo{"S", "Pa", Tensor}), f(eps_p, FieldInfo{"eps_p", "1", No});
    f(damage, FieldInfo{"damage", "1", No}), f(x0, FieldInfo{"x0", "m", No});
    f(m, FieldInfo{"m", "kg/m^(3-D)", Plain}), f(h0, FieldInfo{"h0", "m", Plain});
    f(mat, FieldInfo{"mat", "", Plain}), f(body, FieldInfo{"body", "", No});
    // Ghosts and halos carry the id: the cell grid orders each cell's particles by it.
    f(light_time, FieldInfo{"light_time", "s", No}), f(id, FieldInfo{"id", "", Plain});
    f(h, FieldInfo{"h", "m", Plain}), f(p, FieldInfo{"p", "Pa", Plain});
    f(c, FieldInfo{"c", "m/s", Plain}), f(failed, FieldInfo{"failed", "", Plain});
    f(dv, FieldInfo{"dv", "m/s2", No}), f(drho, FieldInfo{"drho", "kg/m3/s", No});
    f(de, FieldInfo{"de", "J/kg/s", No}), f(dS, FieldInfo{"dS", "Pa/s", No});
    f(strain_rate, FieldInfo{"strain_rate", "1/s", No});
  }
  template <class F>
  void forEachField(F&& f) const {
    const_cast<Particles*>(this)->forEachField([&](const auto& a, const FieldInfo& i) { f(a, i); });
  }
  // Apply `f` to every per-particle array (for resizing and re-sorting).
  template <class F>
  void forEachArray(F&& f) {
    forEachField([&](auto& a, const FieldInfo&) { f(a); });
  }
  template <class F>
  void forEachArray(F&& f) const {
    forEachField([&](const auto& a, const FieldInfo&) { f(a); });
  }
  // The fields' names in forEachField order (checkpoint dataset names).
  static std::vector<std::string> fieldNames() {
    std::vector<std::string> names;
    Particles().forEachField([&](const auto&, const FieldInfo& i) { names.emplace_back(i.name); });
    return names;
  }
  void resize(std::size_t n) {
    forEachArray([n](auto& a) { a.resize(n); });
  }
  // Room for n particles (real + ghosts) without reallocating; never shrinks.
  void reserve(std::size_t n) {
    forEachArray([n](auto& a) { a.reserve(n); });
  }
  // Bytes held by the arrays (capacity, not size).
  std::size_t bytes() const {
    std::size_t b = 0;
    forEachArray([&](const auto& a) { b += a.capacity() * sizeof(a[0]); });
    return b;
  }
};

}  // namespace undex
