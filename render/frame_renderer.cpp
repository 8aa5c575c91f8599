#include "render/frame_renderer.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPointGaussianMapper.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include "render/colour_maps.hpp"
#include "render/image_io.hpp"
#include "render/offscreen_context.hpp"
#include "render/poly_data.hpp"
#include "render/text_style.hpp"

namespace undex::render {

Region Region::circle(double centre_x_m, double centre_y_m, double radius_m) {
  Region r;
  r.shape = Shape::kCircle;
  r.centre_x_m = centre_x_m;
  r.centre_y_m = centre_y_m;
  r.radius_m = radius_m;
  return r;
}

Region Region::rectangle(double xmin_m, double xmax_m, double ymin_m, double ymax_m) {
  Region r;
  r.shape = Shape::kRectangle;
  r.xmin_m = xmin_m;
  r.xmax_m = xmax_m;
  r.ymin_m = ymin_m;
  r.ymax_m = ymax_m;
  return r;
}

bool Region::contains(double x_m, double y_m, double margin_m) const {
  if (shape == Shape::kCircle) {
    const double dx = x_m - centre_x_m, dy = y_m - centre_y_m, r = radius_m + margin_m;
    return dx * dx + dy * dy <= r * r;
  }
  return x_m >= xmin_m - margin_m && x_m <= xmax_m + margin_m && y_m >= ymin_m - margin_m &&
         y_m <= ymax_m + margin_m;
}

int heightForRegion(int width_px, const Region& region, double min_height_ratio) {
  double xmin, xmax, ymin, ymax;
  region.bounds(xmin, xmax, ymin, ymax);
  // Inverse of the plot box of frameView(): 73 % of the width, 85 % of the height.
  const double aspect = (ymax - ymin) / std::max(xmax - xmin, 1e-12);
  const double h = std::max(min_height_ratio, 0.73 * aspect / 0.85) * width_px;
  return static_cast<int>(std::lround(h));
}

void Region::bounds(double& xmin, double& xmax, double& ymin, double& ymax) const {
  if (shape == Shape::kCircle) {
    xmin = centre_x_m - radius_m;
    xmax = centre_x_m + radius_m;
    ymin = centre_y_m - radius_m;
    ymax = centre_y_m + radius_m;
  } else {
    xmin = xmin_m;
    xmax = xmax_m;
    ymin = ymin_m;
    ymax = ymax_m;
  }
}

std::string colourBarTitle(const FieldStyle& style) {
  return style.unit.empty() ? style.title : style.title + " [" + style.unit + "]";
}

namespace {

constexpr const char* kSplatArray = "splat_half_width_m";

// Font sizes follow the image height so that 400 px and 1600 px frames look alike.
int fontSize(const FrameOptions& o, double fraction) {
  const double reference = std::max<double>(o.height_px, 0.7 * o.width_px);  // flat frames too
  return std::max(8, static_cast<int>(std::lround(reference * fraction)));
}

void styleText(vtkTextProperty* p, int size) {
  applyFigureText(p, size);
}

// Each particle's own extent, so that a splat covers the area the particle stands for: the side
// √(m/ρ) of its area m/ρ (m per unit depth), which grows as the detonation products expand
// (Fig. 4–5 show them as a continuous field, not dots). Never less than dx: a shock compresses
// the lattice along one direction only, so squares of side √(m/ρ) < dx would leave stripes of
// background between particles that are still dx apart across the shock. Files without mass and
// density use dx for every particle. Capped at kMaxExtentDx · dx so that a stray particle at
// vanishing density cannot paint over the frame.
constexpr double kMaxExtentDx = 8.0;
std::function<double(vtkIdType)> particleExtent(vtkPolyData* particles, double dx_m) {
  vtkDataArray* mass = particles->GetPointData()->GetArray(point_arrays::kMass);
  vtkDataArray* rho = particles->GetPointData()->GetArray("density_kg_m3");
  if (mass == nullptr || rho == nullptr) return [dx_m](vtkIdType) { return dx_m; };
  return [mass, rho, dx_m](vtkIdType i) {
    const double area = mass->GetComponent(i, 0) / rho->GetComponent(i, 0);
    if (!(area > 0.0) || !std::isfinite(area)) return dx_m;
    return std::clamp(std::sqrt(area), dx_m, kMaxExtentDx * dx_m);
  };
}

// The points to draw, one vertex each, with their values (the scalars the lookup table colours)
// and splat half-widths (kSplatArray).
vtkSmartPointer<vtkPolyData> splatSet(vtkPoints* points, vtkDataArray* values,
                                      vtkDataArray* half_widths) {
  auto set = vtkSmartPointer<vtkPolyData>::New();
  set->SetPoints(points);
  vtkNew<vtkCellArray> verts;
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i) verts->InsertNextCell(1, &i);
  set->SetVerts(verts);
  set->GetPointData()->SetScalars(values);
  set->GetPointData()->AddArray(half_widths);
  return set;
}

// Particles inside `region` with one value each: `value(i)` for source point i, and the splat
// half-width `half_width_dx` · extent(i) in the array kSplatArray. Verts are rebuilt for the
// subset. Particles just outside are kept when their splats reach into the region (the edge
// mask cuts them at the boundary); without them the edge would show white notches.
// `max_half_width_m` returns the largest splat half-width kept.
template <class ValueArray, class ValueFn, class KeepFn>
vtkSmartPointer<vtkPolyData> subsetInRegion(vtkPolyData* particles, const Region& region,
                                            double half_width_dx,
                                            const std::function<double(vtkIdType)>& extent,
                                            ValueFn value, KeepFn keep, double& max_half_width_m) {
  const vtkIdType n = particles->GetNumberOfPoints();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<ValueArray> values;
  values->SetName("frame_value");
  vtkNew<vtkDoubleArray> half_widths;
  half_widths->SetName(kSplatArray);
  max_half_width_m = 0.0;
  // Overlapping splats: the later one shows. Drawn in particle id order when the ids are there,
  // so that a frame does not depend on how the solver happened to order its arrays (cell sorts,
  // MPI ranks); else in array order.
  std::vector<vtkIdType> order(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  if (vtkDataArray* ids = particles->GetPointData()->GetArray(point_arrays::kParticleId))
    std::stable_sort(order.begin(), order.end(), [ids](vtkIdType a, vtkIdType b) {
      return ids->GetComponent(a, 0) < ids->GetComponent(b, 0);
    });
  for (const vtkIdType i : order) {
    double p[3];
    particles->GetPoint(i, p);
    const double half_width = half_width_dx * extent(i);
    // 1.5 half-widths > the half-diagonal of the square splat.
    if (!region.contains(p[0], p[1], 1.5 * half_width) || !keep(i)) continue;
    points->InsertNextPoint(p[0], p[1], 0.0);
    values->InsertNextValue(value(i));
    half_widths->InsertNextValue(half_width);
    max_half_width_m = std::max(max_half_width_m, half_width);
  }
  return splatSet(points, values, half_widths);
}

std::string lowerCase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Predicate on point ids: true if the particle's material name contains one of `wanted`
// (case-insensitive); everything passes when `wanted` is empty.
std::function<bool(vtkIdType)> materialFilter(vtkPolyData* particles,
                                              const std::vector<std::string>& wanted) {
  if (wanted.empty()) return [](vtkIdType) { return true; };
  vtkDataArray* material = particles->GetPointData()->GetArray("material_id");
  if (material == nullptr) {
    throw std::runtime_error("FrameRenderer: only_materials needs the int field material_id");
  }
  const std::vector<std::string> names = stringsOf(particles, field_data::kMaterialNames);
  std::vector<bool> shown(names.size(), false);
  for (std::size_t m = 0; m < names.size(); ++m) {
    for (const std::string& w : wanted) {
      if (lowerCase(names[m]).find(lowerCase(w)) != std::string::npos) shown[m] = true;
    }
  }
  return [material, shown](vtkIdType i) {
    const auto m = static_cast<std::size_t>(material->GetComponent(i, 0));
    return m < shown.size() && shown[m];
  };
}

// dx for splat sizes: options, then field data, then the mean spacing of the points' bounding
// box (a last resort for files without field data).
double spacingFor(const FrameOptions& o, vtkPolyData* particles) {
  if (o.particle_spacing_m > 0.0) return o.particle_spacing_m;
  const double dx = particleSpacingOf(particles);
  if (dx > 0.0) return dx;
  double b[6];
  particles->GetBounds(b);
  const vtkIdType n = std::max<vtkIdType>(particles->GetNumberOfPoints(), 1);
  const double area = std::max((b[1] - b[0]) * (b[3] - b[2]), 1e-30);
  return std::sqrt(area / static_cast<double>(n));
}

vtkSmartPointer<vtkActor> outlineActor(const Region& region, double line_width_px) {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  if (region.shape == Region::Shape::kCircle) {
    const int segments = 256;
    for (int k = 0; k < segments; ++k) {
      const double a = 2.0 * std::numbers::pi * k / segments;
      points->InsertNextPoint(region.centre_x_m + region.radius_m * std::cos(a),
                              region.centre_y_m + region.radius_m * std::sin(a), 0.0);
    }
  } else {
    points->InsertNextPoint(region.xmin_m, region.ymin_m, 0.0);
    points->InsertNextPoint(region.xmax_m, region.ymin_m, 0.0);
    points->InsertNextPoint(region.xmax_m, region.ymax_m, 0.0);
    points->InsertNextPoint(region.xmin_m, region.ymax_m, 0.0);
  }
  const vtkIdType count = points->GetNumberOfPoints();
  lines->InsertNextCell(count + 1);
  for (vtkIdType k = 0; k <= count; ++k) lines->InsertCellPoint(k % count);
  vtkNew<vtkPolyData> outline;
  outline->SetPoints(points);
  outline->SetLines(lines);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(outline);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(0.0, 0.0, 0.0);
  actor->GetProperty()->SetLineWidth(static_cast<float>(line_width_px));
  actor->GetProperty()->LightingOff();
  // Drawn last and slightly towards the camera so it stays on top of the splats.
  actor->SetPosition(0.0, 0.0, 1e-3 * std::max(region.radius_m, 1e-3));
  return actor;
}

// Splits a colour-bar title into lines of at most `width` characters at spaces, so long titles
// ("Equivalent plastic strain [-]") fit the narrow strip right of the picture.
std::string wrapTitle(const std::string& title, std::size_t width) {
  std::string out, line, word;
  std::istringstream words(title);
  while (words >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += line + '\n';
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  return out + line;
}

// Number of colour-bar labels whose spacing is a round number (1, 2, 2.5 or 5 × 10^k), so
// 0-2 GPa is labelled 0, 0.5, ... 2 and 0-0.3 as 0, 0.1, 0.2, 0.3.
int niceLabelCount(double min, double max) {
  const double range = max - min;
  if (!(range > 0.0)) return 2;
  for (int n : {5, 6, 4, 7, 3, 8, 9, 11, 10}) {
    const double step = range / (n - 1);
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
    for (double nice : {1.0, 2.0, 2.5, 5.0, 10.0}) {
      if (std::abs(mantissa - nice) < 1e-9 * nice) return n;
    }
  }
  return 5;
}

// Colour bar (or categorical legend) in the strip right of the picture, with its title as a
// separate, wrapped text above it (vtkScalarBarActor would clip a long title to the bar width).
struct ColourBar {
  vtkSmartPointer<vtkScalarBarActor> bar;  // null for a categorical legend
  vtkSmartPointer<vtkTextActor> title;
  std::vector<vtkSmartPointer<vtkProp>> entries;  // legend swatches and labels
};

ColourBar colourBar(const FrameOptions& o, vtkScalarsToColors* lut, const std::string& title) {
  ColourBar cb;
  cb.bar = vtkSmartPointer<vtkScalarBarActor>::New();
  cb.bar->SetLookupTable(lut);
  cb.bar->UnconstrainedFontSizeOn();
  styleText(cb.bar->GetLabelTextProperty(), fontSize(o, 0.022));
  styleText(cb.bar->GetAnnotationTextProperty(), fontSize(o, 0.022));
  const double* range = lut->GetRange();
  cb.bar->SetNumberOfLabels(niceLabelCount(range[0], range[1]));
  cb.bar->SetLabelFormat("%.3g");
  cb.bar->SetPosition(0.80, 0.08);
  cb.bar->SetPosition2(0.19, 0.70);
  cb.bar->SetBarRatio(0.28);

  cb.title = vtkSmartPointer<vtkTextActor>::New();
  const int title_font = fontSize(o, 0.026);
  // About 0.5 em per character of DejaVu Sans; the strip is 19 % of the width.
  const auto chars =
      static_cast<std::size_t>(std::max(8.0, 0.19 * o.width_px / (0.5 * title_font)));
  cb.title->SetInput(wrapTitle(title, chars).c_str());
  styleText(cb.title->GetTextProperty(), title_font);
  cb.title->GetTextProperty()->SetVerticalJustificationToBottom();
  cb.title->SetDisplayPosition(static_cast<int>(0.80 * o.width_px),
                               static_cast<int>(0.80 * o.height_px));
  return cb;
}

// Categorical legend: a colour swatch and a label per entry, listed under the title in the strip
// right of the picture. (vtkScalarBarActor's annotations clip long names at the window edge.)
ColourBar categoricalLegend(const FrameOptions& o, const std::vector<Rgb>& colours,
                            const std::vector<std::string>& labels, const std::string& title) {
  ColourBar legend;
  legend.title = vtkSmartPointer<vtkTextActor>::New();
  legend.title->SetInput(title.c_str());
  styleText(legend.title->GetTextProperty(), fontSize(o, 0.026));
  legend.title->GetTextProperty()->SetVerticalJustificationToBottom();
  const int x0 = static_cast<int>(0.80 * o.width_px);
  const int top = static_cast<int>(0.80 * o.height_px);
  legend.title->SetDisplayPosition(x0, top);

  const int font = fontSize(o, 0.022);
  const int swatch = static_cast<int>(1.3 * font);
  const int pitch = static_cast<int>(1.9 * font);
  for (std::size_t i = 0; i < colours.size(); ++i) {
    const int y1 = top - static_cast<int>(0.6 * font) - static_cast<int>(i) * pitch;
    const int y0 = y1 - swatch;
    vtkNew<vtkPoints> corners;
    corners->InsertNextPoint(x0, y0, 0.0);
    corners->InsertNextPoint(x0 + swatch, y0, 0.0);
    corners->InsertNextPoint(x0 + swatch, y1, 0.0);
    corners->InsertNextPoint(x0, y1, 0.0);
    vtkNew<vtkCellArray> quad;
    const vtkIdType ids[4] = {0, 1, 2, 3};
    quad->InsertNextCell(4, ids);
    vtkNew<vtkPolyData> square;
    square->SetPoints(corners);
    square->SetPolys(quad);
    vtkNew<vtkPolyDataMapper2D> mapper;
    mapper->SetInputData(square);
    auto box = vtkSmartPointer<vtkActor2D>::New();
    box->SetMapper(mapper);
    box->GetProperty()->SetColor(colours[i][0], colours[i][1], colours[i][2]);
    legend.entries.push_back(box);

    auto label = vtkSmartPointer<vtkTextActor>::New();
    label->SetInput(i < labels.size() ? labels[i].c_str() : "");
    styleText(label->GetTextProperty(), font);
    label->GetTextProperty()->SetVerticalJustificationToCentered();
    label->SetDisplayPosition(x0 + swatch + font / 2, (y0 + y1) / 2);
    legend.entries.push_back(label);
  }
  return legend;
}

// White band just outside the region, over the splats, so the field ends exactly at the
// circle or rectangle (splats of particles near the edge would otherwise stick out by up to a
// splat width and give the edge a staircase).
vtkSmartPointer<vtkActor> edgeMaskActor(const Region& region, double width_m) {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> strips;
  if (region.shape == Region::Shape::kCircle) {
    const int segments = 256;
    const double r0 = region.radius_m, r1 = region.radius_m + width_m;
    strips->InsertNextCell(2 * (segments + 1));
    for (int k = 0; k <= segments; ++k) {
      const double a = 2.0 * std::numbers::pi * k / segments;
      const double c = std::cos(a), s = std::sin(a);
      strips->InsertCellPoint(
          points->InsertNextPoint(region.centre_x_m + r0 * c, region.centre_y_m + r0 * s, 0.0));
      strips->InsertCellPoint(
          points->InsertNextPoint(region.centre_x_m + r1 * c, region.centre_y_m + r1 * s, 0.0));
    }
  } else {
    const double x0 = region.xmin_m, x1 = region.xmax_m, y0 = region.ymin_m, y1 = region.ymax_m;
    const double w = width_m;
    // Inner and outer corners, walked around once as a closed strip.
    const double inner[4][2] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    const double outer[4][2] = {
        {x0 - w, y0 - w}, {x1 + w, y0 - w}, {x1 + w, y1 + w}, {x0 - w, y1 + w}};
    strips->InsertNextCell(10);
    for (int k = 0; k <= 4; ++k) {
      strips->InsertCellPoint(points->InsertNextPoint(inner[k % 4][0], inner[k % 4][1], 0.0));
      strips->InsertCellPoint(points->InsertNextPoint(outer[k % 4][0], outer[k % 4][1], 0.0));
    }
  }
  vtkNew<vtkPolyData> band;
  band->SetPoints(points);
  band->SetStrips(strips);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(band);
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(1.0, 1.0, 1.0);
  actor->GetProperty()->LightingOff();
  actor->SetPosition(0.0, 0.0, 0.5e-3 * std::max(region.radius_m, 1e-3));
  return actor;
}

struct FrameView {
  double m_per_px, focal_x_m, focal_y_m, camera_distance_m;
};

// SolidView::automatic: see frame_renderer.hpp.
SolidView automaticCamera(const std::vector<Eigen::Vector3d>& initial, const SolidView& view) {
  SolidView c = view;
  if (initial.empty()) return c;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero(), lo = initial[0], hi = initial[0];
  for (const auto& p : initial) centroid += p, lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  centroid /= static_cast<double>(initial.size());
  Eigen::Vector3d d =
      Eigen::Vector3d(view.toward_m[0], view.toward_m[1], view.toward_m[2]) - centroid;
  if (!(d.norm() > 1e-9 * std::max(1.0, (hi - lo).norm()))) d = Eigen::Vector3d(1, 1, 1);
  d.normalize();
  // Up: the coordinate axis most nearly perpendicular to the line of sight (the first of ties).
  int up_axis = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(d[a]) < std::abs(d[up_axis]) - 1e-12) up_axis = a;
  Eigen::Vector3d up = Eigen::Vector3d::Unit(up_axis);
  up = (up - up.dot(d) * d).normalized();
  const double tilt = 35.0 * std::numbers::pi / 180.0;
  const Eigen::Vector3d side = d.cross(up);
  const Eigen::Vector3d eye =
      (std::cos(tilt) * d + std::sin(tilt) * (0.6 * up + 0.8 * side).normalized()).normalized();
  const double half_angle = 0.5 * view.view_angle_deg * std::numbers::pi / 180.0;
  const double distance = 0.55 * std::max((hi - lo).norm(), 1e-6) / std::tan(half_angle);
  const Eigen::Vector3d pos = centroid + distance * eye;
  const Eigen::Vector3d cam_up = (up - up.dot(eye) * eye).normalized();
  for (int a = 0; a < 3; ++a) {
    c.focus_m[a] = centroid[a];
    c.position_m[a] = pos[a];
    c.up[a] = cam_up[a];
  }
  return c;
}

// Parallel camera that fits the region's box into the picture left of the colour bar and below
// the heading, keeping the aspect ratio (1 m is as long in x as in y).
FrameView frameView(const FrameOptions& o) {
  double xmin, xmax, ymin, ymax;
  o.region.bounds(xmin, xmax, ymin, ymax);
  const double W = o.width_px, H = o.height_px;
  const double box_x0 = 0.04 * W, box_x1 = 0.77 * W, box_y0 = 0.05 * H, box_y1 = 0.90 * H;
  FrameView v;
  v.m_per_px = std::max((xmax - xmin) / (box_x1 - box_x0), (ymax - ymin) / (box_y1 - box_y0));
  v.focal_x_m = 0.5 * (xmin + xmax) + (0.5 * W - 0.5 * (box_x0 + box_x1)) * v.m_per_px;
  v.focal_y_m = 0.5 * (ymin + ymax) + (0.5 * H - 0.5 * (box_y0 + box_y1)) * v.m_per_px;
  v.camera_distance_m = 10.0 * std::max({xmax - xmin, ymax - ymin, 1e-6});
  return v;
}

// Sets up the renderer, draws and returns the picture.
// With `solid`: shaded spheres, no edge mask or outline, and the solid view's perspective camera.
vtkSmartPointer<vtkImageData> renderScene(const FrameOptions& o, vtkPolyData* subset,
                                          vtkScalarsToColors* lut, const ColourBar& legend,
                                          double time_s, double max_half_width_m,
                                          const SolidView* solid = nullptr) {
  if (o.width_px <= 0 || o.height_px <= 0) {
    throw std::invalid_argument("FrameRenderer: image size must be positive");
  }
  auto window = OffscreenContext::instance().makeRenderWindow(o.width_px, o.height_px);
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1.0, 1.0, 1.0);  // white, like the paper's figures
  window->AddRenderer(renderer);

  if (subset->GetNumberOfPoints() > 0) {
    vtkNew<vtkPointGaussianMapper> mapper;
    mapper->SetInputData(subset);
    mapper->SetLookupTable(lut);
    mapper->ScalarVisibilityOn();
    mapper->SetColorModeToMapScalars();
    mapper->UseLookupTableScalarRangeOn();
    mapper->SetScaleArray(kSplatArray);  // splat "radius" = half-width, per particle
    mapper->SetScaleFactor(1.0);
    mapper->EmissiveOff();  // opaque paint, not additive glow
    // Flat square: keep fragments with |offset| <= 1 in both directions. The default Gaussian
    // would blend and leave gaps; squares tile the lattice. The triangle must contain the
    // square's corners (radius sqrt(2)).
    if (solid != nullptr) {
      // A sphere imposter: a disk darkened towards its rim like a sphere lit from the viewer.
      mapper->SetSplatShaderCode(
          "//VTK::Color::Impl\n"
          "float r2 = dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy);\n"
          "if (r2 > 1.0) { discard; }\n"
          "float shade = 0.35 + 0.65 * sqrt(1.0 - r2);\n"
          "ambientColor *= shade;\n"
          "diffuseColor *= shade;\n");
    } else {
      mapper->SetSplatShaderCode(
          "//VTK::Color::Impl\n"
          "if (abs(offsetVCVSOutput.x) > 1.0 || abs(offsetVCVSOutput.y) > 1.0) { discard; }\n");
      mapper->SetTriangleScale(1.5f);
    }
    vtkNew<vtkActor> particles;
    particles->SetMapper(mapper);
    particles->GetProperty()->LightingOff();
    renderer->AddActor(particles);
  }
  if (solid == nullptr) renderer->AddActor(edgeMaskActor(o.region, 3.0 * max_half_width_m));
  if (o.outline_region && solid == nullptr) {
    renderer->AddActor(outlineActor(o.region, std::max(1.0, o.height_px / 500.0)));
  }
  if (legend.bar != nullptr) renderer->AddActor2D(legend.bar);
  renderer->AddActor2D(legend.title);
  for (const auto& entry : legend.entries) renderer->AddActor2D(entry);

  const int margin = fontSize(o, 0.02);
  if (!o.title.empty()) {
    vtkNew<vtkTextActor> title;
    title->SetInput(o.title.c_str());
    styleText(title->GetTextProperty(), fontSize(o, 0.03));
    title->GetTextProperty()->SetVerticalJustificationToTop();
    title->SetDisplayPosition(margin, o.height_px - margin);
    renderer->AddActor2D(title);
  }
  if (o.show_time) {
    vtkNew<vtkTextActor> time;
    time->SetInput(fmt::format("t = {:.1f} µs", time_s * 1e6).c_str());
    styleText(time->GetTextProperty(), fontSize(o, 0.03));
    time->GetTextProperty()->SetJustificationToRight();
    time->GetTextProperty()->SetVerticalJustificationToTop();
    time->SetDisplayPosition(o.width_px - margin, o.height_px - margin);
    renderer->AddActor2D(time);
  }

  if (solid != nullptr) {
    vtkCamera* camera = renderer->GetActiveCamera();
    camera->ParallelProjectionOff();
    camera->SetFocalPoint(solid->focus_m.data());
    camera->SetPosition(solid->position_m.data());
    camera->SetViewUp(solid->up.data());
    camera->SetViewAngle(solid->view_angle_deg);
    renderer->ResetCameraClippingRange();
    return OffscreenContext::capture(window);
  }
  const FrameView view = frameView(o);
  const double distance = view.camera_distance_m;
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->ParallelProjectionOn();
  camera->SetFocalPoint(view.focal_x_m, view.focal_y_m, 0.0);
  camera->SetPosition(view.focal_x_m, view.focal_y_m, distance);
  camera->SetViewUp(0.0, 1.0, 0.0);
  camera->SetParallelScale(0.5 * o.height_px * view.m_per_px);
  camera->SetClippingRange(0.5 * distance, 1.5 * distance);

  return OffscreenContext::capture(window);
}

}  // namespace

