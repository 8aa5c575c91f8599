#include "render/poly_data.hpp"

#include <stdexcept>
#include <type_traits>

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
