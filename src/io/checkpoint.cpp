// HDF5 (C API) reading and writing of checkpoints; see checkpoint.hpp for the layout.
#include "io/checkpoint.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <stdexcept>
#include <type_traits>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace undex::io {
namespace fs = std::filesystem;
namespace {

// HDF5 prints its error stack to stderr by default; we turn that off once and put the innermost
// messages into our own exceptions instead.
void silenceHdf5() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

herr_t collectError(unsigned, const H5E_error2_t* e, void* client) {
  if (e->desc && *e->desc) static_cast<std::vector<std::string>*>(client)->push_back(e->desc);
  return 0;
}

// The most specific reason on the HDF5 error stack: the operating system's message when there is
// one (HDF5 words it "..., errno = 27, error message = 'File too large', ..."), else the innermost
// description.
std::string hdf5Reason() {
  std::vector<std::string> descs;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collectError, &descs);
  H5Eclear2(H5E_DEFAULT);
  const std::string marker = "error message = '";
  for (const std::string& d : descs) {
    const std::size_t at = d.find(marker);
    if (at == std::string::npos) continue;
    const std::size_t end = d.find('\'', at + marker.size());
    return d.substr(at + marker.size(), end == std::string::npos ? end : end - at - marker.size());
  }
  return descs.empty() ? std::string("HDF5 error") : descs.front();
}

