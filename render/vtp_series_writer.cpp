#include "render/vtp_series_writer.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkErrorCode.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkType.h>
#include <vtkXMLPolyDataWriter.h>

#include "render/atomic_file.hpp"
#include "render/poly_data.hpp"

namespace undex::render {

namespace fs = std::filesystem;

namespace {

// Collects VTK error messages instead of letting them go to the terminal; the exception we throw
// carries them.
void collectError(vtkObject*, unsigned long, void* client, void* call_data) {
  auto* text = static_cast<std::string*>(client);
  if (call_data != nullptr) *text += static_cast<const char*>(call_data);
}

// Index NNNNN from ".../particles_NNNNN.vtp", or -1.
long indexOf(const std::string& file) {
  const std::string stem = fs::path(file).stem().string();
  const std::size_t us = stem.rfind('_');
  if (us == std::string::npos) return -1;
  try {
    return std::stol(stem.substr(us + 1));
  } catch (const std::exception&) {
    return -1;
  }
}

// VTK XML's name of an array's value type.
const char* xmlTypeName(int vtk_type) {
  switch (vtk_type) {
    case VTK_DOUBLE:
      return "Float64";
    case VTK_FLOAT:
      return "Float32";
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
      return "Int8";
    case VTK_UNSIGNED_CHAR:
      return "UInt8";
    case VTK_SHORT:
      return "Int16";
    case VTK_UNSIGNED_SHORT:
      return "UInt16";
    case VTK_INT:
      return "Int32";
    case VTK_UNSIGNED_INT:
      return "UInt32";
    case VTK_LONG:
    case VTK_LONG_LONG:
    case VTK_ID_TYPE:
      return "Int64";
    case VTK_UNSIGNED_LONG:
    case VTK_UNSIGNED_LONG_LONG:
      return "UInt64";
    default:
      throw std::runtime_error("pvtp: an array of a type VTK XML cannot name");
  }
}

}  // namespace

std::string pvtpText(vtkPolyData* like, const std::vector<std::string>& pieces) {
  std::string t =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PPolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n"
      "  <PPolyData GhostLevel=\"0\">\n    <PPointData>\n";
  vtkPointData* pd = like->GetPointData();
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a) {
    vtkAbstractArray* arr = pd->GetAbstractArray(a);
    t += fmt::format("      <PDataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\"/>\n",
                     xmlTypeName(arr->GetDataType()), arr->GetName(), arr->GetNumberOfComponents());
  }
  const int points_type = like->GetPoints() ? like->GetPoints()->GetDataType() : VTK_DOUBLE;
  t += fmt::format(
      "    </PPointData>\n    <PPoints>\n      <PDataArray type=\"{}\" Name=\"Points\" "
      "NumberOfComponents=\"3\"/>\n    </PPoints>\n",
      xmlTypeName(points_type));
  for (const std::string& p : pieces) t += fmt::format("    <Piece Source=\"{}\"/>\n", p);
  t += "  </PPolyData>\n</VTKFile>\n";
  return t;
}

