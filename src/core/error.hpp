// Errors that carry where they came from: an input error names file, line and key; a solver error
// names the particle, material, position and step. Both are caught in the app, never crash it.
#pragma once
#include <stdexcept>
#include <string>

namespace undex {

// A problem with user input (case file, command line). `line` is 0 when unknown.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string key, const std::string& what)
      : std::runtime_error(format(file, line, key, what)),
        file_(std::move(file)),
        line_(line),
        key_(std::move(key)) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }

 private:
  static std::string format(const std::string& file, int line, const std::string& key,
                            const std::string& what) {
    // Appends rather than operator+ chains: GCC 12 reports a false -Wrestrict on those.
    std::string s;
    s.reserve(file.size() + key.size() + what.size() + 24);
    s.append(file);
    if (line > 0) s.append(":").append(std::to_string(line));
    if (!key.empty()) s.append(": '").append(key).append("'");
    s.append(": ").append(what);
    return s;
  }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

// The numerical state went bad (NaN, dt collapse, runaway particle). The message is a full
// diagnostic; nothing further is written after it is thrown.
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Output could not be written (disk full, file too large, unwritable folder). The message names
// the file and the reason; the previous checkpoint and files are intact.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace undex
