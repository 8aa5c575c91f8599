// The `undex run` / `undex check` drivers: scene → particles → simulation → observers.
#pragma once
#include <filesystem>
#include <string>

#include "case/scene.hpp"

namespace undex::app {

struct RunOptions {
  std::filesystem::path output_root = "output";
  bool overwrite = false;
  bool frames = true;
  double resolution_factor = 1.0;  // dx multiplied by this (2 = twice as coarse)
  int threads = 0;
  bool force = false;  // allow particle counts above the safety limit
};

// Loads `case_path` (empty: the built-in default scene) and applies the command-line overrides.
Scene loadScene(const std::string& case_path, const RunOptions& options);

// Prints particle counts, memory, first time step and estimated run time. Returns 0.
int checkCase(const Scene& scene, const RunOptions& options);

// Runs the scene to its end time, writing output/<case>/. Returns the process exit code.
int runCase(const Scene& scene, const RunOptions& options);

}  // namespace undex::app
