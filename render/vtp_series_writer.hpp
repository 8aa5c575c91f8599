// A time series of particle states as VTK XML PolyData files plus a ParaView collection.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "render/pvd.hpp"
#include "sph/particle_view.hpp"

class vtkPolyData;

namespace undex::render {

// How the arrays are stored in a .vtp. Both are zlib-compressed with UInt64 block headers and
// Int64 ids, and both are deterministic (the same data gives the same bytes).
enum class VtpEncoding {
  // Each array base64-encoded inside its <DataArray> element (VTK's "binary" data mode). The
  // default: readers open it whatever their expat (checked with Debian 12's ParaView 5.11).
  InlineBinary,
  // All arrays as raw bytes in one <AppendedData> section at the end (VTK's "appended" mode,
  // without base64): 3/4 the size. VTK 9.1 to 9.2.6 readers stop their XML parse at
  // <AppendedData>, which fails under expat's reparse deferral (expat 2.6.0, in Debian 12's
  // libexpat1 since 2.5.0-1+deb12u2; VTK issue 19258). Debian 12's libvtk9.1 carries the fix,
  // but its ParaView 5.11 (on its own VTK 9.2) does not and cannot read such files. Kept only to
  // measure the difference (`undex bench`).
  Appended,
};

// How each array's blocks are compressed (vtkXMLWriter's compressor; the reader finds it in
// the file's header, so ParaView needs no setting). Both are deterministic.
enum class VtpCompression {
  // zlib at level kZLibLevel: what every VTK XML reader decodes.
  ZLib,
  // LZ4 (in VTK's XML writer and readers since VTK 8, 2017): the paper's single hull (359 k
  // particles, 161 files to 1.6 ms) ran in 430 s against 540 s with zlib, its last file 53.6 MB
  // against 36.6 MB (measured).
  LZ4,
};

// zlib's level for the .vtp arrays: 1 (the fastest), not VTK's default 5. Measured on frames of
// the paper's single hull at dx = 5 mm (359 k particles, VTK 9.1's writer, fastest of 3, in
// memory): at 0.4 / 0.8 / 1.2 ms 0.275 / 0.457 / 0.879 s against 0.555 / 0.747 / 1.172 s, the
// files 12.17 / 24.75 / 36.49 MB against 12.41 / 24.63 / 36.02 MB (−2 … +1.3 %). Any zlib reader
// decodes every level.
inline constexpr int kZLibLevel = 1;

// Writes `particles` to `path` (`compression`, UInt64 headers, Int64 ids, `encoding`)
// atomically: either the complete new file replaces `path` or `path` is untouched and
// std::runtime_error naming `path` is thrown (unwritable folder, disk full, ...).
void writeVtp(vtkPolyData* particles, const std::filesystem::path& path,
              VtpEncoding encoding = VtpEncoding::InlineBinary,
              VtpCompression compression = VtpCompression::ZLib);

// The .pvtp text for `pieces` (file names relative to the .pvtp) whose arrays are those of
// `like`: ParaView's PPolyData summary of one parallel output.
std::string pvtpText(vtkPolyData* like, const std::vector<std::string>& pieces);

// Layout under the case output folder:
//   particles.pvd               collection: every file with its time, rewritten after each file
//   vtp/particles_NNNNN.vtp     one file per output time, NNNNN = output index from 0
//   (under MPI: vtp/particles_NNNNN.pvtp listing vtp/particles_NNNNN_pRRRR.vtp, one per rank)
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
    // How the files store their arrays; see VtpEncoding (not a case-file setting).
    VtpEncoding encoding = VtpEncoding::InlineBinary;
    // How they are compressed (the case file's output.vtp_compression).
    VtpCompression compression = VtpCompression::ZLib;
  };

  explicit VtpSeriesWriter(std::filesystem::path output_case_dir);
  VtpSeriesWriter(std::filesystem::path output_case_dir, Options options);

  // Writes the next file and rewrites particles.pvd; returns the .vtp path.
  std::filesystem::path write(const ParticleView& view);
  // The same from an already built vtkPolyData (its TimeValue field data gives the time).
  std::filesystem::path write(vtkPolyData* particles);

  // Under MPI (one piece per rank, ParaView's parallel format), instead of write():
  //   writePiece    every rank: its particles as vtp/particles_NNNNN_pRRRR.vtp;
  //   commitPieces  every rank, once all pieces are written (the caller makes sure): rank 0
  //                 (`write_files`) writes vtp/particles_NNNNN.pvtp, which lists the `ranks` pieces
  //                 with the arrays of its own `piece`, then rewrites particles.pvd; every rank
  //                 moves the series on to the next index.
  std::filesystem::path writePiece(vtkPolyData* piece, int rank);
  void commitPieces(vtkPolyData* piece, int ranks, double time_s, bool write_files);

  // On resume from a checkpoint at time t: forget entries later than t (their files are
  // overwritten by the next writes) and rewrite particles.pvd (`write_file`; under MPI rank 0).
  void dropEntriesAfter(double time_s, bool write_file = true);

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
