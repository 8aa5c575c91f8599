#include "render/image_hash.hpp"

#include <bit>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <vtkImageData.h>

#include "render/atomic_file.hpp"
#include "render/image_io.hpp"

namespace undex::render {

namespace fs = std::filesystem;

ImageHash dHash(vtkImageData* image) {
  if (image == nullptr || image->GetScalarType() != VTK_UNSIGNED_CHAR) {
    throw std::invalid_argument("dHash: needs an unsigned char image");
  }
  int dims[3];
  image->GetDimensions(dims);
  const int w = dims[0], h = dims[1];
  if (w < 9 || h < 8) throw std::invalid_argument("dHash: image smaller than 9 x 8");
  const int nc = image->GetNumberOfScalarComponents();
  const auto* pixels = static_cast<const unsigned char*>(image->GetScalarPointer());

  constexpr int kCols = 9, kRows = 8;
  double cells[kRows][kCols] = {};
  for (int r = 0; r < kRows; ++r) {
    // Row 0 of the hash is the top of the picture; VTK images start at the bottom.
    const int y0 = h - (r + 1) * h / kRows, y1 = h - r * h / kRows;
    for (int c = 0; c < kCols; ++c) {
      const int x0 = c * w / kCols, x1 = (c + 1) * w / kCols;
      double sum = 0.0;
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
          const unsigned char* p = pixels + (static_cast<std::size_t>(y) * w + x) * nc;
          sum += nc >= 3 ? 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2] : p[0];
        }
      }
      cells[r][c] = sum / ((y1 - y0) * (x1 - x0));
    }
  }
  ImageHash hash = 0;
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kCols - 1; ++c) {
      if (cells[r][c] > cells[r][c + 1]) hash |= ImageHash{1} << (r * 8 + c);
    }
  }
  return hash;
}

ImageHash dHashPng(const fs::path& png_path) {
  return dHash(readPng(png_path));
}

int hammingDistance(ImageHash a, ImageHash b) {
  return std::popcount(a ^ b);
}

std::string toHex(ImageHash hash) {
  return fmt::format("{:016x}", hash);
}

ImageHash hashFromHex(const std::string& hex) {
  if (hex.empty() || hex.size() > 16 ||
      hex.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) {
    throw std::invalid_argument("not a 64-bit hex hash: \"" + hex + "\"");
  }
  return std::stoull(hex, nullptr, 16);
}

vtkSmartPointer<vtkImageData> absoluteDifference(vtkImageData* a, vtkImageData* b) {
  auto ra = toRgb(a), rb = toRgb(b);
  int da[3], db[3];
  ra->GetDimensions(da);
  rb->GetDimensions(db);
  if (da[0] != db[0] || da[1] != db[1]) {
    throw std::invalid_argument(
        fmt::format("image sizes differ: {}x{} vs {}x{}", da[0], da[1], db[0], db[1]));
  }
  auto diff = vtkSmartPointer<vtkImageData>::New();
  diff->SetDimensions(da[0], da[1], 1);
  diff->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  const auto* pa = static_cast<const unsigned char*>(ra->GetScalarPointer());
  const auto* pb = static_cast<const unsigned char*>(rb->GetScalarPointer());
  auto* pd = static_cast<unsigned char*>(diff->GetScalarPointer());
  const std::size_t n = static_cast<std::size_t>(da[0]) * da[1] * 3;
  for (std::size_t i = 0; i < n; ++i) {
    pd[i] = static_cast<unsigned char>(std::abs(int{pa[i]} - int{pb[i]}));
  }
  return diff;
}

HashCheck checkImageHash(vtkImageData* current, ImageHash expected, int max_distance,
                         const fs::path& artifacts_dir, const fs::path& reference_png) {
  HashCheck check;
  check.actual = dHash(current);
  check.expected = expected;
  check.distance = hammingDistance(check.actual, expected);
  check.ok = check.distance <= max_distance;
  check.message = fmt::format("dHash distance {} (limit {}): actual {} expected {}", check.distance,
                              max_distance, toHex(check.actual), toHex(expected));
  if (check.ok) return check;

  ensureDirectory(artifacts_dir);
  check.artifacts_dir = artifacts_dir;
  writePng(toRgb(current), artifacts_dir / "current.png");
  std::string notes = "current.png";
  if (!reference_png.empty() && fs::is_regular_file(reference_png)) {
    auto reference = readPng(reference_png);
    writePng(toRgb(reference), artifacts_dir / "reference.png");
    notes += ", reference.png";
    try {
      writePng(absoluteDifference(current, reference), artifacts_dir / "diff.png");
      notes += ", diff.png";
    } catch (const std::invalid_argument& e) {
      notes += fmt::format(" (no diff.png: {})", e.what());
    }
  } else {
    notes += " (no reference image available)";
  }
  check.message += fmt::format("; wrote {} to {}", notes, artifacts_dir.string());
  return check;
}

std::map<std::string, ImageHash> readHashFile(const fs::path& path) {
  std::map<std::string, ImageHash> hashes;
  std::ifstream in(path);
  if (!in) return hashes;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (const auto hash_mark = line.find('#'); hash_mark != std::string::npos) {
      line.erase(hash_mark);
    }
    std::istringstream fields(line);
    std::string name, hex;
    if (!(fields >> name)) continue;
    if (!(fields >> hex)) {
      throw std::runtime_error(fmt::format("{}:{}: expected \"name hash\"", path.string(), number));
    }
    hashes[name] = hashFromHex(hex);
  }
  return hashes;
}

void writeHashFile(const fs::path& path, const std::map<std::string, ImageHash>& hashes,
                   const std::string& header_comment) {
  std::string text;
  std::istringstream header(header_comment);
  for (std::string line; std::getline(header, line);) text += "# " + line + "\n";
  for (const auto& [name, hash] : hashes) text += name + " " + toHex(hash) + "\n";
  writeTextAtomically(path, text);
}

}  // namespace undex::render