// RAII for HDF5 identifiers.
class Hid {
 public:
  Hid(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Hid(const Hid&) = delete;
  Hid(Hid&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Hid& operator=(const Hid&) = delete;
  ~Hid() {
    if (id_ >= 0) close_(id_);
  }
  operator hid_t() const { return id_; }
  bool ok() const { return id_ >= 0; }
  // Closes now and reports failure (the file close is where buffered data is flushed).
  herr_t close() {
    const herr_t rc = id_ >= 0 ? close_(id_) : 0;
    id_ = -1;
    return rc;
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// ---------------------------------------------------------------------------------------------
// Writing: every failure throws std::runtime_error (writeFileAtomically adds the path).

void check(herr_t rc, const std::string& what) {
  if (rc < 0) throw std::runtime_error(what + ": " + hdf5Reason());
}
hid_t checkId(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error(what + ": " + hdf5Reason());
  return id;
}

Hid makeGroup(hid_t parent, const char* name) {
  return Hid(checkId(H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                     std::string("creating group ") + name),
             H5Gclose);
}

void writeDataset(hid_t parent, const std::string& name, hid_t file_type, hid_t mem_type,
                  const void* data, hsize_t rows, hsize_t cols) {
  const hsize_t dims[2] = {rows, cols};
  Hid space(checkId(H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr), "dataspace for " + name),
            H5Sclose);
  Hid ds(checkId(H5Dcreate2(parent, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT,
                            H5P_DEFAULT),
                 "creating dataset " + name),
         H5Dclose);
  if (rows * cols > 0)
    check(H5Dwrite(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "writing " + name);
  check(ds.close(), "closing " + name);
}

void writeInt(hid_t g, const std::string& name, std::int64_t v) {
  writeDataset(g, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &v, 1, 1);
}
void writeReal(hid_t g, const std::string& name, double v) {
  writeDataset(g, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v, 1, 1);
}
void writeBytes(hid_t g, const std::string& name, std::string_view text) {
  writeDataset(g, name, H5T_STD_U8LE, H5T_NATIVE_UCHAR, text.data(), text.size(), 1);
}
void writeStringAttribute(hid_t obj, const char* name, const std::string& value) {
  Hid type(checkId(H5Tcopy(H5T_C_S1), "string type"), H5Tclose);
  check(H5Tset_size(type, std::max<std::size_t>(value.size(), 1)), "string size");
  check(H5Tset_strpad(type, H5T_STR_NULLPAD), "string padding");
  Hid space(checkId(H5Screate(H5S_SCALAR), "scalar space"), H5Sclose);
  Hid attr(checkId(H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT),
                   std::string("attribute ") + name),
           H5Aclose);
  std::string padded = value;
  padded.resize(std::max<std::size_t>(value.size(), 1), '\0');
  check(H5Awrite(attr, type, padded.data()), std::string("writing attribute ") + name);
}
void writeIntAttribute(hid_t obj, const char* name, int value) {
  Hid space(checkId(H5Screate(H5S_SCALAR), "scalar space"), H5Sclose);
  Hid attr(checkId(H5Acreate2(obj, name, H5T_STD_I32LE, space, H5P_DEFAULT, H5P_DEFAULT),
                   std::string("attribute ") + name),
           H5Aclose);
  check(H5Awrite(attr, H5T_NATIVE_INT, &value), std::string("writing attribute ") + name);
}

// Element type of a particle array: HDF5 types and the number of values per particle.
template <class T>
struct ArrayTraits {
  static_assert(std::is_same_v<typename T::Scalar, double>);
  static constexpr hsize_t cols = T::SizeAtCompileTime;
  static_assert(sizeof(T) == cols * sizeof(double), "Eigen fixed-size types are dense");
  static hid_t file() { return H5T_IEEE_F64LE; }
  static hid_t mem() { return H5T_NATIVE_DOUBLE; }
};
template <>
struct ArrayTraits<double> {
  static constexpr hsize_t cols = 1;
  static hid_t file() { return H5T_IEEE_F64LE; }
  static hid_t mem() { return H5T_NATIVE_DOUBLE; }
};
template <>
struct ArrayTraits<int> {
  static constexpr hsize_t cols = 1;
  static hid_t file() { return H5T_STD_I32LE; }
  static hid_t mem() { return H5T_NATIVE_INT; }
};

void checkName(const std::string& name) {
  bool ok = !name.empty() && name != "." && name != "..";
  for (char c : name)
    ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-');
  if (!ok) throw std::logic_error("checkpoint: bad driver entry name '" + name + "'");
}

// The checkpoint as the bytes of an HDF5 file, built in memory (core driver, no backing store).
// HDF5 never touches the disk: a write that fails there (disk full) would leave a file that
// HDF5 1.10 cannot close, and its exit handler then crashes. We write the bytes ourselves, with
// plain errors. The price is a second copy of the checkpoint in memory while it is written.
std::string fileImage(const fs::path& name, const Checkpoint& c) {
  Hid fapl(checkId(H5Pcreate(H5P_FILE_ACCESS), "file access properties"), H5Pclose);
  check(H5Pset_fapl_core(fapl, 16 << 20, /*backing_store=*/0), "in-memory file driver");
  Hid f(checkId(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), "creating file"),
        H5Fclose);
  writeStringAttribute(f, "undex_version", c.undex_version);
  writeIntAttribute(f, "checkpoint_format", c.format);
  writeStringAttribute(f, "case_hash", c.case_hash);
  writeStringAttribute(f, "case_file", c.case_file);
  writeBytes(f, "case_text", c.case_text);
  {
    Hid g = makeGroup(f, "run");
    writeInt(g, "threads", c.threads);
    writeReal(g, "resolution_factor", c.resolution_factor);
  }
  {
    Hid g = makeGroup(f, "clock");
    writeReal(g, "time", c.clock.time);
    writeReal(g, "dt", c.clock.dt);
    writeInt(g, "step", c.clock.step);
    writeInt(g, "have_rates", c.clock.have_rates ? 1 : 0);
  }
  {
    Hid g = makeGroup(f, "particles");
    // Absent in the checkpoints of the plane solver only (before 3D): dimension 2.
    writeInt(g, "dimension", c.dimension);
    auto write = [&](const auto& P) {
      writeInt(g, "n_real", static_cast<std::int64_t>(P.n_real));
      P.forEachField([&](const auto& a, const FieldInfo& field) {
        using T = typename std::decay_t<decltype(a)>::value_type;
        const std::string name = field.name;
        if (a.size() != P.n_real)
          throw std::logic_error("checkpoint: particle array " + name + " is not n_real long");
        writeDataset(g, name, ArrayTraits<T>::file(), ArrayTraits<T>::mem(), a.data(), a.size(),
                     ArrayTraits<T>::cols);
      });
    };
    if (c.dimension == 3)
      write(c.particles3d);
    else
      write(c.particles);
  }
  {
    Hid d = makeGroup(f, "driver");
    Hid gi = makeGroup(d, "integers");
    for (const auto& [k, v] : c.integers) checkName(k), writeInt(gi, k, v);
    Hid gr = makeGroup(d, "reals");
    for (const auto& [k, v] : c.reals) checkName(k), writeReal(gr, k, v);
    Hid gs = makeGroup(d, "series");
    for (const auto& [k, v] : c.series)
      checkName(k), writeDataset(gs, k, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(), v.size(), 1);
    Hid gt = makeGroup(d, "texts");
    for (const auto& [k, v] : c.texts) checkName(k), writeBytes(gt, k, v);
  }
  check(H5Fflush(f, H5F_SCOPE_LOCAL), "flushing");
  const ssize_t size = H5Fget_file_image(f, nullptr, 0);
  if (size <= 0) throw std::runtime_error("file image: " + hdf5Reason());
  std::string image(static_cast<std::size_t>(size), '\0');
  if (H5Fget_file_image(f, image.data(), image.size()) != size)
    throw std::runtime_error("file image: " + hdf5Reason());
  check(f.close(), "closing");
  return image;
}

// ---------------------------------------------------------------------------------------------
// Reading: every failure is an InputError naming the checkpoint file and the dataset.

class Reader {
 public:
  explicit Reader(fs::path path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(path_.string(), 0, key, what);
  }
  Hid open(hid_t parent, const std::string& name, const std::string& key) const {
    if (H5Lexists(parent, name.c_str(), H5P_DEFAULT) <= 0)
      fail(key, "missing from the checkpoint (damaged, or written by another version)");
    Hid ds(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose);
    if (!ds.ok()) fail(key, "cannot open: " + hdf5Reason());
    return ds;
  }
  Hid group(hid_t parent, const std::string& name) const {
    if (H5Lexists(parent, name.c_str(), H5P_DEFAULT) <= 0)
      fail(name, "group missing from the checkpoint (damaged, or written by another version)");
    Hid g(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), H5Gclose);
    if (!g.ok()) fail(name, "cannot open group: " + hdf5Reason());
    return g;
  }
  // Reads a [rows] or [rows, cols] dataset; checks cols (and rows when `rows` is not ~0).
  template <class T>
  std::vector<T> array(hid_t parent, const std::string& name, const std::string& key, hid_t mem,
                       hsize_t cols, hsize_t rows = ~hsize_t(0)) const {
    Hid ds = open(parent, name, key);
    Hid space(H5Dget_space(ds), H5Sclose);
    hsize_t dims[2] = {0, 1};
    const int rank = space.ok() ? H5Sget_simple_extent_ndims(space) : -1;
    if (rank < 1 || rank > 2 || H5Sget_simple_extent_dims(space, dims, nullptr) < 0)
      fail(key, "unexpected shape");
    if (rank == 1) dims[1] = 1;
    if (dims[1] != cols || (rows != ~hsize_t(0) && dims[0] != rows))
      fail(key, "has shape [" + std::to_string(dims[0]) + ", " + std::to_string(dims[1]) +
                    "], expected [" + (rows != ~hsize_t(0) ? std::to_string(rows) : "n") + ", " +
                    std::to_string(cols) + "]");
    std::vector<T> out(static_cast<std::size_t>(dims[0] * dims[1]));
    if (!out.empty() && H5Dread(ds, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
      fail(key, "cannot read: " + hdf5Reason());
    return out;
  }
  std::int64_t integer(hid_t g, const std::string& name, const std::string& key) const {
    return array<std::int64_t>(g, name, key, H5T_NATIVE_INT64, 1, 1)[0];
  }
  double real(hid_t g, const std::string& name, const std::string& key) const {
    return array<double>(g, name, key, H5T_NATIVE_DOUBLE, 1, 1)[0];
  }
  std::string bytes(hid_t g, const std::string& name, const std::string& key) const {
    const auto v = array<unsigned char>(g, name, key, H5T_NATIVE_UCHAR, 1);
    return std::string(v.begin(), v.end());
  }
  std::string stringAttribute(hid_t obj, const char* name) const {
    if (H5Aexists(obj, name) <= 0) fail(name, "attribute missing: this is not an undex checkpoint");
    Hid attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
    Hid type(attr.ok() ? H5Aget_type(attr) : -1, H5Tclose);
    if (!type.ok() || H5Tget_class(type) != H5T_STRING || H5Tis_variable_str(type) != 0)
      fail(name, "is not a fixed-length string attribute");
    std::string s(H5Tget_size(type), '\0');
    if (H5Aread(attr, type, s.data()) < 0) fail(name, "cannot read: " + hdf5Reason());
    s.erase(s.find_last_not_of('\0') + 1);
    return s;
  }
  int intAttribute(hid_t obj, const char* name) const {
    if (H5Aexists(obj, name) <= 0) fail(name, "attribute missing: this is not an undex checkpoint");
    Hid attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
    int v = 0;
    if (!attr.ok() || H5Aread(attr, H5T_NATIVE_INT, &v) < 0)
      fail(name, "cannot read: " + hdf5Reason());
    return v;
  }
  // Names of the members of group `g`, in name order.
  std::vector<std::string> members(hid_t g, const std::string& key) const {
    H5G_info_t info;
    if (H5Gget_info(g, &info) < 0) fail(key, "cannot list: " + hdf5Reason());
    std::vector<std::string> names;
    for (hsize_t i = 0; i < info.nlinks; ++i) {
      const ssize_t len =
          H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
      if (len < 0) fail(key, "cannot list: " + hdf5Reason());
      std::string name(static_cast<std::size_t>(len) + 1, '\0');
      H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                         H5P_DEFAULT);
      name.resize(static_cast<std::size_t>(len));
      names.push_back(name);
    }
    return names;
  }

 private:
  fs::path path_;
};

}  // namespace

std::string caseHash(std::string_view text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

void writeCheckpoint(const fs::path& path, const Checkpoint& c) {
  silenceHdf5();
  std::string image;
  try {
    image = fileImage(path, c);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write " + path.string() + ": " + e.what());
  }
  writeTextAtomically(path, image);
}

Checkpoint readCheckpoint(const fs::path& path) {
  silenceHdf5();
  const Reader r(path);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    r.fail("",
           "no checkpoint here (a run writes one every [checkpoint] interval and when it is "
           "interrupted)");
  if (H5Fis_hdf5(path.c_str()) <= 0) r.fail("", "not an HDF5 file (damaged checkpoint?)");
  Hid f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.ok()) r.fail("", "cannot open: " + hdf5Reason());
  Checkpoint c;
  c.undex_version = r.stringAttribute(f, "undex_version");
  c.format = r.intAttribute(f, "checkpoint_format");
  // Refuse before reading anything else: another version may lay the file out differently, and
  // even the same layout would not continue the same computation.
  if (c.format != kCheckpointFormat || c.undex_version != UNDEX_VERSION)
    r.fail("undex_version", "written by undex " + c.undex_version + " (checkpoint format " +
                                std::to_string(c.format) + "); this is undex " + UNDEX_VERSION +
                                " (format " + std::to_string(kCheckpointFormat) +
                                "): resume it with that version, or start the case again with "
                                "--overwrite");
  c.case_hash = r.stringAttribute(f, "case_hash");
  c.case_file = r.stringAttribute(f, "case_file");
  c.case_text = r.bytes(f, "case_text", "case_text");
  if (caseHash(c.case_text) != c.case_hash)
    r.fail("case_text", "does not match its stored hash (damaged checkpoint)");
  {
    Hid g = r.group(f, "run");
    c.threads = static_cast<int>(r.integer(g, "threads", "run/threads"));
    c.resolution_factor = r.real(g, "resolution_factor", "run/resolution_factor");
  }
  {
    Hid g = r.group(f, "clock");
    c.clock.time = r.real(g, "time", "clock/time");
    c.clock.dt = r.real(g, "dt", "clock/dt");
    c.clock.step = static_cast<long>(r.integer(g, "step", "clock/step"));
    c.clock.have_rates = r.integer(g, "have_rates", "clock/have_rates") != 0;
  }
  {
    Hid g = r.group(f, "particles");
    const std::int64_t n = r.integer(g, "n_real", "particles/n_real");
    // Zero only in an MPI checkpoint's index (its particles are in the ranks' files) or in the
    // file of a rank whose region was empty.
    if (n < 0) r.fail("particles/n_real", "must not be negative");
    c.dimension = H5Lexists(g, "dimension", H5P_DEFAULT) > 0
                      ? static_cast<int>(r.integer(g, "dimension", "particles/dimension"))
                      : 2;
    if (c.dimension != 2 && c.dimension != 3)
      r.fail("particles/dimension", "must be 2 or 3, is " + std::to_string(c.dimension));
    auto read = [&](auto& P) {
      P.resize(static_cast<std::size_t>(n));
      P.n_real = static_cast<std::size_t>(n);
      P.forEachField([&](auto& a, const FieldInfo& field) {
        using T = typename std::decay_t<decltype(a)>::value_type;
        using Tr = ArrayTraits<T>;
        const std::string name = field.name;
        if constexpr (std::is_same_v<T, int>) {
          a = r.array<int>(g, name, "particles/" + name, Tr::mem(), 1, n);
        } else {
          const auto flat = r.array<double>(g, name, "particles/" + name, Tr::mem(), Tr::cols, n);
          std::memcpy(static_cast<void*>(a.data()), flat.data(), flat.size() * sizeof(double));
        }
      });
    };
    if (c.dimension == 3)
      read(c.particles3d);
    else
      read(c.particles);
  }
  {
    Hid d = r.group(f, "driver");
    Hid gi = r.group(d, "integers");
    for (const auto& k : r.members(gi, "driver/integers"))
      c.integers[k] = r.integer(gi, k, "driver/integers/" + k);
    Hid gr = r.group(d, "reals");
    for (const auto& k : r.members(gr, "driver/reals"))
      c.reals[k] = r.real(gr, k, "driver/reals/" + k);
    Hid gs = r.group(d, "series");
    for (const auto& k : r.members(gs, "driver/series"))
      c.series[k] = r.array<double>(gs, k, "driver/series/" + k, H5T_NATIVE_DOUBLE, 1);
    Hid gt = r.group(d, "texts");
    for (const auto& k : r.members(gt, "driver/texts"))
      c.texts[k] = r.bytes(gt, k, "driver/texts/" + k);
  }
  return c;
}

namespace {
template <int Dim>
Particles<Dim>& particlesOf(Checkpoint& c) {
  if constexpr (Dim == 3)
    return c.particles3d;
  else
    return c.particles;
}
template <int Dim>
const Particles<Dim>& particlesOf(const Checkpoint& c) {
  return particlesOf<Dim>(const_cast<Checkpoint&>(c));
}
}  // namespace

template <int Dim>
void captureState(const Simulation<Dim>& sim, Checkpoint& c) {
  static_assert(Dim == 2 || Dim == 3);
  const auto k = sim.clock();
  c.dimension = Dim;
  c.clock = {k.time, k.dt, k.step, k.have_rates};
  Particles<Dim>& P = particlesOf<Dim>(c);
  P = sim.particles();
  // Outside a step the arrays hold the real particles only; keep exactly those.
  P.resize(P.n_real);
}

template <int Dim>
void restoreState(const Checkpoint& c, const fs::path& checkpoint_path, Simulation<Dim>& sim) {
  static_assert(Dim == 2 || Dim == 3);
  const Reader r(checkpoint_path);
  if (c.dimension != Dim)
    r.fail("particles/dimension", "the checkpoint holds a " + std::to_string(c.dimension) +
                                      "D run but the case is " + std::to_string(Dim) + "D");
  const Particles<Dim>& P = particlesOf<Dim>(c);
  const std::size_t n = sim.particles().n_real;
  if (P.n_real != n)
    r.fail("particles/n_real", "holds " + std::to_string(P.n_real) +
                                   " particles but the case builds " + std::to_string(n) +
                                   " (another resolution or case?)");
  const int nmat = static_cast<int>(sim.materials().size());
  for (std::size_t i = 0; i < n; ++i)
    if (P.mat[i] < 0 || P.mat[i] >= nmat)
      r.fail("particles/mat", "material index " + std::to_string(P.mat[i]) +
                                  " out of range (the case has " + std::to_string(nmat) +
                                  " materials)");
  sim.mutableParticles() = P;
  sim.restoreClock({c.clock.time, c.clock.dt, c.clock.step, c.clock.have_rates});
}

template void captureState<2>(const Simulation<2>&, Checkpoint&);
template void captureState<3>(const Simulation<3>&, Checkpoint&);
template void restoreState<2>(const Checkpoint&, const fs::path&, Simulation<2>&);
template void restoreState<3>(const Checkpoint&, const fs::path&, Simulation<3>&);

void requireSameCase(const Checkpoint& c, const fs::path& checkpoint_path,
                     const std::string& case_file, const std::string& case_text) {
  if (caseHash(case_text) == c.case_hash && case_text == c.case_text) return;
  throw InputError(case_file, 0, "",
                   "is not the case file the checkpoint " + checkpoint_path.string() +
                       " was written from (" + c.case_file + ", " + c.case_hash + "; this file " +
                       caseHash(case_text) +
                       "): resume without a case argument to use the checkpoint's own copy, or "
                       "start this case afresh with --overwrite");
}

}  // namespace undex::io
