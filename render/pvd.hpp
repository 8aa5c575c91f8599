// ParaView data collection (.pvd) files: the time index of a .vtp series.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace undex::render {

struct PvdEntry {
  double time_s = 0.0;
  std::string file;  // relative to the .pvd's folder, e.g. "vtp/particles_00012.vtp"
};

// The text of a collection listing `entries` in order. Times are written with 17 significant
// digits, so they read back bit for bit.
std::string pvdText(const std::vector<PvdEntry>& entries);

// Parses the <DataSet timestep=".." file=".."/> entries of a .pvd (as written by pvdText or by
// ParaView). Throws std::runtime_error naming the file if it cannot be read or parsed.
std::vector<PvdEntry> readPvd(const std::filesystem::path& pvd_path);

// Writes pvdText(entries) atomically (see atomic_file.hpp).
void writePvd(const std::filesystem::path& pvd_path, const std::vector<PvdEntry>& entries);

}  // namespace undex::render
