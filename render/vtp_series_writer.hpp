// A time series of particle states as VTK XML PolyData files plus a ParaView collection.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "render/pvd.hpp"
#include "sph/particle_view.hpp"

class vtkPolyData;

namespace undex::render {

// Writes `particles` to `path` (binary appended, zlib, UInt64 headers, Int64 ids) atomically:
// either the complete new file replaces `path` or `path` is untouched and std::runtime_error
// naming `path` is thrown (unwritable folder, disk full, ...).
void writeVtp(vtkPolyData* particles, const std::filesystem::path& path);

// Layout under the case output folder:
//   particles.pvd               collection: every file with its time, rewritten after each file
//   vtp/particles_NNNNN.vtp     one file per output time, NNNNN = output index from 0
// Both are written atomically, so ParaView can open the series at any moment of a run.
class VtpSeriesWriter {
 public:
  struct Options {
    // Store the mirrored full model instead of the half model. Off by default: files stay half
    // the size, and renderSeries / ParaView's Reflect filter can mirror when showing.
    bool mirror_full_model = false;
    // Continue an existing series: read particles.pvd (if present) and append to it. Otherwise
    // the series starts empty and the first write replaces any old particles.pvd.
    bool resume = false;
  };

  explicit VtpSeriesWriter(std::filesystem::path output_case_dir);
  VtpSeriesWriter(std::filesystem::path output_case_dir, Options options);

  // Writes the next file and rewrites particles.pvd; returns the .vtp path.
  std::filesystem::path write(const ParticleView& view);
  // The same from an already built vtkPolyData (its TimeValue field data gives the time).
  std::filesystem::path write(vtkPolyData* particles);

  // On resume from a checkpoint at time t: forget entries later than t (their files are
  // overwritten by the next writes) and rewrite particles.pvd.
  void dropEntriesAfter(double time_s);

  const std::vector<PvdEntry>& entries() const { return entries_; }
  std::filesystem::path pvdPath() const { return dir_ / "particles.pvd"; }
  std::filesystem::path directory() const { return dir_; }

 private:
  std::filesystem::path dir_;
  Options options_;
  std::vector<PvdEntry> entries_;
  long next_index_ = 0;
};

}  // namespace undex::render
