#include "render/image_io.hpp"

#include <stdexcept>

#include <vtkErrorCode.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>

#include "render/atomic_file.hpp"

namespace undex::render {

namespace fs = std::filesystem;

vtkSmartPointer<vtkImageData> readPng(const fs::path& path) {
  if (!fs::is_regular_file(path)) throw std::runtime_error("no PNG file " + path.string());
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile(path.c_str())) {
    throw std::runtime_error("not a readable PNG: " + path.string());
  }
  reader->SetFileName(path.c_str());
  reader->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(reader->GetOutput());
  return image;
}

void writePng(vtkImageData* image, const fs::path& path) {
  if (image == nullptr || image->GetScalarType() != VTK_UNSIGNED_CHAR) {
    throw std::invalid_argument("writePng: needs an unsigned char image for " + path.string());
  }
  if (!path.parent_path().empty()) ensureDirectory(path.parent_path());
  writeFileAtomically(path, [&](const fs::path& temp) {
    vtkNew<vtkPNGWriter> writer;
    writer->SetInputData(image);
    writer->SetFileName(temp.c_str());
    writer->Write();
    if (writer->GetErrorCode() != vtkErrorCode::NoError) {
      throw std::runtime_error(std::string("vtkPNGWriter failed: ") +
                               vtkErrorCode::GetStringFromErrorCode(writer->GetErrorCode()));
    }
  });
}

vtkSmartPointer<vtkImageData> toRgb(vtkImageData* image) {
  if (image->GetScalarType() != VTK_UNSIGNED_CHAR) {
    throw std::invalid_argument("toRgb: needs an unsigned char image");
  }
  int dims[3];
  image->GetDimensions(dims);
  const int nc = image->GetNumberOfScalarComponents();
  auto rgb = vtkSmartPointer<vtkImageData>::New();
  rgb->SetDimensions(dims[0], dims[1], 1);
  rgb->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  const auto* in = static_cast<const unsigned char*>(image->GetScalarPointer());
  auto* out = static_cast<unsigned char*>(rgb->GetScalarPointer());
  const std::size_t count = static_cast<std::size_t>(dims[0]) * dims[1];
  for (std::size_t i = 0; i < count; ++i) {
    const unsigned char* p = in + i * nc;
    out[3 * i + 0] = p[0];
    out[3 * i + 1] = nc >= 3 ? p[1] : p[0];
    out[3 * i + 2] = nc >= 3 ? p[2] : p[0];
  }
  return rgb;
}

Pixel pixelAt(vtkImageData* rgb, int x, int y) {
  const auto* p = static_cast<const unsigned char*>(rgb->GetScalarPointer(x, y, 0));
  return {p[0], p[1], p[2]};
}

}  // namespace undex::render
