// PNG files in and out, as VTK images (origin at the bottom left).
#pragma once
#include <filesystem>

#include <vtkSmartPointer.h>

class vtkImageData;

namespace undex::render {

// Reads a PNG; throws std::runtime_error naming the file if missing or unreadable.
vtkSmartPointer<vtkImageData> readPng(const std::filesystem::path& path);

// Writes an unsigned-char image (1-4 components) as PNG atomically (see atomic_file.hpp);
// creates the folder if needed.
void writePng(vtkImageData* image, const std::filesystem::path& path);

// The image as 3-component unsigned char RGB (grey is replicated, alpha dropped).
vtkSmartPointer<vtkImageData> toRgb(vtkImageData* image);

// Pixel (x, y from the bottom left) of an RGB unsigned-char image.
struct Pixel {
  unsigned char r, g, b;
};
Pixel pixelAt(vtkImageData* rgb, int x, int y);

}  // namespace undex::render
