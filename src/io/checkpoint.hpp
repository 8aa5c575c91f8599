// Checkpoint and restart: the complete state of a run in one HDF5 file
// (output/<case>/checkpoint.h5) so that `undex run --resume` continues it bit for bit (same build,
// same thread count).
//
// Layout (HDF5, every number in SI units):
//   /                    attributes undex_version, checkpoint_format, case_hash, case_file
//   /case_text           the case file's bytes (uint8)
//   /run/                threads, resolution_factor (command-line settings that change results)
//   /clock/              time [s], dt [s], step, have_rates
//   /particles/          n_real, and one dataset per Particles field (Particles::forEachField
//   names):
//                        [n] for scalars, [n, Dim] for vectors, [n, Dim·Dim] for tensors
//                        (column-major, Eigen's order)
//   /driver/integers/    app counters (next output index, frame index, ...)
//   /driver/reals/       app scalars (initial energy, next checkpoint time, ...)
//   /driver/series/      app histories (probe samples, ...)
//   /driver/texts/       app texts (energy.csv so far, ...)
// The file is written through io::writeFileAtomically: a crash or a full disk mid-write leaves the
// previous checkpoint intact.
#pragma once
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "sph/particles.hpp"
#include "sph/simulation.hpp"

namespace undex::io {

// Bumped whenever the layout or the meaning of a stored value changes.
inline constexpr int kCheckpointFormat = 2;  // 2: rates without L, mu_max, burn

struct Checkpoint {
  // Identity: a checkpoint resumes only under the same format, undex version and case text.
  std::string undex_version = UNDEX_VERSION;
  int format = kCheckpointFormat;
  std::string case_file;  // where the case was read from (for messages)
  std::string case_text;
  std::string case_hash;  // caseHash(case_text)
  // Settings from the command line that change the results.
  double resolution_factor = 1.0;
  int threads = 1;  // OpenMP threads the run used: bit-identity needs the same count
  // Solver state: the particles of a plane or r–z run (dimension 2) or of a 3D run (3).
  int dimension = 2;
  Simulation<2>::ClockState clock;
  Particles<2> particles;
  Particles<3> particles3d;
  // Driver state, named by the app (names: letters, digits, '_', '.', '-').
  std::map<std::string, std::int64_t> integers;
  std::map<std::string, double> reals;
  std::map<std::string, std::vector<double>> series;
  std::map<std::string, std::string> texts;
};

// A 64-bit FNV-1a hash of the case text as "fnv1a64:<16 hex digits>". It identifies the case
// file a checkpoint belongs to; it is not a security measure.
std::string caseHash(std::string_view text);

// Writes `c` to `path` atomically. Throws std::runtime_error naming `path` and the HDF5/OS reason
// (disk full, file too large, unwritable folder); `path` is then untouched.
void writeCheckpoint(const std::filesystem::path& path, const Checkpoint& c);

// Reads a checkpoint. Throws InputError (file = `path`) when it is missing, unreadable, of another
// checkpoint format or undex version, or lacks or mis-sizes a dataset.
Checkpoint readCheckpoint(const std::filesystem::path& path);

// Copies the solver state (clock and every particle array) into `c`, with c.dimension = Dim.
template <int Dim>
void captureState(const Simulation<Dim>& sim, Checkpoint& c);
// Puts the solver state of `c` into `sim`, built from the same case (same dimension, materials and
// particle count). Throws InputError naming `checkpoint_path` if the dimension, particle count or
// material indices do not fit.
template <int Dim>
void restoreState(const Checkpoint& c, const std::filesystem::path& checkpoint_path,
                  Simulation<Dim>& sim);

// Throws InputError unless `case_text` (the case file given to --resume) is the text the checkpoint
// was written from.
void requireSameCase(const Checkpoint& c, const std::filesystem::path& checkpoint_path,
                     const std::string& case_file, const std::string& case_text);

}  // namespace undex::io