FrameRenderer::FrameRenderer(FrameOptions options) : options_(std::move(options)) {}

vtkSmartPointer<vtkImageData> FrameRenderer::renderField(vtkPolyData* particles,
                                                         const FieldStyle& style) const {
  vtkDataArray* field = particles->GetPointData()->GetArray(style.field.c_str());
  if (field == nullptr) {
    std::string available;
    for (int a = 0; a < particles->GetPointData()->GetNumberOfArrays(); ++a) {
      const char* name = particles->GetPointData()->GetArrayName(a);
      available += std::string(a ? ", " : "") + (name ? name : "?");
    }
    throw std::runtime_error("FrameRenderer: no point field \"" + style.field +
                             "\" (available: " + available + ")");
  }
  const int nc = field->GetNumberOfComponents();
  if (style.component >= nc) {
    throw std::runtime_error(fmt::format("FrameRenderer: field {} has {} components, asked for {}",
                                         style.field, nc, style.component));
  }
  const double dx = spacingFor(options_, particles);
  double max_half_width = 0.0;
  auto subset = subsetInRegion<vtkDoubleArray>(
      particles, options_.region, options_.splat_half_width_dx, particleExtent(particles, dx),
      [&](vtkIdType i) {
        if (nc == 1) return field->GetComponent(i, 0);
        if (style.component >= 0) return field->GetComponent(i, style.component);
        double sum = 0.0;
        for (int c = 0; c < nc; ++c) sum += field->GetComponent(i, c) * field->GetComponent(i, c);
        return std::sqrt(sum);
      },
      materialFilter(particles, style.only_materials), max_half_width);
  auto lut = rainbowLookupTable(style.min, style.max, style.bands);
  // The colour bar shows display units (e.g. GPa) with the same colours.
  auto display_lut = rainbowLookupTable(style.min * style.display_scale,
                                        style.max * style.display_scale, style.bands);
  auto bar = colourBar(options_, display_lut, colourBarTitle(style));
  return renderScene(options_, subset, lut, bar, timeOf(particles),
                     std::max(max_half_width, options_.splat_half_width_dx * dx));
}

