#include "render/poly_data.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTypeInt64Array.h>

namespace undex::render {

namespace {

// One vertex cell per point, built from offset/connectivity arrays in one go (fast for 10^6).
vtkSmartPointer<vtkCellArray> vertexCells(vtkIdType count) {
  vtkNew<vtkIdTypeArray> offsets;
  vtkNew<vtkIdTypeArray> connectivity;
  offsets->SetNumberOfValues(count + 1);
  connectivity->SetNumberOfValues(count);
  for (vtkIdType i = 0; i < count; ++i) {
    offsets->SetValue(i, i);
    connectivity->SetValue(i, i);
  }
  offsets->SetValue(count, count);
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->SetData(offsets, connectivity);
  return cells;
}

vtkSmartPointer<vtkStringArray> stringArray(const char* name,
                                            const std::vector<std::string>& values) {
  auto array = vtkSmartPointer<vtkStringArray>::New();
  array->SetName(name);
  array->SetNumberOfValues(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) {
    array->SetValue(static_cast<vtkIdType>(i), values[i]);
  }
  return array;
}

void setDouble(vtkFieldData* fd, const char* name, double value) {
  vtkNew<vtkDoubleArray> array;
  array->SetName(name);
  array->InsertNextValue(value);
  fd->AddArray(array);
}

void setInt(vtkFieldData* fd, const char* name, int value) {
  vtkNew<vtkIntArray> array;
  array->SetName(name);
  array->InsertNextValue(value);
  fd->AddArray(array);
}

}  // namespace

vtkSmartPointer<vtkPolyData> toPolyData(const ParticleView& view, bool mirror_full_model,
                                        ViewData data) {
  const auto n = static_cast<vtkIdType>(view.count);
  if (n > 0 && view.position_m == nullptr) {
    throw std::invalid_argument("toPolyData: ParticleView has particles but no positions");
  }
  const bool borrow = data == ViewData::Borrow;
  // VTK's SetArray takes a non-const pointer; with save = 1 it never writes to or frees it.
  auto fill = [&](auto* array, const auto* values, int components) {
    array->SetNumberOfComponents(components);
    if (borrow) {
      using T = std::remove_const_t<std::remove_pointer_t<decltype(values)>>;
      array->SetArray(const_cast<T*>(values), components * n, /*save=*/1);
    } else {
      array->SetNumberOfTuples(n);
      std::copy(values, values + components * n, array->GetPointer(0));
    }
  };
  vtkNew<vtkDoubleArray> xyz;
  fill(xyz.GetPointer(), view.position_m, 3);
  vtkNew<vtkPoints> points;
  points->SetData(xyz);

  auto particles = vtkSmartPointer<vtkPolyData>::New();
  particles->SetPoints(points);
  particles->SetVerts(vertexCells(n));

  vtkPointData* pd = particles->GetPointData();
  for (const FieldRef& field : view.fields) {
    if (field.data == nullptr && n > 0) {
      throw std::invalid_argument("toPolyData: field " + field.name + " has no data");
    }
    vtkNew<vtkDoubleArray> array;
    array->SetName(field.name.c_str());
    fill(array.GetPointer(), field.data, field.components);
    pd->AddArray(array);
  }
  for (const IntFieldRef& field : view.int_fields) {
    if (field.data == nullptr && n > 0) {
      throw std::invalid_argument("toPolyData: int field " + field.name + " has no data");
    }
    vtkNew<vtkIntArray> array;
    array->SetName(field.name.c_str());
    fill(array.GetPointer(), field.data, 1);
    pd->AddArray(array);
  }

  vtkFieldData* fd = particles->GetFieldData();
  setDouble(fd, field_data::kTime, view.time_s);
  vtkNew<vtkTypeInt64Array> step;
  step->SetName(field_data::kStep);
  step->InsertNextValue(view.step);
  fd->AddArray(step);
  setDouble(fd, field_data::kParticleSpacing, view.particle_spacing_m);
  fd->AddArray(stringArray(field_data::kMaterialNames, view.material_names));
  fd->AddArray(stringArray(field_data::kBodyNames, view.body_names));
  fd->AddArray(stringArray(field_data::kCaseName, {view.case_name}));
  setInt(fd, field_data::kMirrored, 0);

  return mirror_full_model ? mirrorAboutYAxis(particles) : particles;
}

vtkSmartPointer<vtkPolyData> mirrorAboutYAxis(vtkPolyData* half) {
  const vtkIdType n = half->GetNumberOfPoints();
  vtkNew<vtkDoubleArray> xyz;
  xyz->SetNumberOfComponents(3);
  xyz->SetNumberOfTuples(2 * n);
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    half->GetPoint(i, p);
    xyz->SetTuple(i, p);
    p[0] = -p[0];
    xyz->SetTuple(n + i, p);
  }
  vtkNew<vtkPoints> points;
  points->SetData(xyz);

