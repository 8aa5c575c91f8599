// Two run folders hold the same files, byte for byte: the CSV series, the collection and every
// file under vtp/ (pieces and .pvtp of an MPI run included). Shared by the restart and the MPI
// end-to-end tests.
#pragma once
#include <gtest/gtest.h>

#include <filesystem>

#include "run_undex.hpp"

namespace undex::test {

// Expects each of `b`'s files equal to `a`'s (and `a`'s non-empty); returns how many vtp/ files
// were compared, for the caller to check against the outputs it expects.
inline int expectSameRunFiles(const fs::path& a, const fs::path& b) {
  for (const char* f : {"energy.csv", "probes.csv", "damage.csv", "particles.pvd"}) {
    SCOPED_TRACE(f);
    const std::string ta = readFile(a / f);
    EXPECT_FALSE(ta.empty());
    EXPECT_EQ(ta, readFile(b / f));
  }
  int n = 0;
  for (const auto& e : fs::directory_iterator(a / "vtp")) {
    SCOPED_TRACE(e.path().filename().string());
    EXPECT_EQ(readFile(e.path()), readFile(b / "vtp" / e.path().filename()));
    ++n;
  }
  return n;
}

}  // namespace undex::test
