// Colour tables of the figures: AUTODYN-style rainbow for fields, fixed colours for materials.
#pragma once
#include <array>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

class vtkLookupTable;

namespace undex::render {

using Rgb = std::array<double, 3>;  // 0..1

// Blue (low) -> cyan -> green -> yellow -> red (high) over [min, max], the rainbow of AUTODYN and
// of the paper's contour plots; values outside the range clamp to the end colours.
// `bands` > 0 gives that many discrete colour levels (contour-band look); 0 = smooth (256).
vtkSmartPointer<vtkLookupTable> rainbowLookupTable(double min, double max, int bands = 0);

// Fixed colours by material name (case-insensitive match on parts of the name):
// explosive/TNT/products orange-grey, water blue, steel grey, air pale cyan; other names get
// distinct colours from a small palette by index.
Rgb materialColour(const std::string& material_name, int material_index);

// Failed particles (int field "failed" = 1) are drawn in this colour, over their material's.
inline constexpr Rgb kFailedColour = {0.85, 0.0, 0.0};

// An indexed (categorical) lookup table: value i -> colours[i], annotated labels[i] (shown as a
// legend by vtkScalarBarActor).
vtkSmartPointer<vtkLookupTable> categoricalLookupTable(const std::vector<Rgb>& colours,
                                                       const std::vector<std::string>& labels);

}  // namespace undex::render