vtkSmartPointer<vtkImageData> FrameRenderer::renderMaterials(vtkPolyData* particles) const {
  vtkDataArray* material = particles->GetPointData()->GetArray("material_id");
  if (material == nullptr) throw std::runtime_error("FrameRenderer: no int field material_id");
  vtkDataArray* failed = particles->GetPointData()->GetArray("failed");

  std::vector<std::string> names = stringsOf(particles, field_data::kMaterialNames);
  const double range[2] = {material->GetRange(0)[0], material->GetRange(0)[1]};
  const int count =
      std::max(static_cast<int>(names.size()),
               material->GetNumberOfTuples() > 0 ? static_cast<int>(range[1]) + 1 : 0);
  std::vector<Rgb> colours;
  for (int m = 0; m < count; ++m) {
    if (m >= static_cast<int>(names.size())) names.push_back(fmt::format("material {}", m));
    colours.push_back(materialColour(names[static_cast<std::size_t>(m)], m));
  }
  const int failed_category = count;
  if (failed != nullptr) {
    names.push_back("failed");
    colours.push_back(kFailedColour);
  }
  const double dx = spacingFor(options_, particles);
  double max_half_width = 0.0;
  auto subset = subsetInRegion<vtkIntArray>(
      particles, options_.region, options_.splat_half_width_dx, particleExtent(particles, dx),
      [&](vtkIdType i) {
        if (failed != nullptr && failed->GetComponent(i, 0) != 0.0) return failed_category;
        return static_cast<int>(material->GetComponent(i, 0));
      },
      [](vtkIdType) { return true; }, max_half_width);
  auto lut = categoricalLookupTable(colours, names);
  const ColourBar legend = categoricalLegend(options_, colours, names, "Material");
  return renderScene(options_, subset, lut, legend, timeOf(particles),
                     std::max(max_half_width, options_.splat_half_width_dx * dx));
}

