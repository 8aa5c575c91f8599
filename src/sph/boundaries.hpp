// Boundaries that the pair loop sees as extra particles: mirror ghosts on symmetry planes today
// (the paper's half models), the r–z axis and the halos of other processes later, all behind the
// same step: after the real particles [0, n_real), append the images the pair loop needs within
// `reach` (the kernel support 2 h_max), with every field the field list marks for ghosts
// (Particles::forEachField), reflected as its kind says.
#pragma once
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "case/scene.hpp"
#include "core/types.hpp"
#include "sph/particles.hpp"

namespace undex {

template <int Dim>
class MirrorGhosts {
 public:
  MirrorGhosts() = default;
  explicit MirrorGhosts(std::vector<SymmetryPlane> planes) : planes_(std::move(planes)) {}

  // Resizes P to its size + ghosts and fills the ghosts: every particle within `reach` of a
  // plane is mirrored across it; a second plane also mirrors the first plane's ghosts (corner
  // ghosts), testing the ghost's own position so that parallel planes do not mirror each other's.
  void build(Particles<Dim>& P, double reach) {
    // Sources: the real particles and, under MPI, the halo copies appended after them (a mirror
    // image of another rank's particle can fall within the support of one of ours; it then lies
    // within the support itself, since a reflection is never nearer than the original).
    const std::size_t nr = P.size();
    src_.clear();
    mask_.clear();
    for (std::size_t k = 0; k < planes_.size(); ++k) {
      const SymmetryPlane& pl = planes_[k];
      if (pl.axis >= Dim) continue;
      const std::size_t existing = src_.size();
      for (std::size_t i = 0; i < nr; ++i)
        if (std::abs(P.x[i][pl.axis] - pl.offset_m) < reach) {
          src_.push_back(i);
          mask_.push_back(1 << k);
        }
      for (std::size_t g = 0; g < existing; ++g) {
        double coord = P.x[src_[g]][pl.axis];
        for (std::size_t kk = 0; kk < k; ++kk)
          if ((mask_[g] & (1 << kk)) && planes_[kk].axis == pl.axis)
            coord = 2.0 * planes_[kk].offset_m - coord;
        const std::size_t i = src_[g];
        if (std::abs(coord - pl.offset_m) < reach) {
          src_.push_back(i);
          mask_.push_back(mask_[g] | (1 << k));
        }
      }
    }
    const std::size_t ng = src_.size();
    // Room for the ghosts with a margin, so that the ghost count drifting up by a few does not
    // reallocate every array (libstdc++ doubles the capacity on a growing resize).
    if (P.x.capacity() < nr + ng) P.reserve(nr + ng + ng / 4 + 64);
    // Each ghost's image once: its position and the sign of each axis (−1 on reflected axes).
    image_.resize(ng);
    sign_.resize(ng);
    for (std::size_t g = 0; g < ng; ++g) {
      image_[g] = P.x[src_[g]];
      sign_[g] = Vec<Dim>::Ones();
      for (std::size_t k = 0; k < planes_.size(); ++k)
        if (mask_[g] & (1 << k)) {
          const SymmetryPlane& pl = planes_[k];
          image_[g][pl.axis] = 2.0 * pl.offset_m - image_[g][pl.axis];
          sign_[g][pl.axis] = -1.0;
        }
    }
    P.resize(nr + ng);
    P.forEachField([&](auto& a, const FieldInfo& f) {
      using T = typename std::decay_t<decltype(a)>::value_type;
      if (f.ghost == GhostCopy::No) return;
      for (std::size_t g = 0; g < ng; ++g) {
        const std::size_t i = src_[g], j = nr + g;
        if (f.ghost == GhostCopy::Plain) {
          a[j] = a[i];
          continue;
        }
        const Vec<Dim>& s = sign_[g];
        if constexpr (std::is_same_v<T, Vec<Dim>>) {
          a[j] = f.ghost == GhostCopy::Position ? image_[g] : Vec<Dim>(a[i].cwiseProduct(s));
        } else if constexpr (std::is_same_v<T, Mat<Dim>>) {
          const Mat<Dim> sign = s * s.transpose();  // tensor components flip with s_a s_b
          a[j] = a[i].cwiseProduct(sign);
        } else {
          throw std::logic_error(std::string("field ") + f.name + ": a scalar cannot be reflected");
        }
      }
    });
  }

  std::size_t bytes() const {
    return src_.capacity() * sizeof(src_[0]) + mask_.capacity() * sizeof(mask_[0]) +
           (image_.capacity() + sign_.capacity()) * sizeof(Vec<Dim>);
  }

 private:
  std::vector<SymmetryPlane> planes_;
  std::vector<std::size_t> src_;  // source particle of each ghost
  std::vector<int> mask_;         // which planes reflect each ghost (bits)
  std::vector<Vec<Dim>> image_;   // position of each ghost
  std::vector<Vec<Dim>> sign_;    // +1 / −1 per axis of each ghost
};

}  // namespace undex