// The file is encoded in memory and written by writeTextAtomically, not by VTK itself:
// vtkXMLPolyDataWriter 9.1 crashes (a double free in DeletePositionArrays) when the disk fills
// in the middle of an inline-binary file (the series' default; the appended encoding survived the
// same test), where our own write reports ENOSPC as an error and leaves the previous file in place.
// The cost is the encoded frame held in memory twice (VTK's buffer and its copy) for the moment of
// the write, a few tens of MB at paper resolution.
void writeVtp(vtkPolyData* particles, const fs::path& path, VtpEncoding encoding,
              VtpCompression compression) {
  std::string encoded;
  {
    vtkNew<vtkXMLPolyDataWriter> writer;
    std::string errors;
    vtkNew<vtkCallbackCommand> on_error;
    on_error->SetCallback(&collectError);
    on_error->SetClientData(&errors);
    writer->AddObserver(vtkCommand::ErrorEvent, on_error);
    writer->SetInputData(particles);
    writer->WriteToOutputStringOn();
    if (encoding == VtpEncoding::Appended) {
      writer->SetDataModeToAppended();
      writer->EncodeAppendedDataOff();  // raw binary
    } else {
      writer->SetDataModeToBinary();  // base64 inside each <DataArray>: no <AppendedData>
    }
    if (compression == VtpCompression::LZ4) {
      writer->SetCompressorTypeToLZ4();
    } else {
      writer->SetCompressorTypeToZLib();
      writer->SetCompressionLevel(kZLibLevel);
    }
    writer->SetHeaderTypeToUInt64();  // > 4 GiB arrays stay addressable
    writer->SetIdTypeToInt64();
    const int ok = writer->Write();
    if (ok != 1 || writer->GetErrorCode() != vtkErrorCode::NoError) {
      throw std::runtime_error(
          fmt::format("vtkXMLPolyDataWriter failed ({}){}",
                      vtkErrorCode::GetStringFromErrorCode(writer->GetErrorCode()),
                      errors.empty() ? "" : ": " + errors));
    }
    encoded = writer->GetOutputString();
  }
  if (encoded.empty()) throw std::runtime_error("vtkXMLPolyDataWriter wrote nothing");
  writeTextAtomically(path, encoded);
}

VtpSeriesWriter::VtpSeriesWriter(fs::path output_case_dir)
    : VtpSeriesWriter(std::move(output_case_dir), Options{}) {}

VtpSeriesWriter::VtpSeriesWriter(fs::path output_case_dir, Options options)
    : dir_(std::move(output_case_dir)), options_(options) {
  ensureDirectory(dir_ / "vtp");
  if (options_.resume && fs::exists(pvdPath())) {
    entries_ = readPvd(pvdPath());
    for (const PvdEntry& e : entries_) next_index_ = std::max(next_index_, indexOf(e.file) + 1);
    next_index_ = std::max<long>(next_index_, static_cast<long>(entries_.size()));
  }
}

fs::path VtpSeriesWriter::write(const ParticleView& view) {
  return write(toPolyData(view, options_.mirror_full_model));
}

fs::path VtpSeriesWriter::write(vtkPolyData* particles) {
  const std::string relative = fmt::format("vtp/particles_{:05d}.vtp", next_index_);
  const fs::path path = dir_ / relative;
  writeVtp(particles, path, options_.encoding, options_.compression);
  std::vector<PvdEntry> updated = entries_;
  updated.push_back({timeOf(particles), relative});
  writePvd(pvdPath(), updated);  // only now does the series list the new file
  entries_ = std::move(updated);
  ++next_index_;
  return path;
}

fs::path VtpSeriesWriter::writePiece(vtkPolyData* piece, int rank) {
  const fs::path path = dir_ / fmt::format("vtp/particles_{:05d}_p{:04d}.vtp", next_index_, rank);
  writeVtp(piece, path, options_.encoding, options_.compression);
  return path;
}

void VtpSeriesWriter::commitPieces(vtkPolyData* piece, int ranks, double time_s, bool write_files) {
  const std::string relative = fmt::format("vtp/particles_{:05d}.pvtp", next_index_);
  std::vector<PvdEntry> updated = entries_;
  updated.push_back({time_s, relative});
  if (write_files) {
    std::vector<std::string> pieces;
    for (int r = 0; r < ranks; ++r)
      pieces.push_back(fmt::format("particles_{:05d}_p{:04d}.vtp", next_index_, r));
    writeTextAtomically(dir_ / relative, pvtpText(piece, pieces));
    writePvd(pvdPath(), updated);  // only now does the series list the new output
  }
  entries_ = std::move(updated);
  ++next_index_;
}

void VtpSeriesWriter::dropEntriesAfter(double time_s, bool write_file) {
  std::vector<PvdEntry> kept;
  long next = 0;
  for (const PvdEntry& e : entries_) {
    if (e.time_s <= time_s) {
      kept.push_back(e);
      next = std::max(next, indexOf(e.file) + 1);
    }
  }
  if (write_file) writePvd(pvdPath(), kept);
  entries_ = std::move(kept);
  next_index_ = std::max<long>(next, static_cast<long>(entries_.size()));
}

}  // namespace undex::render
