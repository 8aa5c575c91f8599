// See analyse.hpp.
#include "app/analyse.hpp"

#include <cmath>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <unordered_map>

#include <fmt/core.h>

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include "analysis/damage_tracker.hpp"
#include "app/analysis_output.hpp"
#include "case/case_file.hpp"
#include "core/error.hpp"
#include "render/poly_data.hpp"
#include "render/pvd.hpp"
#include "render/render_series.hpp"

namespace undex::app {
namespace fs = std::filesystem;
namespace {

vtkDataArray* requireArray(vtkPolyData* poly, const char* name, const fs::path& file) {
  vtkDataArray* a = poly->GetPointData()->GetArray(name);
  if (!a)
    throw InputError(file.string(), 0, name, "the series file has no point array of this name");
  return a;
}

// Key of an initial position on a 1 µm grid: particles are ≥ 1 mm apart, so keys are unique and
// a position rebuilt as x − (x − x0) (round-off ~1e-15 m) finds its key.
long long keyOf(const Vec2& x0) {
  return std::llround(x0.x() * 1e6) * 100'000'000LL + std::llround(x0.y() * 1e6);
}

}  // namespace

int analyseSeries(const fs::path& folder) {
  const fs::path case_file = folder / "case.toml";
  std::ifstream in(case_file);
  if (!in) throw InputError(case_file.string(), 0, "", "no case.toml: not an undex output folder");
  std::stringstream text;
  text << in.rdbuf();
  Scene scene = parseCase(text.str(), case_file.string());
  if (scene.numerics.geometry == GeometryKind::ThreeD)
    throw InputError(case_file.string(), 0, "numerics.geometry",
                     "undex analyse recomputes the plane and r-z damage metrics from a series; a "
                     "3D run writes its damage.csv (dish, plastic and failed area) while it runs "
                     "(README, 3D)");
  scene.numerics.dx_m = runInfoDx(folder, scene.numerics.dx_m);  // dx after --resolution
  const fs::path pvd = folder / "particles.pvd";
  if (!fs::exists(pvd)) throw InputError(pvd.string(), 0, "", "no particle series to analyse");
  const std::vector<render::PvdEntry> entries = render::readPvd(pvd);
  if (entries.empty()) throw InputError(pvd.string(), 0, "", "the collection lists no files");

  std::unordered_map<long long, int> id_of;  // initial position → id (index in the first frame)
  std::unique_ptr<analysis::DamageTracker> tracker;
  Particles<2> P;
  for (std::size_t f = 0; f < entries.size(); ++f) {
    const fs::path file = folder / entries[f].file;
    vtkSmartPointer<vtkPolyData> poly;  // a .vtp, or an MPI run's .pvtp and its pieces
    try {
      poly = render::readParticleFile(file);
    } catch (const std::runtime_error&) {
    }
    if (!poly || poly->GetNumberOfPoints() == 0)
      throw InputError(file.string(), 0, "", "cannot read this series file");
    vtkDataArray* disp = requireArray(poly, "displacement_m", file);
    vtkDataArray* pres = requireArray(poly, "pressure_Pa", file);
    vtkDataArray* eps = requireArray(poly, "plastic_strain", file);
    vtkDataArray* failed = requireArray(poly, "failed", file);
    vtkDataArray* body = requireArray(poly, "body_id", file);
    vtkDataArray* mat = requireArray(poly, "material_id", file);
    const vtkIdType n = poly->GetNumberOfPoints();
    // A mirrored full model holds the computed half and its image: keep the kept side only (the
    // half model's x ≤ c; in r–z the axis plane keeps r ≥ 0).
    std::optional<SymmetryPlane> mirror;
    for (const SymmetryPlane& pl : scene.numerics.symmetry)
      if (pl.axis == 0) mirror = pl;
    std::vector<vtkIdType> keep;
    keep.reserve(n);
    for (vtkIdType k = 0; k < n; ++k) {
      const double x0 = poly->GetPoint(k)[0] - disp->GetComponent(k, 0);
      if (!mirror || mirror->keeps(x0)) keep.push_back(k);
    }
    P.resize(keep.size());
    P.n_real = keep.size();
    for (std::size_t i = 0; i < keep.size(); ++i) {
      const vtkIdType k = keep[i];
      const double* xyz = poly->GetPoint(k);
      P.x[i] = Vec2(xyz[0], xyz[1]);
      P.x0[i] = P.x[i] - Vec2(disp->GetComponent(k, 0), disp->GetComponent(k, 1));
      P.p[i] = pres->GetComponent(k, 0);
      P.eps_p[i] = eps->GetComponent(k, 0);
      P.failed[i] = static_cast<int>(failed->GetComponent(k, 0));
      P.body[i] = static_cast<int>(body->GetComponent(k, 0));
      P.mat[i] = static_cast<int>(mat->GetComponent(k, 0));
      const long long key = keyOf(P.x0[i]);
      if (f == 0) id_of.emplace(key, static_cast<int>(i));
      const auto it = id_of.find(key);
      if (it == id_of.end())
        throw InputError(file.string(), 0, "displacement_m",
                         fmt::format("a particle whose initial position ({:.6g}, {:.6g}) m is "
                                     "not in the first frame: not one series",
                                     P.x0[i].x(), P.x0[i].y()));
      P.id[i] = it->second;
    }
    if (f == 0) tracker = std::make_unique<analysis::DamageTracker>(scene, P);
    if (!tracker->active()) {
      fmt::print("undex analyse: case '{}' has no shell body: no damage metrics\n", scene.name);
      return 0;
    }
    tracker->afterStep(P);  // peak pressures at output times only (see analyse.hpp)
    tracker->observe(entries[f].time_s, P);
  }
  writeDamageOutputs(folder, scene, *tracker, /*plots=*/true);
  fmt::print("undex analyse: {} frames of '{}' → {}\n", entries.size(), scene.name,
             (folder / "damage.csv").string());
  return 0;
}

}  // namespace undex::app
