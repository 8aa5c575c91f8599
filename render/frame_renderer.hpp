// PNG frames of particle states: one scalar field in a region, or the material map.
#pragma once
#include <array>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <vtkSmartPointer.h>

class vtkImageData;
class vtkPolyData;

namespace undex::render {

// The part of the model a frame shows: a circle (the paper's pressure figures, around the
// contact point) or an axis-aligned rectangle (its plastic-strain figures). Only particles inside
// are drawn; the camera frames the region's bounding box.
struct Region {
  enum class Shape { kCircle, kRectangle };
  Shape shape = Shape::kRectangle;
  double centre_x_m = 0.0, centre_y_m = 0.0, radius_m = 1.0;        // circle
  double xmin_m = -1.0, xmax_m = 1.0, ymin_m = -1.0, ymax_m = 1.0;  // rectangle

  static Region circle(double centre_x_m, double centre_y_m, double radius_m);
  static Region rectangle(double xmin_m, double xmax_m, double ymin_m, double ymax_m);
  // Inside, or within `margin_m` of the boundary.
  bool contains(double x_m, double y_m, double margin_m = 0.0) const;
  // Bounding box {xmin, xmax, ymin, ymax}.
  void bounds(double& xmin_m, double& xmax_m, double& ymin_m, double& ymax_m) const;
};

// An image height for `width_px` that fits the region's aspect ratio in the frame layout (no
// wide white bands above and below a flat rectangle), but at least min_height_ratio × width so
// the colour bar stays readable.
int heightForRegion(int width_px, const Region& region, double min_height_ratio = 0.5);

// What a field frame shows and how it is labelled.
struct FieldStyle {
  std::string field = "pressure_Pa";  // point-data array name
  int component = -1;  // multi-component arrays: -1 = magnitude, else the component index
  double min = 0.0;    // fixed colour range, in the field's own (SI) unit
  double max = 2.0e9;
  double display_scale = 1.0e-9;  // colour-bar labels show value × display_scale (Pa -> GPa)
  std::string title = "Pressure";
  std::string unit = "GPa";  // colour-bar title "Pressure [GPa]"; empty: no brackets
  int bands = 0;             // > 0: that many discrete colour levels; 0: smooth
  // Draw only particles whose material name contains one of these (case-insensitive), e.g.
  // {"steel"} for plastic strain so the shell is not hidden in strain-free water. Empty: all.
  std::vector<std::string> only_materials;
};

struct FrameOptions {
  int width_px = 800;
  int height_px = 800;
  Region region;
  std::string title;           // optional heading (top left)
  bool show_time = true;       // "t = 160.0 µs" (top right), from the TimeValue field data
  bool outline_region = true;  // thin black circle / rectangle around the region
  // Splats are opaque squares of half-width splat_half_width_dx · max(dx, the particle's side
  // √(m/ρ)), so expanded detonation products still cover their area; files without mass_kg_m use
  // dx for every particle. dx: the field data particle_spacing_m (or `particle_spacing_m` below
  // if > 0).
  // 0.5 tiles a square or hexagonal lattice exactly; a little more hides rasterisation seams.
  double splat_half_width_dx = 0.55;
  double particle_spacing_m = 0.0;
};

// Draws particles as a continuous field with vtkPointGaussianMapper: one flat, opaque,
// screen-aligned square per particle, sized to the particle's own extent √(m/ρ).
// Why splats and not vtkSPHInterpolator onto an image: splats show exactly the particle data
// (no smoothing of the shock front), keep free surfaces, cracks, fragments and the void inside
// the hull as white gaps instead of smearing values into them, work for the categorical material
// map (interpolating material ids is meaningless), and cost one draw of N points rather than
// a kernel sum per pixel.
// A perspective view of a 3D model (FrameRenderer::renderSolid): the camera, and the mirror planes
// whose images complete the model (a quarter model about x = 0 and z = 0 is drawn whole).
struct SolidView {
  // Automatic: the camera looks at the centroid of the drawn particles' initial positions
  // (x − displacement_m, mirror images included, so it does not move between frames), from the
  // side of `toward_m` (the charge), tilted 35° off that line so that a dish shows its depth,
  // at a distance that fits their initial bounding box into the 30° view angle.
  bool automatic = true;
  std::array<double, 3> toward_m = {0.0, -1.0, 0.0};
  // Otherwise these:
  std::array<double, 3> focus_m = {0.0, 0.0, 0.0};  // the camera looks at this point
  std::array<double, 3> position_m = {1.0, 1.0, 1.0};
  std::array<double, 3> up = {0.0, 1.0, 0.0};
  double view_angle_deg = 30.0;
  std::vector<std::pair<int, double>> mirrors;  // (axis 0..2, offset [m]): every combination
};

class FrameRenderer {
 public:
  explicit FrameRenderer(FrameOptions options = {});

  // Rainbow frame of one field with a colour bar "title [unit]". Throws std::runtime_error if
  // the field is not a point array of `particles`.
  vtkSmartPointer<vtkImageData> renderField(vtkPolyData* particles, const FieldStyle& style) const;

  // Categorical frame coloured by int field material_id (names from field data material_names),
  // failed particles (int field "failed" = 1, if present) in kFailedColour, with a legend.
  vtkSmartPointer<vtkImageData> renderMaterials(vtkPolyData* particles) const;

  // Perspective view of a 3D particle set (points (x, y, z)): the particles of
  // style.only_materials (all if empty) and their mirror images as shaded spheres of radius
  // splat_half_width_dx · dx, coloured by the style's field, with its colour bar; region and
  // outline are not used.
  vtkSmartPointer<vtkImageData> renderSolid(vtkPolyData* particles, const FieldStyle& style,
                                            const SolidView& view) const;

  // The same, written as PNG (atomically).
  void writeField(vtkPolyData* particles, const FieldStyle& style,
                  const std::filesystem::path& png_path) const;
  void writeMaterials(vtkPolyData* particles, const std::filesystem::path& png_path) const;
  void writeSolid(vtkPolyData* particles, const FieldStyle& style, const SolidView& view,
                  const std::filesystem::path& png_path) const;

  // Where the point (x, y) [m] lands in the picture: pixel coordinates from the bottom left
  // (VTK image order), e.g. to check colours or place annotations.
  std::array<double, 2> pixelOf(double x_m, double y_m) const;

  const FrameOptions& options() const { return options_; }

 private:
  FrameOptions options_;
};

// "Pressure [GPa]" from a style (what the colour bar shows).
std::string colourBarTitle(const FieldStyle& style);

}  // namespace undex::render
