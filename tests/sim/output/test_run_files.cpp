// Starting and resuming a run that writes a dump (sim/output/run_files, run_identity): a
// resume continues only the run of the same inputs, and a new run replaces nothing unasked.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sim/output/checkpoint.hpp"
#include "sim/output/run_files.hpp"
#include "sim/output/run_identity.hpp"
#include "sim/schema/errors.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/test_helpers.hpp"

namespace test_run_files {

namespace fs = std::filesystem;
using namespace jam;

using jam::testing::io_error_of;

class RunFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = test::sand_scene({0, 0, 0}, {1e-3, 1e-3, 1e-3});
    test::add_particle(scene_, {5e-4, 5e-4, 5e-4}, 1e-4);
  }
  jam::testing::ScratchDir scratch_{"run_files"};
  const fs::path& dir_ = scratch_.path();
  Scene scene_;
};

TEST_F(RunFilesTest, TheFilesOfADump) {
  const RunFiles f = run_files_for("out/run.h5");
  EXPECT_EQ(f.dump, "out/run.h5");
  EXPECT_EQ(f.xdmf, "out/run.xdmf");
  EXPECT_EQ(f.xdmf2, "out/run.xdmf2");
  EXPECT_EQ(f.checkpoint, "out/run.h5.checkpoint");
  EXPECT_EQ(f.profile_csv, "out/run.profile.csv");
  EXPECT_EQ(f.profile_json, "out/run.profile.json");
  EXPECT_EQ(run_files_for("out/run.dump").profile_csv, "out/run.dump.profile.csv");
}

TEST_F(RunFilesTest, AResumeNeedsTheCheckpointOfTheSameInputs) {
  const RunFiles f = run_files_for((dir_ / "run.h5").string());
  const std::string fp = run_fingerprint(scene_, std::nullopt, "");
  EXPECT_NE(io_error_of([&] { check_resume(f, fp); }).find("run.h5: no dump to resume"), std::string::npos);
  std::ofstream(f.dump) << "a dump";
  EXPECT_NE(io_error_of([&] { check_resume(f, fp); }).find("run.h5.checkpoint: no checkpoint to resume from"),
            std::string::npos);
  const World w = make_world(scene_);
  save_checkpoint(f.checkpoint, w, CheckpointTags{{}, fp, {}, {}});
  EXPECT_EQ(check_resume(f, fp).tags.fingerprint, fp);
  // Other inputs: a changed friction is another run, and the message names both fingerprints.
  Scene other = scene_;
  other.default_interaction.friction = 0.5;
  const std::string fp2 = run_fingerprint(other, std::nullopt, "");
  ASSERT_NE(fp2, fp);
  const std::string r = io_error_of([&] { check_resume(f, fp2); });
  EXPECT_NE(r.find("expected a checkpoint of these inputs (fingerprint " + fp2 + ")"), std::string::npos) << r;
  EXPECT_NE(r.find(fp), std::string::npos) << r;
  // Not the thread count: results do not depend on it.
  Scene threads = scene_;
  threads.run.threads = 2;
  EXPECT_EQ(run_fingerprint(threads, std::nullopt, ""), fp);
}

TEST_F(RunFilesTest, ANewRunReplacesOnlyWhenAsked) {
  const RunFiles f = run_files_for((dir_ / "run.h5").string());
  check_new_run(f, false);
  std::ofstream(f.xdmf) << "old sidecar";
  EXPECT_NE(io_error_of([&] { check_new_run(f, false); }).find("run.xdmf: already exists (pass --overwrite"),
            std::string::npos);
  check_new_run(f, true);
  remove_companions(f);
  std::ofstream(f.profile_json) << "{}";  // the profile of an earlier run is not replaced unasked either
  EXPECT_NE(io_error_of([&] { check_new_run(f, false); }).find("run.profile.json: already exists"), std::string::npos);
  remove_companions(f);
  EXPECT_FALSE(fs::exists(f.profile_json));
  EXPECT_FALSE(fs::exists(f.xdmf));
  EXPECT_NE(io_error_of([&] { check_new_run(run_files_for(dir_.string()), true); }).find("got a directory"),
            std::string::npos);
}

TEST_F(RunFilesTest, TheDigestIsOfTheStateBitForBit) {
  World a = make_world(scene_);
  World b = make_world(scene_);
  EXPECT_EQ(state_digest(a), state_digest(b));
  b.p.v[0].x() = std::nextafter(b.p.v[0].x(), 1.0);  // one bit of one velocity
  EXPECT_NE(state_digest(a), state_digest(b));
}

}  // namespace test_run_files
