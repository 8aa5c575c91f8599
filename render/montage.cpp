#include "render/montage.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include <vtkImageData.h>

#include "render/image_io.hpp"

namespace undex::render {

vtkSmartPointer<vtkImageData> montageImages(
    const std::vector<vtkSmartPointer<vtkImageData>>& images, int columns, int gap_px) {
  if (images.empty()) throw std::invalid_argument("montage: no images");
  if (columns < 1) throw std::invalid_argument("montage: columns must be >= 1");
  columns = std::min<int>(columns, static_cast<int>(images.size()));
  const int rows = (static_cast<int>(images.size()) + columns - 1) / columns;
  gap_px = std::max(gap_px, 0);

  std::vector<vtkSmartPointer<vtkImageData>> rgb;
  int cell_w = 0, cell_h = 0;
  for (const auto& image : images) {
    rgb.push_back(toRgb(image));
    int d[3];
    rgb.back()->GetDimensions(d);
    cell_w = std::max(cell_w, d[0]);
    cell_h = std::max(cell_h, d[1]);
  }
  const int width = columns * cell_w + (columns + 1) * gap_px;
  const int height = rows * cell_h + (rows + 1) * gap_px;
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->SetDimensions(width, height, 1);
  out->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* dst = static_cast<unsigned char*>(out->GetScalarPointer());
  std::memset(dst, 255, static_cast<std::size_t>(width) * height * 3);

  for (std::size_t i = 0; i < rgb.size(); ++i) {
    const int col = static_cast<int>(i) % columns;
    const int row = static_cast<int>(i) / columns;  // row 0 at the top of the picture
    int d[3];
    rgb[i]->GetDimensions(d);
    const int x0 = gap_px + col * (cell_w + gap_px) + (cell_w - d[0]) / 2;
    const int top = gap_px + row * (cell_h + gap_px) + (cell_h - d[1]) / 2;
    const int y0 = height - top - d[1];  // VTK images start at the bottom
    const auto* src = static_cast<const unsigned char*>(rgb[i]->GetScalarPointer());
    for (int y = 0; y < d[1]; ++y) {
      std::memcpy(dst + (static_cast<std::size_t>(y0 + y) * width + x0) * 3,
                  src + static_cast<std::size_t>(y) * d[0] * 3, static_cast<std::size_t>(d[0]) * 3);
    }
  }
  return out;
}

void montage(const std::vector<std::filesystem::path>& png_paths, int columns,
             const std::filesystem::path& out_png, int gap_px) {
  std::vector<vtkSmartPointer<vtkImageData>> images;
  for (const auto& path : png_paths) images.push_back(readPng(path));
  writePng(montageImages(images, columns, gap_px), out_png);
}

}  // namespace undex::render
