// Several frames side by side in one picture, like the paper's multi-panel figures.
#pragma once
#include <filesystem>
#include <vector>

#include <vtkSmartPointer.h>

class vtkImageData;

namespace undex::render {

// Lays `images` out row by row, `columns` per row, on a white background with `gap_px` white
// pixels between and around panels; panels of different sizes are centred in cells of the
// largest size. Returns RGB.
vtkSmartPointer<vtkImageData> montageImages(
    const std::vector<vtkSmartPointer<vtkImageData>>& images, int columns, int gap_px = 10);

// montageImages of PNG files, written to `out_png` atomically. Throws std::runtime_error if a
// file is missing, std::invalid_argument if the list is empty or columns < 1.
void montage(const std::vector<std::filesystem::path>& png_paths, int columns,
             const std::filesystem::path& out_png, int gap_px = 10);

}  // namespace undex::render
