#include "render/colour_maps.hpp"

#include <algorithm>
#include <cctype>

#include <vtkLookupTable.h>
#include <vtkVariant.h>

namespace undex::render {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool has(const std::string& text, const char* part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

vtkSmartPointer<vtkLookupTable> rainbowLookupTable(double min, double max, int bands) {
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->SetNumberOfTableValues(bands > 0 ? bands : 256);
  lut->SetHueRange(2.0 / 3.0, 0.0);  // HSV hue: blue (2/3) down to red (0)
  lut->SetSaturationRange(1.0, 1.0);
  lut->SetValueRange(1.0, 1.0);
  lut->SetRange(min, max);
  lut->SetRampToLinear();
  lut->Build();
  return lut;
}

Rgb materialColour(const std::string& material_name, int material_index) {
  const std::string name = lower(material_name);
  if (has(name, "tnt") || has(name, "product") || has(name, "explosive") || has(name, "charge")) {
    return {0.80, 0.55, 0.30};  // orange-grey: detonation products
  }
  if (has(name, "water")) return {0.25, 0.50, 0.90};
  if (has(name, "steel") || has(name, "shell") || has(name, "hull")) return {0.55, 0.57, 0.60};
  if (has(name, "air") || has(name, "gas")) return {0.80, 0.93, 0.97};
  static const Rgb palette[] = {{0.30, 0.65, 0.30}, {0.60, 0.35, 0.70}, {0.90, 0.80, 0.20},
                                {0.40, 0.75, 0.80}, {0.55, 0.35, 0.20}, {0.95, 0.55, 0.75}};
  const int n = static_cast<int>(std::size(palette));
  return palette[((material_index % n) + n) % n];
}

vtkSmartPointer<vtkLookupTable> categoricalLookupTable(const std::vector<Rgb>& colours,
                                                       const std::vector<std::string>& labels) {
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  const auto n = static_cast<vtkIdType>(colours.size());
  lut->SetNumberOfTableValues(std::max<vtkIdType>(n, 1));
  lut->IndexedLookupOn();
  for (vtkIdType i = 0; i < n; ++i) {
    const Rgb& c = colours[static_cast<std::size_t>(i)];
    lut->SetTableValue(i, c[0], c[1], c[2], 1.0);
    const std::string label =
        static_cast<std::size_t>(i) < labels.size() ? labels[static_cast<std::size_t>(i)] : "";
    lut->SetAnnotation(vtkVariant(static_cast<int>(i)), label);
  }
  lut->SetRange(0, std::max<double>(static_cast<double>(n) - 1, 1));
  return lut;
}

}  // namespace undex::render
