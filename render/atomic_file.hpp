// The atomic writers live in src/io (the solver library writes checkpoints with them); render/
// keeps its historical names for them.
#pragma once
#include "io/atomic_file.hpp"

namespace undex::render {
using io::ensureDirectory;
using io::writeFileAtomically;
using io::writeTextAtomically;
}  // namespace undex::render