  auto full = vtkSmartPointer<vtkPolyData>::New();
  full->SetPoints(points);
  full->SetVerts(vertexCells(2 * n));

  vtkPointData* in = half->GetPointData();
  for (int a = 0; a < in->GetNumberOfArrays(); ++a) {
    vtkDataArray* source = in->GetArray(a);
    if (source == nullptr) continue;  // not numeric (never written by toPolyData)
    const int nc = source->GetNumberOfComponents();
    // Components that change sign under x -> -x: v_x for vectors; xy and xz for tensors.
    std::vector<int> flip;
    if (nc == 3) flip = {0};
    if (nc == 6) flip = {3, 5};
    vtkSmartPointer<vtkDataArray> target;
    target.TakeReference(source->NewInstance());
    target->SetName(source->GetName());
    target->SetNumberOfComponents(nc);
    target->SetNumberOfTuples(2 * n);
    for (vtkIdType i = 0; i < n; ++i) {
      target->SetTuple(i, i, source);
      target->SetTuple(n + i, i, source);
      for (int c : flip) target->SetComponent(n + i, c, -source->GetComponent(i, c));
    }
    full->GetPointData()->AddArray(target);
  }

  full->GetFieldData()->DeepCopy(half->GetFieldData());
  full->GetFieldData()->RemoveArray(field_data::kMirrored);
  setInt(full->GetFieldData(), field_data::kMirrored, 1);
  return full;
}

