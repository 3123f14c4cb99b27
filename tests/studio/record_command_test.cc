// Runs `samp-studio record` (the binary is SAMP_STUDIO_BINARY) into a
// temporary folder and checks the files it writes against the same
// recording made in-process, its determinism, --seeds, its usage errors and
// that `samp-studio check` reads what it wrote.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/bvh/bvh.h"
#include "core/clip/clip.h"
#include "core/furniture/catalog.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "studio/locomotion.h"
#include "studio/scenarios.h"
#include "studio/style.h"
#include "tests/studio/run_studio.h"

namespace samp::studio {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

using testing::CommandRun;
using testing::RunStudio;

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

int Count(const std::string& text, const std::string& needle) {
  int count = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) {
    ++count;
  }
  return count;
}

class RecordCommandTest : public ::testing::Test {
 protected:
  // Unique per process, so parallel ctest runs do not share files.
  std::string Path(const std::string& name) const {
    return ::testing::TempDir() + "/record_command_" + std::to_string(getpid()) + "_" + name;
  }
};

TEST_F(RecordCommandTest, WritesTheClipOfTheScenarioPerformedByTheStyle) {
  const std::string out = Path("walk.sampclip");
  const CommandRun run = RunStudio("record --scenario=walk --seed=7 --route_seed=3 --out=" + out);
  ASSERT_EQ(run.exit_status, 0) << run.output;

  absl::StatusOr<clip::Clip> recorded = clip::ReadClipFile(out);
  ASSERT_TRUE(recorded.ok()) << recorded.status();
  EXPECT_EQ(recorded->sequence_id, "walk-route-3-seed-7");

  absl::StatusOr<LocomotionScript> script = BuildScenario(Scenario::kWalk, 3);
  ASSERT_TRUE(script.ok()) << script.status();
  absl::StatusOr<clip::Clip> expected = Locomote(*script, DrawStyle(7));
  ASSERT_TRUE(expected.ok()) << expected.status();
  EXPECT_EQ(recorded->frames.size(), expected->frames.size());
  expected->sequence_id = "walk-route-3-seed-7";
  absl::StatusOr<std::string> expected_bytes = clip::WriteClip(*expected);
  ASSERT_TRUE(expected_bytes.ok()) << expected_bytes.status();
  EXPECT_TRUE(ReadBytes(out) == *expected_bytes) << "the file is not the in-process recording";

  EXPECT_THAT(
      run.output,
      HasSubstr("walk-route-3-seed-7: " + std::to_string(expected->frames.size()) + " frames"));
  EXPECT_THAT(run.output, HasSubstr("root travelled"));
  EXPECT_THAT(run.output, HasSubstr("mean speed"));
}

TEST_F(RecordCommandTest, SameSeedGivesIdenticalFilesOtherSeedsDiffer) {
  const std::string a = Path("a.sampclip"), b = Path("b.sampclip"), c = Path("c.sampclip");
  ASSERT_EQ(RunStudio("record --scenario=turn --seed=2 --out=" + a).exit_status, 0);
  ASSERT_EQ(RunStudio("record --scenario=turn --seed=2 --out=" + b).exit_status, 0);
  ASSERT_EQ(RunStudio("record --scenario=turn --seed=3 --out=" + c).exit_status, 0);
  const std::string bytes_a = ReadBytes(a);
  ASSERT_FALSE(bytes_a.empty());
  EXPECT_TRUE(bytes_a == ReadBytes(b));
  EXPECT_FALSE(bytes_a == ReadBytes(c));
  // The defaults: style seed 1, route seed 1.
  const std::string d = Path("d.sampclip");
  ASSERT_EQ(RunStudio("record --scenario=idle --out=" + d).exit_status, 0);
  absl::StatusOr<clip::Clip> idle = clip::ReadClipFile(d);
  ASSERT_TRUE(idle.ok()) << idle.status();
  EXPECT_EQ(idle->sequence_id, "idle-route-1-seed-1");
}

TEST_F(RecordCommandTest, SeedsRangeWritesOneFilePerSeed) {
  const CommandRun run = RunStudio("record --scenario=walk --seeds=4-6 --route_seed=2 --out=" +
                                   Path("walk-{seed}.sampclip"));
  ASSERT_EQ(run.exit_status, 0) << run.output;
  for (int seed = 4; seed <= 6; ++seed) {
    absl::StatusOr<clip::Clip> c =
        clip::ReadClipFile(Path("walk-" + std::to_string(seed) + ".sampclip"));
    ASSERT_TRUE(c.ok()) << c.status();
    EXPECT_EQ(c->sequence_id, "walk-route-2-seed-" + std::to_string(seed));
  }
  EXPECT_THAT(run.output, HasSubstr("[2/3] seed 5"));
  EXPECT_EQ(Count(run.output, " frames, "), 3) << run.output;
  // A clip of the range is the clip of that seed alone.
  const std::string single = Path("walk-single-5.sampclip");
  ASSERT_EQ(RunStudio("record --scenario=walk --seed=5 --route_seed=2 --out=" + single).exit_status,
            0);
  EXPECT_TRUE(ReadBytes(single) == ReadBytes(Path("walk-5.sampclip")));
}

