#include "render/render_series.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLPPolyDataReader.h>
#include <vtkXMLPolyDataReader.h>

#include "render/atomic_file.hpp"
#include "render/montage.hpp"
#include "render/poly_data.hpp"
#include "render/pvd.hpp"

namespace undex::render {

namespace fs = std::filesystem;

std::vector<FieldFrameSettings> RenderSettings::defaultFieldFrames() {
  FieldFrameSettings pressure;
  pressure.file_stem = "pressure";
  pressure.style = FieldStyle{};  // pressure_Pa, 0-2 GPa shown in GPa
  pressure.region = Region::circle(0.0, -3.528, 0.5);

  FieldFrameSettings strain;
  strain.file_stem = "plastic_strain";
  strain.style = FieldStyle{.field = "plastic_strain",
                            .component = -1,
                            .min = 0.0,
                            .max = 0.5,
                            .display_scale = 1.0,
                            .title = "Equivalent plastic strain",
                            .unit = "-",
                            .bands = 0,
                            .only_materials = {"steel"}};
  strain.region = Region::rectangle(-1.0, 1.0, -3.9, -3.1);
  return {pressure, strain};
}

std::vector<std::size_t> pickFrames(const std::vector<double>& times_s,
                                    const std::vector<double>& wanted_s, std::size_t count) {
  std::set<std::size_t> picked;
  if (times_s.empty()) return {};
  if (wanted_s.empty()) {
    const std::size_t n = times_s.size();
    const std::size_t k = std::min(count, n);
    for (std::size_t i = 0; i < k; ++i) picked.insert(k == 1 ? 0 : i * (n - 1) / (k - 1));
  } else {
    for (double t : wanted_s) {
      std::size_t best = 0;
      for (std::size_t i = 1; i < times_s.size(); ++i) {
        if (std::abs(times_s[i] - t) < std::abs(times_s[best] - t)) best = i;
      }
      picked.insert(best);
    }
  }
  return {picked.begin(), picked.end()};
}

namespace {

struct SeriesFile {
  double time_s;
  fs::path path;
};

std::vector<SeriesFile> listSeries(const fs::path& dir) {
  std::vector<SeriesFile> files;
  const fs::path pvd = dir / "particles.pvd";
  if (fs::exists(pvd)) {
    for (const PvdEntry& e : readPvd(pvd)) files.push_back({e.time_s, dir / e.file});
    return files;
  }
  // No collection (e.g. copied files): every vtp/*.vtp, time read from the file itself below.
  if (fs::is_directory(dir / "vtp")) {
    for (const auto& entry : fs::directory_iterator(dir / "vtp")) {
      if (entry.path().extension() == ".vtp" && entry.path().filename().string()[0] != '.') {
        files.push_back({std::nan(""), entry.path()});
      }
    }
    std::sort(files.begin(), files.end(),
              [](const SeriesFile& a, const SeriesFile& b) { return a.path < b.path; });
  }
  return files;
}

int frameHeight(const RenderSettings& s, const Region& region) {
  if (!s.fit_height_to_region || region.shape != Region::Shape::kRectangle) return s.height_px;
  return heightForRegion(s.width_px, region);
}

vtkSmartPointer<vtkPolyData> readVtp(const fs::path& path) {
  return readParticleFile(path);
}

}  // namespace

vtkSmartPointer<vtkPolyData> readParticleFile(const fs::path& path) {
  if (!fs::is_regular_file(path)) throw std::runtime_error("missing series file " + path.string());
  auto read = [&](auto reader) -> vtkSmartPointer<vtkPolyData> {
    reader->SetFileName(path.c_str());
    reader->Update();
    if (reader->GetErrorCode() != 0 || reader->GetOutput() == nullptr)
      throw std::runtime_error("cannot read " + path.string());
    return reader->GetOutput();
  };
  if (path.extension() == ".pvtp") return read(vtkSmartPointer<vtkXMLPPolyDataReader>::New());
  return read(vtkSmartPointer<vtkXMLPolyDataReader>::New());
}

std::vector<std::filesystem::path> renderFrame(vtkPolyData* input, std::size_t index,
                                               const fs::path& frames_dir,
                                               const RenderSettings& settings) {
  ensureDirectory(frames_dir);
  FrameOptions base;
  base.width_px = settings.width_px;
  base.height_px = settings.height_px;
  base.title = settings.title;
  base.splat_half_width_dx = settings.splat_half_width_dx;
  vtkSmartPointer<vtkPolyData> particles = input;
  fs::path solid_png;
  if (settings.solid_view) {  // from the whole 3D set, before the cut
    FrameOptions options = base;
    options.height_px = static_cast<int>(std::lround(0.75 * base.width_px));
    solid_png = frames_dir / fmt::format("solid_{:05d}.png", index);
    FrameRenderer(options).writeSolid(input, settings.solid_style, *settings.solid_view, solid_png);
  }
  if (settings.cut_axis >= 0)
    particles = cutPlaneSlice(particles, settings.cut_axis, settings.cut_offset_m,
                              settings.cut_half_width_m);
  if (settings.mirror_full_model && !isMirrored(particles)) particles = mirrorAboutYAxis(particles);
  std::vector<fs::path> written;
  for (const auto& f : settings.field_frames) {
    FrameOptions options = base;
    options.region = f.region;
    options.height_px = frameHeight(settings, f.region);
    const fs::path png = frames_dir / fmt::format("{}_{:05d}.png", f.file_stem, index);
    FrameRenderer(options).writeField(particles, f.style, png);
    written.push_back(png);
  }
  if (settings.material_map) {
    FrameOptions options = base;
    options.region = settings.material_region;
    options.height_px = frameHeight(settings, settings.material_region);
    const fs::path png = frames_dir / fmt::format("material_{:05d}.png", index);
    FrameRenderer(options).writeMaterials(particles, png);
    written.push_back(png);
  }
  if (!solid_png.empty()) written.push_back(solid_png);
  return written;
}

RenderSeriesResult renderSeries(const fs::path& case_output_dir, const RenderSettings& settings,
                                bool frames_exist) {
  const std::vector<SeriesFile> files = listSeries(case_output_dir);
  if (files.empty()) {
    throw std::runtime_error("no particle series (particles.pvd or vtp/*.vtp) in " +
                             case_output_dir.string());
  }
  const fs::path frames_dir = case_output_dir / "frames";
  ensureDirectory(frames_dir);

  // Frame paths per kind (field stems, then "material"), indexed like `files`.
  std::vector<std::string> kinds;
  for (const auto& f : settings.field_frames) kinds.push_back(f.file_stem);
  if (settings.material_map) kinds.push_back("material");
  if (settings.solid_view) kinds.push_back("solid");
  std::vector<std::vector<fs::path>> paths(kinds.size());
  std::vector<double> times;

  RenderSeriesResult result;
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::vector<fs::path> written;
    if (frames_exist && !std::isnan(files[i].time_s)) {
      // Frames rendered while the run went: only collect their names (for the montages).
      times.push_back(files[i].time_s);
      for (const auto& f : settings.field_frames)
        written.push_back(frames_dir / fmt::format("{}_{:05d}.png", f.file_stem, i));
      if (settings.material_map)
        written.push_back(frames_dir / fmt::format("material_{:05d}.png", i));
      if (settings.solid_view) written.push_back(frames_dir / fmt::format("solid_{:05d}.png", i));
    } else {
      vtkSmartPointer<vtkPolyData> particles = readVtp(files[i].path);
      times.push_back(std::isnan(files[i].time_s) ? timeOf(particles) : files[i].time_s);
      written = renderFrame(particles, i, frames_dir, settings);
    }
    for (std::size_t k = 0; k < written.size(); ++k) {
      paths[k].push_back(written[k]);
      result.frames.push_back(written[k]);
    }
  }

  const std::vector<std::size_t> chosen = pickFrames(times, settings.montage_times_s);
  if (chosen.size() >= 2) {
    for (std::size_t k = 0; k < kinds.size(); ++k) {
      std::vector<fs::path> panels;
      for (std::size_t i : chosen) panels.push_back(paths[k][i]);
      const fs::path out = frames_dir / ("montage_" + kinds[k] + ".png");
      montage(panels, settings.montage_columns, out);
      result.montages.push_back(out);
    }
  }
  return result;
}

}  // namespace undex::render
