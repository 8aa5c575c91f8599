// Atomic file replacement: a reader (ParaView, a plotting script, a resumed run) sees either the
// old complete file or the new complete file, never a half-written one. Checkpoints, CSV series,
// .pvd collections and frames all go through writeFileAtomically.
#pragma once
#include <filesystem>
#include <functional>
#include <string_view>

namespace undex::io {

// Writes `path` by letting `produce` write a temporary file in the same folder (same file system,
// so rename is atomic), then fsyncs it, renames it over `path` and fsyncs the folder. On any
// failure (produce throws, the temp file is missing, fsync/rename fail) the temporary file is
// removed, `path` is left as it was, and std::runtime_error naming `path` is thrown.
void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path& temp)>& produce);

// writeFileAtomically for text content; write errors (ENOSPC, EFBIG, ...) throw.
void writeTextAtomically(const std::filesystem::path& path, std::string_view text);

// Creates `dir` (and parents) if needed; throws std::runtime_error naming `dir` if that fails or
// `dir` is not a directory.
void ensureDirectory(const std::filesystem::path& dir);

}  // namespace undex::io