vtkSmartPointer<vtkPolyData> revolveAboutAxis(vtkPolyData* half, int sectors, double axis_radius) {
  if (sectors < 1) throw std::invalid_argument("revolveAboutAxis: sectors must be at least 1");
  if (isMirrored(half))
    throw std::invalid_argument("revolveAboutAxis: the input is mirrored, not an r-z half-plane");
  const vtkIdType n = half->GetNumberOfPoints();
  // Source point and sector of every output point: sector 0 all, then the off-axis ones.
  std::vector<vtkIdType> off_axis;
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    half->GetPoint(i, p);
    if (!(p[0] < axis_radius)) off_axis.push_back(i);
  }
  const vtkIdType total = n + static_cast<vtkIdType>(off_axis.size()) * (sectors - 1);
  std::vector<double> cos_k(static_cast<std::size_t>(sectors)),
      sin_k(static_cast<std::size_t>(sectors));
  for (int k = 0; k < sectors; ++k) {
    const double theta = 2.0 * std::numbers::pi * k / sectors;
    cos_k[static_cast<std::size_t>(k)] = k == 0 ? 1.0 : std::cos(theta);
    sin_k[static_cast<std::size_t>(k)] = k == 0 ? 0.0 : std::sin(theta);
  }
  // Visits every output point in order: f(output index, source index, cos θ, sin θ).
  auto forEachCopy = [&](auto&& f) {
    vtkIdType out = 0;
    for (vtkIdType i = 0; i < n; ++i) f(out++, i, 1.0, 0.0);
    for (int k = 1; k < sectors; ++k)
      for (vtkIdType i : off_axis)
        f(out++, i, cos_k[static_cast<std::size_t>(k)], sin_k[static_cast<std::size_t>(k)]);
  };
  // Components (r, z, θ) of the half-plane into Cartesian (X, Y, Z), Z the axis.
  auto rotateVector = [](const double a[3], double c, double s, double out[3]) {
    out[0] = a[0] * c - a[2] * s;
    out[1] = a[0] * s + a[2] * c;
    out[2] = a[1];
  };
  // Symmetric tensor: T' = Q T Qᵀ with Q's columns e_r = (c, s, 0), e_z = (0, 0, 1),
  // e_θ = (−s, c, 0), T in (r, z, θ) from the view's xx yy zz xy yz xz.
  auto rotateTensor = [](const double t[6], double c, double s, double out[6]) {
    const double T[3][3] = {{t[0], t[3], t[5]}, {t[3], t[1], t[4]}, {t[5], t[4], t[2]}};
    const double Q[3][3] = {{c, 0.0, -s}, {s, 0.0, c}, {0.0, 1.0, 0.0}};
    double R[3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        double sum = 0.0;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) sum += Q[a][i] * T[i][j] * Q[b][j];
        R[a][b] = sum;
      }
    out[0] = R[0][0], out[1] = R[1][1], out[2] = R[2][2];
    out[3] = R[0][1], out[4] = R[1][2], out[5] = R[0][2];
  };

  vtkNew<vtkDoubleArray> xyz;
  xyz->SetNumberOfComponents(3);
  xyz->SetNumberOfTuples(total);
  forEachCopy([&](vtkIdType o, vtkIdType i, double c, double s) {
    double p[3], q[3];
    half->GetPoint(i, p);
    rotateVector(p, c, s, q);
    xyz->SetTuple(o, q);
  });
  vtkNew<vtkPoints> points;
  points->SetData(xyz);
  auto full = vtkSmartPointer<vtkPolyData>::New();
  full->SetPoints(points);
  full->SetVerts(vertexCells(total));

  vtkPointData* in = half->GetPointData();
  for (int a = 0; a < in->GetNumberOfArrays(); ++a) {
    vtkDataArray* source = in->GetArray(a);
    if (source == nullptr) continue;  // not numeric (never written by toPolyData)
    const int nc = source->GetNumberOfComponents();
    vtkSmartPointer<vtkDataArray> target;
    target.TakeReference(source->NewInstance());
    target->SetName(source->GetName());
    target->SetNumberOfComponents(nc);
    target->SetNumberOfTuples(total);
    forEachCopy([&](vtkIdType o, vtkIdType i, double c, double s) {
      if (nc == 3 || nc == 6) {
        double t[6], r[6];
        source->GetTuple(i, t);
        if (nc == 3)
          rotateVector(t, c, s, r);
        else
          rotateTensor(t, c, s, r);
        target->SetTuple(o, r);
      } else {
        target->SetTuple(o, i, source);
      }
    });
    full->GetPointData()->AddArray(target);
  }
  full->GetFieldData()->DeepCopy(half->GetFieldData());
  setInt(full->GetFieldData(), field_data::kRevolvedSectors, sectors);
  return full;
}

