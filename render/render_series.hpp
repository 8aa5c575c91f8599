// Re-render a finished (or running) case from its .vtp series: frames and montages.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "render/frame_renderer.hpp"

#include <vtkSmartPointer.h>

class vtkPolyData;

namespace undex::render {

// One kind of field frame, e.g. pressure in the circle around the contact point.
struct FieldFrameSettings {
  std::string file_stem;  // frames/<file_stem>_NNNNN.png, frames/montage_<file_stem>.png
  FieldStyle style;
  Region region;
};

// Defaults follow the paper's single-hull scene (shell outer radius 3.528 m, contact point at
// (0, -3.528)): pressure 0-2 GPa in a circle of 0.5 m around the contact point; equivalent
// plastic strain 0-0.5 of the steel particles in the rectangle |x| <= 1 m, -3.9 <= y <= -3.1 m;
// material map in the same rectangle. The lead fills these from the case file.
struct RenderSettings {
  int width_px = 800;
  int height_px = 800;  // used as is for circles; see fit_height_to_region
  // Rectangles get heightForRegion(width_px, region) instead of height_px, so a flat strip
  // (e.g. 2 m × 0.8 m) is not lost in white space.
  bool fit_height_to_region = true;
  // Half models (files with field data mirrored = 0) are mirrored about x = 0 before drawing.
  bool mirror_full_model = true;
  // 3D series: the frames show the cut of the particles within cut_half_width_m of the plane
  // normal to cut_axis at cut_offset_m (cutPlaneSlice); cut_axis < 0: a plane series, drawn whole.
  int cut_axis = -1;
  double cut_offset_m = 0.0, cut_half_width_m = 0.0;
  // 3D series: besides the cut's frames, a perspective view of the structure
  // (FrameRenderer::renderSolid), frames/solid_NNNNN.png and montage_solid.png; no view: none.
  std::optional<SolidView> solid_view;
  FieldStyle solid_style;
  std::vector<FieldFrameSettings> field_frames = defaultFieldFrames();
  bool material_map = true;
  Region material_region = Region::rectangle(-1.0, 1.0, -3.9, -3.1);
  std::string title;  // heading on every frame, e.g. the case name; empty: none
  double splat_half_width_dx = 0.55;
  // Montage panels: the frame nearest each time. Empty: up to 4 frames evenly spread over the
  // series (first and last included). Montages need at least 2 frames.
  std::vector<double> montage_times_s;
  int montage_columns = 4;

  static std::vector<FieldFrameSettings> defaultFieldFrames();
};

struct RenderSeriesResult {
  std::vector<std::filesystem::path> frames;
  std::vector<std::filesystem::path> montages;
};

// Reads <case_output_dir>/particles.pvd (or, without it, every vtp/*.vtp sorted by name, time
// from their TimeValue field data) with vtkXMLPolyDataReader and writes into
// <case_output_dir>/frames/: <stem>_NNNNN.png per field frame kind, material_NNNNN.png, and
// montage_<stem>.png / montage_material.png. NNNNN is the series index. Throws
// std::runtime_error if there is no series or a file cannot be read.
// `frames_exist`: the frames were rendered during the run (renderFrame); only make montages.
RenderSeriesResult renderSeries(const std::filesystem::path& case_output_dir,
                                const RenderSettings& settings = {}, bool frames_exist = false);

// One file of a series: a .vtp, or a .pvtp with its pieces (an MPI run's output) read as one
// data set. Throws std::runtime_error naming the file if it is missing or unreadable.
vtkSmartPointer<vtkPolyData> readParticleFile(const std::filesystem::path& path);

// Renders the frames of one particle state (series index `index`) into `frames_dir`: what
// `undex run` calls at each output time. Returns the PNG paths (field frames, then material).
std::vector<std::filesystem::path> renderFrame(vtkPolyData* particles, std::size_t index,
                                               const std::filesystem::path& frames_dir,
                                               const RenderSettings& settings);

// Picks, for each wanted time, the index of the nearest entry of `times_s` (sorted unique
// result). With no wanted times: up to `count` indices evenly spread, first and last included.
std::vector<std::size_t> pickFrames(const std::vector<double>& times_s,
                                    const std::vector<double>& wanted_s, std::size_t count = 4);

}  // namespace undex::render
