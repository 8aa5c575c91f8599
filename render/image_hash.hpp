// Perceptual image hashes for regression tests of rendered figures.
#pragma once
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include <vtkSmartPointer.h>

class vtkImageData;

namespace undex::render {

using ImageHash = std::uint64_t;

// 64-bit difference hash (dHash): the image is turned grey (Rec. 601 luma), box-averaged down to
// 9 × 8 cells, and bit (row·8 + col) is set when cell col is brighter than cell col+1 in that
// row (rows from the top). Small rendering noise (anti-aliasing, font hinting, rasteriser
// rounding) barely moves the cell means, while a moved, missing or recoloured feature flips
// several bits.
ImageHash dHash(vtkImageData* image);
ImageHash dHashPng(const std::filesystem::path& png_path);

// Number of differing bits, 0..64.
int hammingDistance(ImageHash a, ImageHash b);

std::string toHex(ImageHash hash);              // 16 lower-case hex digits
ImageHash hashFromHex(const std::string& hex);  // throws std::invalid_argument

// |a - b| per channel, as RGB; the images must have the same size (else std::invalid_argument).
vtkSmartPointer<vtkImageData> absoluteDifference(vtkImageData* a, vtkImageData* b);

struct HashCheck {
  bool ok = false;  // distance <= max_distance
  int distance = 0;
  ImageHash actual = 0;
  ImageHash expected = 0;
  std::filesystem::path artifacts_dir;  // set when images were written (mismatch)
  std::string message;                  // human-readable verdict; names artifacts_dir
};

// Compares `current` against `expected`. When the distance exceeds `max_distance`, writes
// current.png, reference.png (a copy of `reference_png` if that file exists) and diff.png (the
// absolute difference, if the sizes agree) into `artifacts_dir`, and says so in the message.
HashCheck checkImageHash(vtkImageData* current, ImageHash expected, int max_distance,
                         const std::filesystem::path& artifacts_dir,
                         const std::filesystem::path& reference_png = {});

// Hash files: one "name hex-hash" pair per line; '#' starts a comment. readHashFile returns an
// empty map if the file does not exist; writeHashFile writes atomically, sorted by name.
std::map<std::string, ImageHash> readHashFile(const std::filesystem::path& path);
void writeHashFile(const std::filesystem::path& path,
                   const std::map<std::string, ImageHash>& hashes,
                   const std::string& header_comment);

}  // namespace undex::render