vtkSmartPointer<vtkPolyData> cutPlaneSlice(vtkPolyData* volume, int axis, double offset,
                                           double half_width) {
  if (axis < 0 || axis > 2) throw std::invalid_argument("cutPlaneSlice: axis must be 0, 1 or 2");
  // (u, v, n): the in-plane axes, then the normal.
  const int perm[3] = {axis == 0 ? 1 : 0, axis == 2 ? 1 : 2, axis};
  vtkPointData* in = volume->GetPointData();
  vtkDataArray* rho = in->GetArray("density_kg_m3");
  vtkDataArray* mass_in = in->GetArray(point_arrays::kMass3d);
  std::vector<vtkIdType> kept;
  for (vtkIdType i = 0; i < volume->GetNumberOfPoints(); ++i) {
    double p[3];
    volume->GetPoint(i, p);
    // An expanded particle (detonation products) reaches the plane from further away: its cube
    // of side V^(1/3).
    double reach = half_width;
    if (rho != nullptr && mass_in != nullptr) {
      const double v = mass_in->GetComponent(i, 0) / rho->GetComponent(i, 0);
      if (v > 0.0 && std::isfinite(v)) reach = std::max(reach, std::cbrt(v));
    }
    if (std::abs(p[axis] - offset) < reach) kept.push_back(i);
  }
  const auto n = static_cast<vtkIdType>(kept.size());
  vtkNew<vtkDoubleArray> xyz;
  xyz->SetNumberOfComponents(3);
  xyz->SetNumberOfTuples(n);
  for (vtkIdType o = 0; o < n; ++o) {
    double p[3];
    volume->GetPoint(kept[static_cast<std::size_t>(o)], p);
    xyz->SetTuple3(o, p[perm[0]], p[perm[1]], 0.0);
  }
  vtkNew<vtkPoints> points;
  points->SetData(xyz);
  auto cut = vtkSmartPointer<vtkPolyData>::New();
  cut->SetPoints(points);
  cut->SetVerts(vertexCells(n));
  // The view's tensor order xx yy zz xy yz xz as (row, column) pairs.
  const int ti[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {1, 2}, {0, 2}};
  auto tensorIndex = [&](int a, int b) {
    for (int k = 0; k < 6; ++k)
      if ((ti[k][0] == a && ti[k][1] == b) || (ti[k][0] == b && ti[k][1] == a)) return k;
    return 0;
  };
  for (int a = 0; a < in->GetNumberOfArrays(); ++a) {
    vtkDataArray* source = in->GetArray(a);
    if (source == nullptr) continue;
    const int nc = source->GetNumberOfComponents();
    vtkSmartPointer<vtkDataArray> target;
    target.TakeReference(source->NewInstance());
    const bool mass = rho != nullptr && source == mass_in;
    target->SetName(mass ? point_arrays::kMass : source->GetName());
    target->SetNumberOfComponents(nc);
    target->SetNumberOfTuples(n);
    for (vtkIdType o = 0; o < n; ++o) {
      const vtkIdType i = kept[static_cast<std::size_t>(o)];
      if (nc == 3 || nc == 6) {
        double t[6], r[6];
        source->GetTuple(i, t);
        if (nc == 3)
          for (int k = 0; k < 3; ++k) r[k] = t[perm[k]];
        else
          for (int k = 0; k < 6; ++k) r[k] = t[tensorIndex(perm[ti[k][0]], perm[ti[k][1]])];
        target->SetTuple(o, r);
      } else if (mass && nc == 1) {
        // ρ V^(2/3): the renderer's m/ρ is then V^(2/3), the cut's area of a particle of volume V.
        const double m = source->GetComponent(i, 0), r = rho->GetComponent(i, 0);
        target->SetComponent(o, 0,
                             m > 0.0 && r > 0.0 ? r * std::cbrt(m / r) * std::cbrt(m / r) : m);
      } else {
        target->SetTuple(o, i, source);
      }
    }
    cut->GetPointData()->AddArray(target);
  }
  cut->GetFieldData()->DeepCopy(volume->GetFieldData());
  return cut;
}

double timeOf(vtkPolyData* particles, double fallback) {
  vtkDataArray* a = particles->GetFieldData()->GetArray(field_data::kTime);
  return a != nullptr && a->GetNumberOfTuples() > 0 ? a->GetComponent(0, 0) : fallback;
}

long stepOf(vtkPolyData* particles, long fallback) {
  vtkDataArray* a = particles->GetFieldData()->GetArray(field_data::kStep);
  return a != nullptr && a->GetNumberOfTuples() > 0 ? static_cast<long>(a->GetComponent(0, 0))
                                                    : fallback;
}

double particleSpacingOf(vtkPolyData* particles, double fallback) {
  vtkDataArray* a = particles->GetFieldData()->GetArray(field_data::kParticleSpacing);
  const double dx = a != nullptr && a->GetNumberOfTuples() > 0 ? a->GetComponent(0, 0) : 0.0;
  return dx > 0.0 ? dx : fallback;
}

std::vector<std::string> stringsOf(vtkPolyData* particles, const char* array_name) {
  std::vector<std::string> out;
  auto* a = vtkStringArray::SafeDownCast(particles->GetFieldData()->GetAbstractArray(array_name));
  if (a == nullptr) return out;
  for (vtkIdType i = 0; i < a->GetNumberOfValues(); ++i) out.push_back(a->GetValue(i));
  return out;
}

bool isMirrored(vtkPolyData* particles) {
  vtkDataArray* a = particles->GetFieldData()->GetArray(field_data::kMirrored);
  return a != nullptr && a->GetNumberOfTuples() > 0 && a->GetComponent(0, 0) != 0.0;
}

}  // namespace undex::render