TEST_F(RecordCommandTest, WritesPictureAndBvh) {
  const std::string out = Path("pic.sampclip"), svg = Path("pic.svg"), bvh = Path("pic.bvh");
  const CommandRun run = RunStudio("record --scenario=run --seed=4 --out=" + out +
                                   " --picture=" + svg + " --bvh=" + bvh);
  ASSERT_EQ(run.exit_status, 0) << run.output;
  absl::StatusOr<clip::Clip> recorded = clip::ReadClipFile(out);
  ASSERT_TRUE(recorded.ok()) << recorded.status();
  const std::string picture = ReadBytes(svg);
  EXPECT_THAT(picture, HasSubstr("<svg"));
  EXPECT_THAT(picture, HasSubstr("run-route-1-seed-4"));
  EXPECT_EQ(Count(picture, "class=\"figure\""), 12);
  absl::StatusOr<bvh::Bvh> motion = bvh::ReadBvhFile(bvh);
  ASSERT_TRUE(motion.ok()) << motion.status();
  EXPECT_EQ(motion->joints.front().name, "pelvis");
  EXPECT_EQ(static_cast<size_t>(motion->num_frames), recorded->frames.size());
}

TEST_F(RecordCommandTest, RecordsTheRoomScenario) {
  if (!std::ifstream(std::string(furniture::kDefaultCc0Library)).good()) {
    GTEST_SKIP() << furniture::kDefaultCc0Library << " is not installed";
  }
  const std::string out = Path("room-{seed}.sampclip");
  const CommandRun run = RunStudio("record --scenario=room --seeds=1-2 --out=" + out);
  ASSERT_EQ(run.exit_status, 0) << run.output;
  for (int seed = 1; seed <= 2; ++seed) {
    absl::StatusOr<clip::Clip> c =
        clip::ReadClipFile(Path("room-" + std::to_string(seed) + ".sampclip"));
    ASSERT_TRUE(c.ok()) << c.status();
    EXPECT_EQ(c->sequence_id, "room-route-1-seed-" + std::to_string(seed));
    EXPECT_FALSE(c->frames.empty());
  }
}

TEST_F(RecordCommandTest, CheckReadsRecordedWalks) {
  const CommandRun record =
      RunStudio("record --scenario=walk --seeds=1-3 --out=" + Path("check-{seed}.sampclip"));
  ASSERT_EQ(record.exit_status, 0) << record.output;
  const CommandRun check = RunStudio("check --group walk " + Path("check-1.sampclip") + " " +
                                     Path("check-2.sampclip") + " " + Path("check-3.sampclip"));
  // Pass or fail is the locomotion's business (its own tests hold the
  // targets); here the clips must be readable and checked.
  EXPECT_TRUE(check.exit_status == 0 || check.exit_status == 3) << check.output;
  EXPECT_THAT(check.output, HasSubstr("overall (3 clips"));
  EXPECT_THAT(check.output, HasSubstr("diversity APD walk (3 clips"));
  EXPECT_THAT(check.output, HasSubstr("result: "));
}

TEST_F(RecordCommandTest, UsageErrorsAreExitTwoAndNameTheFlag) {
  const std::string out = " --out=" + Path("usage.sampclip");
  const struct {
    std::string arguments;
    std::string message;
  } cases[] = {
      {"record" + out, "--scenario: required"},
      {"record --scenario=jog" + out, "--scenario: unknown name 'jog'"},
      {"record --scenario=walk", "--out: required"},
      {"record --scenario=walk --seed=abc" + out, "--seed:"},
      {"record --scenario=walk --seed=-3" + out, "--seed:"},
      {"record --scenario=walk --route_seed=x" + out, "--route_seed:"},
      {"record --scenario=walk --seeds=5-2 --out=" + Path("{seed}.sampclip"), "--seeds:"},
      {"record --scenario=walk --seeds=7 --out=" + Path("{seed}.sampclip"), "--seeds:"},
      {"record --scenario=walk --seeds=1-1001 --out=" + Path("{seed}.sampclip"), "at most 1000"},
      {"record --scenario=walk --seeds=1-2" + out, "--out: must contain {seed}"},
      {"record --scenario=walk --seeds=1-2 --out=" + Path("{seed}.sampclip") +
           " --bvh=" + Path("x.bvh"),
       "--bvh: must contain {seed}"},
      {"record --scenario=walk --seed=1 --seeds=1-2 --out=" + Path("{seed}.sampclip"),
       "--seed and --seeds"},
      {"record --scenario=walk --picture=" + Path("x.png") + out, "--picture:"},
      {"record --scenario=walk --speed=3" + out, "unknown option --speed=3"},
      {"record --scenario=walk stray" + out, "unexpected argument stray"},
  };
  for (const auto& c : cases) {
    const CommandRun run = RunStudio(c.arguments);
    EXPECT_EQ(run.exit_status, 2) << c.arguments << "\n" << run.output;
    EXPECT_THAT(run.output, HasSubstr(c.message)) << c.arguments;
    EXPECT_THAT(run.output, HasSubstr("usage: samp-studio record")) << c.arguments;
  }
  EXPECT_FALSE(Exists(Path("usage.sampclip")));
}

TEST_F(RecordCommandTest, WriteFailureIsExitOne) {
  const CommandRun run =
      RunStudio("record --scenario=idle --out=" + Path("no_such_dir/clip.sampclip"));
  EXPECT_EQ(run.exit_status, 1) << run.output;
  EXPECT_THAT(run.output, HasSubstr("no_such_dir/clip.sampclip"));
  EXPECT_THAT(run.output, Not(HasSubstr("usage:")));
}

}  // namespace
}  // namespace samp::studio
