// ParticleView -> vtkPolyData (the one data structure all writers and renderers share).
#pragma once
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "sph/particle_view.hpp"

class vtkPolyData;

namespace undex::render {

// Names of the field-data arrays carried by every particle vtkPolyData (and .vtp file).
namespace field_data {
inline constexpr const char* kTime = "TimeValue";  // [s]; the name ParaView reads as time
inline constexpr const char* kStep = "step";
inline constexpr const char* kParticleSpacing = "particle_spacing_m";  // initial dx [m]
inline constexpr const char* kMaterialNames = "material_names";        // index = material_id
inline constexpr const char* kBodyNames = "body_names";                // index = body_id
inline constexpr const char* kCaseName = "case_name";
inline constexpr const char* kMirrored = "mirrored";  // 1 if the mirror image is included
inline constexpr const char* kRevolvedSectors = "revolved_sectors";  // revolveAboutAxis's N
}  // namespace field_data

// Point arrays the renderer reads besides the field it colours by (names as Simulation::view
// writes them).
namespace point_arrays {
// Particle mass [kg per metre of depth in plane strain]: with density_kg_m3 it gives each
// particle's area m/ρ, which sizes its splat.
inline constexpr const char* kMass = "mass_kg_m";
// A 3D particle's mass [kg] (cutPlaneSlice turns it into kMass of the cut).
inline constexpr const char* kMass3d = "mass_kg";
// Each particle's id (its index in the scene, the same at every output and on any number of MPI
// ranks): to follow a particle in ParaView; the frames draw the splats in id order.
inline constexpr const char* kParticleId = "particle_id";
}  // namespace point_arrays

// Points (double precision, z = 0 in 2D) with one vertex cell each; every view field becomes a
// vtkDoubleArray point array of the same name and component count (6-component symmetric
// tensors in the view's order xx yy zz xy yz xz), every int field a vtkIntArray. Field data:
// see field_data above.
// Copy: the result owns its data and outlives the view. Borrow: the point arrays wrap the view's
// memory (vtkAOSDataArrayTemplate::SetArray with save = 1, nothing copied or freed), so the result
// is valid only while the view is (for a Simulation's view: until it advances); it halves the
// memory an output frame takes (about 200 B per particle saved).
// With `mirror_full_model` the mirror image about x = 0 is appended (see mirrorAboutYAxis), so a
// half model on x <= 0 is shown whole; the result then owns its data either way.
enum class ViewData { Copy, Borrow };
vtkSmartPointer<vtkPolyData> toPolyData(const ParticleView& view, bool mirror_full_model = false,
                                        ViewData data = ViewData::Copy);

// A copy of `half` followed by its mirror image about the plane x = 0: points x -> -x; in every
// 3-component point array (vectors) the x component is negated; in every 6-component array
// (symmetric tensors xx yy zz xy yz xz) xy and xz are negated; scalars and int arrays are copied.
// The count doubles exactly (particles on x = 0, if any, appear twice). Sets field data
// "mirrored" = 1.
vtkSmartPointer<vtkPolyData> mirrorAboutYAxis(vtkPolyData* half);

// The r–z half-plane `half` (points (r, z, 0), as Simulation::view writes an axisymmetric scene;
// not mirrored) revolved about its axis into 3D, the axis along Z: a point at radius r ≥
// `axis_radius` becomes `sectors` points (r cos θ_k, r sin θ_k, z), θ_k = 2πk/sectors, k = 0 …
// sectors − 1; a point at r < axis_radius (on the axis: the caller passes dx/2) has only its
// k = 0 copy. Order: sector 0 (every point, in the order of `half`), then sector 1 (the off-axis
// points in that order), and so on. Point data: scalars and int arrays are copied; 3-component
// arrays (vectors with components r, z, θ as the view writes them) become Cartesian
// (a_r cos θ − a_θ sin θ, a_r sin θ + a_θ cos θ, a_z); 6-component arrays (symmetric tensors rr
// zz θθ rz zθ rθ, the view's order xx yy zz xy yz xz) are rotated to Cartesian XX YY ZZ XY YZ XZ.
// Field data are copied, with "revolved_sectors" = sectors added. Throws std::invalid_argument
// for sectors < 1 or a mirrored input.
vtkSmartPointer<vtkPolyData> revolveAboutAxis(vtkPolyData* half, int sectors, double axis_radius);

// The particles of a 3D `volume` (points (x, y, z)) whose centres lie within `half_width` (or, for
// a particle expanded beyond it, half the side V^(1/3) of its volume V = m/ρ) of the plane normal
// to `axis` (0, 1, 2) at `offset`, seen along the normal: each point becomes
// (u, v, 0) with (u, v) = (x, y) for a plane z = c, (x, z) for y = c, (y, z) for x = c, so the
// plane renderer draws them as it draws a plane scene. 3-component arrays become (a_u, a_v, a_n),
// 6-component tensors the same permutation (uu vv nn uv vn un); the mass array (kMass3d) becomes
// kMass = ρ V^(2/3) (V = m/ρ the particle's volume), so that the renderer's m/ρ is the particle's
// area in the cut as it expands; scalars and int arrays are copied, field data too.
vtkSmartPointer<vtkPolyData> cutPlaneSlice(vtkPolyData* volume, int axis, double offset,
                                           double half_width);

// Field-data accessors; fall back to `fallback` / empty when the array is absent.
double timeOf(vtkPolyData* particles, double fallback = 0.0);
long stepOf(vtkPolyData* particles, long fallback = 0);
double particleSpacingOf(vtkPolyData* particles, double fallback = 0.0);
std::vector<std::string> stringsOf(vtkPolyData* particles, const char* array_name);
bool isMirrored(vtkPolyData* particles);

}  // namespace undex::render
