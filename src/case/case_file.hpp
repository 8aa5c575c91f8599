// Case files: TOML (toml++) → validated Scene. The schema is documented in src/case/SCHEMA.md.
// Every problem with the input is an InputError naming file, line, key (a dotted path such as
// "numerics.dx", "bodies[1].radius", "materials.steel.jc_B") and what was expected.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "case/scene.hpp"

namespace undex {

// Reads and parses the case file at `path` (errors name `path`).
Scene loadCase(const std::string& path);

// Parses case-file text; `source_name` is used in messages and stored as Scene::source_file.
Scene parseCase(const std::string& text, const std::string& source_name);

// The candidate closest to `word` by edit distance when it is close enough to be a likely typo
// (distance ≤ 2, and less than half the word), else "". Used for "did you mean" hints.
std::string closestMatch(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace undex