vtkSmartPointer<vtkImageData> FrameRenderer::renderSolid(vtkPolyData* particles,
                                                         const FieldStyle& style,
                                                         const SolidView& view) const {
  vtkDataArray* field = particles->GetPointData()->GetArray(style.field.c_str());
  if (field == nullptr)
    throw std::runtime_error("FrameRenderer: no point field \"" + style.field + "\"");
  const int nc = field->GetNumberOfComponents();
  if (style.component >= nc)
    throw std::runtime_error(fmt::format("FrameRenderer: field {} has {} components, asked for {}",
                                         style.field, nc, style.component));
  const auto keep = materialFilter(particles, style.only_materials);
  const double half_width = options_.splat_half_width_dx * spacingFor(options_, particles);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkDoubleArray> values;
  values->SetName("frame_value");
  vtkNew<vtkDoubleArray> half_widths;
  half_widths->SetName(kSplatArray);
  const std::size_t copies = std::size_t{1} << view.mirrors.size();
  vtkDataArray* displacement = particles->GetPointData()->GetArray("displacement_m");
  if (displacement != nullptr && displacement->GetNumberOfComponents() != 3) displacement = nullptr;
  std::vector<Eigen::Vector3d> initial;  // x0 of every drawn point, for the automatic camera
  for (vtkIdType i = 0; i < particles->GetNumberOfPoints(); ++i) {
    if (!keep(i)) continue;
    double value = 0.0;
    if (nc == 1) {
      value = field->GetComponent(i, 0);
    } else if (style.component >= 0) {
      value = field->GetComponent(i, style.component);
    } else {
      for (int c = 0; c < nc; ++c) value += field->GetComponent(i, c) * field->GetComponent(i, c);
      value = std::sqrt(value);
    }
    double p[3], d[3] = {0.0, 0.0, 0.0};
    particles->GetPoint(i, p);
    if (displacement != nullptr) displacement->GetTuple(i, d);
    for (std::size_t mask = 0; mask < copies; ++mask) {
      double q[3] = {p[0], p[1], p[2]}, q0[3] = {p[0] - d[0], p[1] - d[1], p[2] - d[2]};
      for (std::size_t k = 0; k < view.mirrors.size(); ++k)
        if (mask & (std::size_t{1} << k)) {
          const auto [axis, offset] = view.mirrors[k];
          q[axis] = 2.0 * offset - q[axis];
          q0[axis] = 2.0 * offset - q0[axis];
        }
      points->InsertNextPoint(q);
      initial.emplace_back(q0[0], q0[1], q0[2]);
      values->InsertNextValue(value);
      half_widths->InsertNextValue(half_width);
    }
  }
  auto subset = splatSet(points, values, half_widths);
  auto lut = rainbowLookupTable(style.min, style.max, style.bands);
  auto display_lut = rainbowLookupTable(style.min * style.display_scale,
                                        style.max * style.display_scale, style.bands);
  auto bar = colourBar(options_, display_lut, colourBarTitle(style));
  const SolidView camera = view.automatic ? automaticCamera(initial, view) : view;
  return renderScene(options_, subset, lut, bar, timeOf(particles), half_width, &camera);
}

std::array<double, 2> FrameRenderer::pixelOf(double x_m, double y_m) const {
  const FrameView v = frameView(options_);
  return {0.5 * options_.width_px + (x_m - v.focal_x_m) / v.m_per_px,
          0.5 * options_.height_px + (y_m - v.focal_y_m) / v.m_per_px};
}

void FrameRenderer::writeField(vtkPolyData* particles, const FieldStyle& style,
                               const std::filesystem::path& png_path) const {
  writePng(renderField(particles, style), png_path);
}

void FrameRenderer::writeMaterials(vtkPolyData* particles,
                                   const std::filesystem::path& png_path) const {
  writePng(renderMaterials(particles), png_path);
}

void FrameRenderer::writeSolid(vtkPolyData* particles, const FieldStyle& style,
                               const SolidView& view, const std::filesystem::path& png_path) const {
  writePng(renderSolid(particles, style, view), png_path);
}

}  // namespace undex::render
