// Files replaced in one step (sim/schema/atomic_file.hpp): the new text or the old, never a
// part, and no temporary left behind whatever happens.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "sim/schema/atomic_file.hpp"
#include "sim/schema/errors.hpp"
#include "tests/support/test_helpers.hpp"

namespace test_atomic_file {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

class AtomicFile : public ::testing::Test {
 protected:
  jam::testing::ScratchDir scratch_{"atomic_file"};
  const fs::path& dir_ = scratch_.path();
};

TEST_F(AtomicFile, WritesThenReplacesAndLeavesOnlyTheFile) {
  const fs::path p = dir_ / "summary.json";
  jam::schema::write_file_atomically(p, "first\n");
  EXPECT_EQ(read(p), "first\n");
  jam::schema::write_file_atomically(p, "second, longer\n");
  EXPECT_EQ(read(p), "second, longer\n");
  EXPECT_EQ(entries(dir_), 1u);
}

TEST_F(AtomicFile, AFailedWriteKeepsTheOldFileAndNamesItAndTheReason) {
  const fs::path p = dir_ / "run.h5.checkpoint";
  jam::schema::write_file_atomically(p, "old");
  try {
    jam::schema::write_through_temporary(p, "checkpoint", [](const fs::path& tmp) {
      std::ofstream(tmp) << "half";
      throw std::runtime_error("disk full");
    });
    ADD_FAILURE() << "no error";
  } catch (const jam::IoError& e) {
    EXPECT_EQ(std::string(e.what()), p.string() + ": cannot write the checkpoint, the previous one is kept (disk full)");
  }
  EXPECT_EQ(read(p), "old");
  EXPECT_EQ(entries(dir_), 1u);  // the half-written temporary is gone
}

TEST_F(AtomicFile, TemporariesAreHiddenBesideTheFileAndKeepTheExtensionWhenAsked) {
  const fs::path t = jam::schema::temporary_beside(dir_ / "layer.png", true);
  EXPECT_EQ(t.parent_path(), dir_);
  EXPECT_EQ(t.filename().string().rfind(".layer.png.tmp", 0), 0u) << t;
  EXPECT_EQ(t.extension(), ".png");
  EXPECT_NE(jam::schema::temporary_beside(dir_ / "layer.png", false).extension(), ".png");
}

TEST_F(AtomicFile, AnUnwritableFolderIsNamed) {
  const fs::path p = dir_ / "missing" / "page.html";
  try {
    jam::schema::write_file_atomically(p, "x", "page");
    ADD_FAILURE() << "no error";
  } catch (const jam::IoError& e) {
    EXPECT_NE(std::string(e.what()).find(p.string() + ": cannot write the page"), std::string::npos) << e.what();
  }
}

}  // namespace test_atomic_file
