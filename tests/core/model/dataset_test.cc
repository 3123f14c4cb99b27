#include "core/model/dataset.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/model/motion_state.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/core/model/test_clips.h"

namespace samp::model {
namespace {

using L = FeatureLayout;
using ::testing::HasSubstr;

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
bool Exists(const std::string& path) { return std::ifstream(path).good(); }

std::string Message(const absl::Status& s) { return std::string(s.message()); }

// The checksum docs/datasets.md specifies (IEEE CRC-32), written out again
// here so tests can forge headers independently of the implementation.
uint32_t Crc32(const std::string& bytes, size_t n) {
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    crc ^= static_cast<unsigned char>(bytes[i]);
    for (int k = 0; k < 8; ++k) crc = (crc & 1u) ? 0xEDB88320u ^ (crc >> 1) : crc >> 1;
  }
  return crc ^ 0xFFFFFFFFu;
}
void PutLe(std::string* bytes, size_t at, uint64_t v, int n) {
  for (int i = 0; i < n; ++i) (*bytes)[at + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
}
TEST(DatasetCrcTest, TheTestsChecksumIsTheStandardCrc32) {
  EXPECT_EQ(Crc32("123456789", 9), 0xCBF43926u);  // the published check value
}

// Rewrites the header CRC after a deliberate edit.
void ResealHeader(std::string* bytes) { PutLe(bytes, 60, Crc32(*bytes, 60), 4); }

// Deterministic frame contents: feature i of frame f of sequence s.
struct FrameData {
  std::vector<float> x, y, interaction;
};
FrameData MakeFrame(uint32_t seed, float offset) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  FrameData d;
  d.x.resize(L::kMotionSize);
  d.y.resize(L::kMotionSize);
  d.interaction.resize(L::kInteractionSize);
  for (float& v : d.x) v = offset + u(rng);
  for (float& v : d.y) v = offset + 2.0f * u(rng);
  for (int c = 0; c < L::kGridCells; ++c) {
    float* cell = &d.interaction[L::kInteraction.At(c)];
    cell[0] = offset + u(rng);
    cell[1] = u(rng);
    cell[2] = u(rng);
    cell[3] = 0.5f + 0.5f * u(rng);
  }
  // One constant feature: its deviation is 0 and must be stored as 1.
  d.x[7] = 0.25f;
  return d;
}

struct SequenceSpec {
  std::string id;
  std::string object;
  Split split;
  int frames;
  float offset;  // test frames are far from training frames
};

const std::vector<SequenceSpec>& Sequences() {
  static const auto* specs = new std::vector<SequenceSpec>{
      {"walk-1", "", Split::kTrain, 4, 0.0f},
      {"sit-chair-a", "chair-a", Split::kTrain, 3, 1.0f},
      {"sit-chair-b", "chair-b", Split::kTest, 2, 100.0f},
      {"sit-chair-a-2", "chair-a", Split::kTrain, 1, -1.0f},
  };
  return *specs;
}

uint32_t SeedOf(size_t sequence, int frame) {
  return static_cast<uint32_t>(1000 * sequence + frame);
}

std::string WriteMotionDataset(const std::string& name) {
  const std::string path = TempPath(name);
  auto writer = MotionDatasetWriter::Create(path);
  EXPECT_TRUE(writer.ok()) << writer.status();
  for (size_t s = 0; s < Sequences().size(); ++s) {
    const SequenceSpec& spec = Sequences()[s];
    auto index = (*writer)->BeginSequence(spec.id, spec.object, spec.split);
    EXPECT_TRUE(index.ok()) << index.status();
    EXPECT_EQ(*index, s);
    for (int f = 0; f < spec.frames; ++f) {
      const FrameData d = MakeFrame(SeedOf(s, f), spec.offset);
      EXPECT_TRUE((*writer)->AddFrame(d.x, d.y, d.interaction).ok());
    }
  }
  auto summary = (*writer)->Finish();
  EXPECT_TRUE(summary.ok()) << summary.status();
  EXPECT_EQ(summary->frames, 10u);
  EXPECT_EQ(summary->train_frames, 8u);
  EXPECT_EQ(summary->test_frames, 2u);
  EXPECT_EQ(summary->sequences, 4u);
  EXPECT_EQ(summary->file_bytes, ReadAll(path).size());
  return path;
}

// ===========================================================================
// MotionNet dataset

TEST(MotionDatasetTest, WriteReadRoundTrip) {
  const std::string path = WriteMotionDataset("round_trip.motion");
  auto reader = MotionDatasetReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.status();
  const MotionDatasetReader& r = **reader;
  EXPECT_EQ(r.frame_count(), 10u);
  EXPECT_EQ(r.FrameCount(Split::kTrain), 8u);
  EXPECT_EQ(r.FrameCount(Split::kTest), 2u);
  ASSERT_EQ(r.sequences().size(), Sequences().size());
  uint64_t first = 0;
  for (size_t s = 0; s < Sequences().size(); ++s) {
    const MotionSequence& seq = r.sequences()[s];
    EXPECT_EQ(seq.id, Sequences()[s].id);
    EXPECT_EQ(seq.object_id, Sequences()[s].object);
    EXPECT_EQ(seq.split, Sequences()[s].split);
    EXPECT_EQ(seq.first_frame, first);
    EXPECT_EQ(seq.frame_count, static_cast<uint64_t>(Sequences()[s].frames));
    for (int f = 0; f < Sequences()[s].frames; ++f) {
      MotionFrame frame;
      ASSERT_TRUE(r.ReadFrame(first + f, &frame).ok());
      const FrameData d = MakeFrame(SeedOf(s, f), Sequences()[s].offset);
      EXPECT_EQ(frame.sequence, s);
      EXPECT_EQ(frame.frame_in_sequence, static_cast<uint32_t>(f));
      EXPECT_TRUE(std::equal(d.x.begin(), d.x.end(), frame.x.begin()));
      EXPECT_TRUE(std::equal(d.y.begin(), d.y.end(), frame.y.begin()));
      EXPECT_TRUE(
          std::equal(d.interaction.begin(), d.interaction.end(), frame.interaction.begin()));
    }
    first += seq.frame_count;
  }
  MotionFrame unused;
  EXPECT_EQ(r.ReadFrame(10, &unused).code(), absl::StatusCode::kOutOfRange);
}

TEST(MotionDatasetTest, LoadReturnsTheFramesOfOneSplitInFileOrder) {
  auto reader = MotionDatasetReader::Open(WriteMotionDataset("load.motion"));
  ASSERT_TRUE(reader.ok()) << reader.status();
  auto test = (*reader)->Load(Split::kTest);
  ASSERT_TRUE(test.ok()) << test.status();
  ASSERT_EQ(test->frames, 2u);
  EXPECT_EQ(test->x.size(), 2u * L::kMotionSize);
  EXPECT_EQ(test->grid.size(), 2u);
  EXPECT_EQ(test->frame.size(), 2u);
  EXPECT_EQ(test->sequence, (std::vector<uint32_t>{2, 2}));
  EXPECT_EQ(test->frame_in_sequence, (std::vector<uint32_t>{0, 1}));
  const FrameData second = MakeFrame(SeedOf(2, 1), 100.0f);
  EXPECT_EQ(test->y[L::kMotionSize + 5], second.y[5]);

  auto all = (*reader)->Load(std::nullopt);
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->frames, 10u);
  EXPECT_EQ(all->sequence, (std::vector<uint32_t>{0, 0, 0, 0, 1, 1, 1, 2, 2, 3}));
  auto train = (*reader)->Load(Split::kTrain);
  ASSERT_TRUE(train.ok());
  EXPECT_EQ(train->frames, 8u);
  EXPECT_EQ(train->sequence.back(), 3u);
}

TEST(MotionDatasetTest, StatisticsCoverTrainingFramesOnly) {
  auto reader = MotionDatasetReader::Open(WriteMotionDataset("stats.motion"));
  ASSERT_TRUE(reader.ok()) << reader.status();
  const MotionStats& stats = (*reader)->stats();
  EXPECT_EQ(stats.frame_count, 8u);
  ASSERT_EQ(stats.x.mean.size(), static_cast<size_t>(L::kMotionSize));
  ASSERT_EQ(stats.y.stddev.size(), static_cast<size_t>(L::kMotionSize));
  ASSERT_EQ(stats.interaction.mean.size(), static_cast<size_t>(L::kInteractionSize));

  // The same statistics by hand, in double, over the training frames.
  std::vector<FrameData> train;
  for (size_t s = 0; s < Sequences().size(); ++s) {
    if (Sequences()[s].split != Split::kTrain) continue;
    for (int f = 0; f < Sequences()[s].frames; ++f) {
      train.push_back(MakeFrame(SeedOf(s, f), Sequences()[s].offset));
    }
  }
  auto check = [&](const FeatureStats& got, auto block, size_t n, const char* what) {
    for (size_t i = 0; i < n; ++i) {
      double sum = 0, sq = 0;
      for (const FrameData& d : train) sum += (d.*block)[i];
      const double mean = sum / train.size();
      for (const FrameData& d : train) sq += ((d.*block)[i] - mean) * ((d.*block)[i] - mean);
      double sd = std::sqrt(sq / train.size());
      if (sd < kMinStddev) sd = 1.0;
      ASSERT_NEAR(got.mean[i], mean, 1e-5) << what << "[" << i << "]";
      ASSERT_NEAR(got.stddev[i], sd, 1e-5) << what << "[" << i << "]";
    }
  };
  check(stats.x, &FrameData::x, L::kMotionSize, "x");
  check(stats.y, &FrameData::y, L::kMotionSize, "y");
  check(stats.interaction, &FrameData::interaction, L::kInteractionSize, "interaction");
  // The test frames sit near 100: had they been counted, means would be ~20.
  EXPECT_LT(std::fabs(stats.x.mean[0]), 1.0f);
  EXPECT_EQ(stats.x.stddev[7], 1.0f);  // a constant feature
  EXPECT_EQ(stats.x.mean[7], 0.25f);
}

TEST(MotionDatasetTest, NoTrainingFramesGivesUnitStatistics) {
  const std::string path = TempPath("test_only.motion");
  auto writer = MotionDatasetWriter::Create(path);
  ASSERT_TRUE(writer.ok());
  ASSERT_TRUE((*writer)->BeginSequence("s", "obj", Split::kTest).ok());
  const FrameData d = MakeFrame(1, 3.0f);
  ASSERT_TRUE((*writer)->AddFrame(d.x, d.y, d.interaction).ok());
  ASSERT_TRUE((*writer)->Finish().ok());
  auto reader = MotionDatasetReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.status();
  EXPECT_EQ((*reader)->stats().frame_count, 0u);
  EXPECT_EQ((*reader)->stats().y.mean[3], 0.0f);
  EXPECT_EQ((*reader)->stats().y.stddev[3], 1.0f);
}

TEST(MotionDatasetTest, EmptyDatasetRoundTrips) {
  const std::string path = TempPath("empty.motion");
  auto writer = MotionDatasetWriter::Create(path);
  ASSERT_TRUE(writer.ok());
  ASSERT_TRUE((*writer)->Finish().ok());
  auto reader = MotionDatasetReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.status();
  EXPECT_EQ((*reader)->frame_count(), 0u);
  EXPECT_TRUE((*reader)->sequences().empty());
}

// The studio's exporter path: training pairs from a clip, no object.
TEST(MotionDatasetTest, StoresTrainingPairsFromAClip) {
  const skeleton::Skeleton body = *skeleton::Skeleton::Create();
  const clip::Clip clip = testing::TurningWalk(body, 40);
  const std::string path = TempPath("clip.motion");
  auto writer = MotionDatasetWriter::Create(path);
  ASSERT_TRUE(writer.ok());
  ASSERT_TRUE((*writer)->BeginSequence(clip.sequence_id, "", Split::kTrain).ok());
  std::array<float, L::kMotionSize> x, y;
  std::array<float, L::kInteractionSize> empty;
  FillEmptyInteraction(absl::MakeSpan(empty));
  for (size_t t = 0; t + 1 < clip.frames.size(); ++t) {
    ASSERT_TRUE(EncodeTrainingPair(clip, t, absl::MakeSpan(x), absl::MakeSpan(y)).ok());
    ASSERT_TRUE((*writer)->AddFrame(x, y, empty).ok());
  }
  ASSERT_TRUE((*writer)->Finish().ok());
  auto reader = MotionDatasetReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.status();
  ASSERT_EQ((*reader)->frame_count(), 39u);
  MotionFrame frame;
  ASSERT_TRUE((*reader)->ReadFrame(20, &frame).ok());
  ASSERT_TRUE(EncodeTrainingPair(clip, 20, absl::MakeSpan(x), absl::MakeSpan(y)).ok());
  EXPECT_EQ(frame.x, x);
  EXPECT_EQ(frame.y, y);
  // The pelvis's x over its own root is exactly constant: unit deviation.
  EXPECT_EQ((*reader)->stats().x.stddev[L::kPose.At(0, L::kPosePosition)], 1.0f);
  EXPECT_GT((*reader)->stats().x.stddev[L::kTrajectory.At(0, L::kTrajectoryPosition + 1)], 0.1f);
}

TEST(MotionDatasetTest, WriterRefusesBadInput) {
  auto writer = MotionDatasetWriter::Create(TempPath("bad_input.motion"));
  ASSERT_TRUE(writer.ok());
  MotionDatasetWriter& w = **writer;
  FrameData d = MakeFrame(3, 0.0f);
  EXPECT_EQ(w.AddFrame(d.x, d.y, d.interaction).code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(w.BeginSequence("", "", Split::kTrain).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(w.BeginSequence(std::string(257, 'a'), "", Split::kTrain).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(w.BeginSequence("a", std::string(257, 'o'), Split::kTrain).status().code(),
            absl::StatusCode::kInvalidArgument);
  ASSERT_TRUE(w.BeginSequence(std::string(256, 'a'), "table", Split::kTrain).ok());
  EXPECT_EQ(w.BeginSequence(std::string(256, 'a'), "", Split::kTrain).status().code(),
            absl::StatusCode::kInvalidArgument);
  // The split is by object: a training object never appears in the test split.
  const absl::Status split = w.BeginSequence("other", "table", Split::kTest).status();
  EXPECT_EQ(split.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(Message(split), HasSubstr("\"table\" is already in the train split"));

  EXPECT_EQ(w.AddFrame(absl::MakeSpan(d.x).subspan(1), d.y, d.interaction).code(),
            absl::StatusCode::kInvalidArgument);
  d.y[L::kPose.At(0, L::kPoseForward + 2)] = std::nanf("");
  const absl::Status nan = w.AddFrame(d.x, d.y, d.interaction);
  EXPECT_EQ(nan.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(Message(nan), HasSubstr("y[5] (pose[pelvis].forward.z): not finite"));
  d = MakeFrame(3, 0.0f);
  d.interaction[L::kInteraction.At(9, L::kCellOccupancy)] = 1.5f;
  const absl::Status occ = w.AddFrame(d.x, d.y, d.interaction);
  EXPECT_EQ(occ.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(Message(occ), HasSubstr("interaction[0,1,1].occupancy"));
  // Nothing refused was written.
  ASSERT_TRUE(w.Finish().ok());
  auto reader = MotionDatasetReader::Open(TempPath("bad_input.motion"));
  ASSERT_TRUE(reader.ok()) << reader.status();
  EXPECT_EQ((*reader)->frame_count(), 0u);
  EXPECT_EQ(w.Finish().status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(w.BeginSequence("late", "", Split::kTrain).status().code(),
            absl::StatusCode::kFailedPrecondition);
}

// A grid in world coordinates: cell centres spread over a box, occupancies
// in [0, 1].
std::vector<float> WorldGrid(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> grid(L::kInteractionSize);
  for (int c = 0; c < L::kGridCells; ++c) {
    grid[4 * c + 0] = 3.0f + u(rng);
    grid[4 * c + 1] = 0.5f + 0.5f * u(rng);
    grid[4 * c + 2] = -2.0f + u(rng);
    grid[4 * c + 3] = 0.5f + 0.5f * u(rng);
  }
  return grid;
}

geometry::Rigid Root(float yaw, float x, float z) {
  return geometry::YawTranslation(yaw, geometry::Vec3(x, 0.0f, z));
}

// Version 2 keeps I as a grid index and the root: reading gives each
// frame's grid in its root (and zeros without one), Load's arrays the same.
TEST(MotionDatasetTest, GridFramesReadBackAsTheGridInTheirRoot) {
  const std::string path = TempPath("grids.motion");
  auto writer = MotionDatasetWriter::Create(path);
  ASSERT_TRUE(writer.ok());
  const std::vector<float> a = WorldGrid(1), b = WorldGrid(2);
  auto ga = (*writer)->AddGrid(a);
  auto gb = (*writer)->AddGrid(b);
  ASSERT_TRUE(ga.ok() && gb.ok());
  EXPECT_EQ(*ga, 0u);
  EXPECT_EQ(*gb, 1u);
  ASSERT_TRUE((*writer)->BeginSequence("s", "chair", Split::kTrain).ok());
  const FrameData d = MakeFrame(3, 0.0f);
  const std::vector<uint32_t> grids = {*ga, kNoGrid, *gb, *ga};
  std::vector<geometry::Rigid> roots;
  for (size_t f = 0; f < grids.size(); ++f) {
    roots.push_back(Root(0.7f * static_cast<float>(f), 0.5f * f, -0.3f * f));
    ASSERT_TRUE((*writer)->AddFrame(d.x, d.y, grids[f], roots.back()).ok());
  }
  auto summary = (*writer)->Finish();
  ASSERT_TRUE(summary.ok()) << summary.status();
  // Header, 4 frames of 5,240 bytes, the table (one 27-byte entry and its
  // CRC), the statistics (26,748 bytes) and the grid section (a count, 2
  // grids of 8,192 bytes, a CRC): docs/datasets.md.
  constexpr uint64_t kBytes = 64 + 4 * 5240 + (27 + 4) + 26748 + (4 + 2 * 8192 + 4);
  EXPECT_EQ(summary->file_bytes, kBytes);
  EXPECT_EQ(ReadAll(path).size(), kBytes);
  auto reader = MotionDatasetReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.status();
  EXPECT_EQ((*reader)->grid_count(), 2u);
  auto arrays = (*reader)->Load(std::nullopt);
  ASSERT_TRUE(arrays.ok());
  MotionFrame frame;
  std::vector<float> loaded(L::kInteractionSize);
  for (size_t f = 0; f < grids.size(); ++f) {
    ASSERT_TRUE((*reader)->ReadFrame(f, &frame).ok());
    arrays->Interaction(f, absl::MakeSpan(loaded));
    EXPECT_TRUE(std::equal(loaded.begin(), loaded.end(), frame.interaction.begin())) << f;
    const std::vector<float>* world = grids[f] == *ga ? &a : grids[f] == *gb ? &b : nullptr;
    for (int c = 0; c < L::kGridCells; ++c) {
      const float* got = &frame.interaction[4 * c];
      if (world == nullptr) {
        EXPECT_EQ(got[0], 0.0f);
        EXPECT_EQ(got[3], 0.0f);
        continue;
      }
      // The cell's centre in the root's frame: R^T (p - t), to rounding.
      const geometry::Vec3 p((*world)[4 * c], (*world)[4 * c + 1], (*world)[4 * c + 2]);
      const geometry::Vec3 local = roots[f].inverse() * p;
      EXPECT_NEAR(got[0], local.x(), 1e-5f);
      EXPECT_NEAR(got[1], local.y(), 1e-5f);
      EXPECT_NEAR(got[2], local.z(), 1e-5f);
      EXPECT_EQ(got[3], (*world)[4 * c + 3]);
    }
  }
  // The statistics cover the rebuilt I.
  EXPECT_EQ((*reader)->stats().frame_count, 4u);
  float mean0 = 0.0f;
  for (size_t f = 0; f < grids.size(); ++f) {
    ASSERT_TRUE((*reader)->ReadFrame(f, &frame).ok());
    mean0 += frame.interaction[0] / 4.0f;
  }
  EXPECT_NEAR((*reader)->stats().interaction.mean[0], mean0, 1e-4f);
}

TEST(MotionDatasetTest, GridsAndRootsAreChecked) {
  auto writer = MotionDatasetWriter::Create(TempPath("badgrids.motion"));
  ASSERT_TRUE(writer.ok());
  std::vector<float> grid = WorldGrid(4);
  grid[3] = 1.5f;  // an occupancy outside [0, 1]
  EXPECT_THAT(Message((*writer)->AddGrid(grid).status()), HasSubstr("grids[0][3]"));
  grid[3] = 0.5f;
  EXPECT_EQ((*writer)->AddGrid(absl::MakeSpan(grid).subspan(1)).status().code(),
            absl::StatusCode::kInvalidArgument);
  ASSERT_TRUE((*writer)->AddGrid(grid).ok());
  ASSERT_TRUE((*writer)->BeginSequence("s", "", Split::kTrain).ok());
  const FrameData d = MakeFrame(5, 0.0f);
  EXPECT_THAT(Message((*writer)->AddFrame(d.x, d.y, 1, Root(0, 0, 0))),
              HasSubstr("frame 0: grid: 1 is not one of the 1 grids"));
  geometry::Rigid stretched = Root(0, 0, 0);
  stretched.linear()(0, 0) = 2.0f;
  EXPECT_THAT(Message((*writer)->AddFrame(d.x, d.y, 0, stretched)),
              HasSubstr("frame 0: frame: not finite and rigid"));
  EXPECT_TRUE((*writer)->AddFrame(d.x, d.y, 0, Root(1, 2, 3)).ok());
  DatasetLimits limits;
  limits.max_grids = 1;
  auto small = MotionDatasetWriter::Create(TempPath("onegrid.motion"), limits);
  ASSERT_TRUE(small.ok());
  ASSERT_TRUE((*small)->AddGrid(grid).ok());
  EXPECT_EQ((*small)->AddGrid(grid).status().code(), absl::StatusCode::kResourceExhausted);
}

TEST(MotionDatasetTest, WriterStreamsToAPartialFileAndRemovesItWhenAbandoned) {
  const std::string path = TempPath("abandoned.motion");
  std::remove(path.c_str());
  {
    auto writer = MotionDatasetWriter::Create(path);
    ASSERT_TRUE(writer.ok());
    ASSERT_TRUE((*writer)->BeginSequence("s", "", Split::kTrain).ok());
    const FrameData d = MakeFrame(1, 0.0f);
    for (int i = 0; i < 40; ++i) ASSERT_TRUE((*writer)->AddFrame(d.x, d.y, d.interaction).ok());
    EXPECT_FALSE(Exists(path));
    // The frames are on disk already (up to the stdio buffer), not held in memory.
    EXPECT_GE(ReadAll(path + ".partial").size(), 40u * 5240u - 65536u);
  }
  EXPECT_FALSE(Exists(path));
  EXPECT_FALSE(Exists(path + ".partial"));
  EXPECT_EQ(MotionDatasetWriter::Create("/nonexistent-dir/x.motion").status().code(),
            absl::StatusCode::kInternal);
}

TEST(MotionDatasetTest, LimitsAreEnforcedByWriterAndReader) {
  DatasetLimits limits;
  limits.max_frames = 3;
  limits.max_sequences = 2;
  const std::string path = TempPath("limits.motion");
  auto writer = MotionDatasetWriter::Create(path, limits);
  ASSERT_TRUE(writer.ok());
  ASSERT_TRUE((*writer)->BeginSequence("a", "", Split::kTrain).ok());
  ASSERT_TRUE((*writer)->BeginSequence("b", "", Split::kTrain).ok());
  EXPECT_EQ((*writer)->BeginSequence("c", "", Split::kTrain).status().code(),
            absl::StatusCode::kResourceExhausted);
  const FrameData d = MakeFrame(1, 0.0f);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE((*writer)->AddFrame(d.x, d.y, d.interaction).ok());
  EXPECT_EQ((*writer)->AddFrame(d.x, d.y, d.interaction).code(),
            absl::StatusCode::kResourceExhausted);
  ASSERT_TRUE((*writer)->Finish().ok());

  EXPECT_TRUE(MotionDatasetReader::Open(path, limits).ok());
  DatasetLimits tighter = limits;
  tighter.max_frames = 2;
  EXPECT_EQ(MotionDatasetReader::Open(path, tighter).status().code(),
            absl::StatusCode::kResourceExhausted);
  tighter = limits;
  tighter.max_sequences = 1;
  EXPECT_EQ(MotionDatasetReader::Open(path, tighter).status().code(),
            absl::StatusCode::kResourceExhausted);

  DatasetLimits bad;
  bad.max_frames = 0;
  EXPECT_EQ(ValidateDatasetLimits(bad).code(), absl::StatusCode::kInvalidArgument);
  bad = {};
  bad.max_objects = (1u << 24) + 1;
  EXPECT_THAT(Message(ValidateDatasetLimits(bad)), HasSubstr("dataset_limits.max_objects"));
}

// A header that claims 2^26 frames (and is properly sealed) is refused on
// the counts before anything is allocated.
TEST(MotionDatasetTest, HugeCountsInAValidHeaderAreRefusedWithoutAllocating) {
  std::string bytes = ReadAll(WriteMotionDataset("huge.motion"));
  std::string frames = bytes;
  PutLe(&frames, 40, uint64_t{1} << 40, 8);
  ResealHeader(&frames);
  EXPECT_EQ(MotionDatasetReader::FromBytes(frames).status().code(),
            absl::StatusCode::kResourceExhausted);
  frames = bytes;
  PutLe(&frames, 40, 1'000'000, 8);  // within the limit, but the bytes are not there
  ResealHeader(&frames);
  const absl::Status s = MotionDatasetReader::FromBytes(frames).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(Message(s), HasSubstr("truncated"));
  std::string table = bytes;
  PutLe(&table, 48, uint64_t{1} << 50, 8);  // table bytes
  ResealHeader(&table);
  EXPECT_EQ(MotionDatasetReader::FromBytes(table).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(MotionDatasetTest, ForeignFilesAreRefusedWithTheReason) {
  const std::string bytes = ReadAll(WriteMotionDataset("foreign.motion"));
  std::string magic = bytes;
  magic[4] = 'X';
  EXPECT_THAT(Message(MotionDatasetReader::FromBytes(magic).status()),
              HasSubstr("not a MotionNet dataset"));
  // Version 1 stored I whole in every frame; this reader reads 2.
  std::string version = bytes;
  PutLe(&version, 8, 1, 4);
  ResealHeader(&version);
  EXPECT_THAT(Message(MotionDatasetReader::FromBytes(version).status()),
              HasSubstr("version 1 is not supported (only 2)"));
  std::string layout = bytes;
  PutLe(&layout, 16, LayoutHash() + 1, 8);
  ResealHeader(&layout);
  const absl::Status s = MotionDatasetReader::FromBytes(layout).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(Message(s), HasSubstr("feature layout mismatch"));
  std::string size = bytes;
  PutLe(&size, 24, 646, 4);
  ResealHeader(&size);
  EXPECT_THAT(Message(MotionDatasetReader::FromBytes(size).status()),
              HasSubstr("x_size must be 647, got 646"));
  EXPECT_EQ(MotionDatasetReader::Open(TempPath("missing.motion")).status().code(),
            absl::StatusCode::kNotFound);
}

TEST(MotionDatasetTest, TruncatedFilesAreDataLoss) {
  const std::string bytes = ReadAll(WriteMotionDataset("truncated.motion"));
  std::vector<size_t> cuts = {
      0, 1, 8, 63, 64, 65, 64 + 13380, bytes.size() - 26748, bytes.size() - 4, bytes.size() - 1};
  for (size_t at = 100; at < bytes.size(); at += 997) cuts.push_back(at);
  for (size_t cut : cuts) {
    const absl::Status s = MotionDatasetReader::FromBytes(bytes.substr(0, cut)).status();
    EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss) << "cut at " << cut << ": " << s;
  }
  const absl::Status trailing = MotionDatasetReader::FromBytes(bytes + "x").status();
  EXPECT_EQ(trailing.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(Message(trailing), HasSubstr("trailing bytes"));
}

// Every corrupted byte is caught: when opening (header, table, statistics)
// or when the frame is read (its record CRC).
TEST(MotionDatasetTest, CorruptedBytesAreAlwaysDetected) {
  const std::string bytes = ReadAll(WriteMotionDataset("corrupt.motion"));
  const size_t records_end = 64 + 10 * 13380;
  std::vector<size_t> offsets;
  for (size_t i = 0; i < 64 + 16; ++i) offsets.push_back(i);
  for (size_t i = 64; i < records_end; i += 211) offsets.push_back(i);
  for (size_t i = records_end; i < bytes.size(); i += (i < records_end + 200 ? 1 : 97)) {
    offsets.push_back(i);
  }
  offsets.push_back(bytes.size() - 1);
  for (size_t at : offsets) {
    for (unsigned char mask : {0x01, 0x80, 0xFF}) {
      std::string bad = bytes;
      bad[at] = static_cast<char>(bad[at] ^ mask);
      auto reader = MotionDatasetReader::FromBytes(bad);
      if (!reader.ok()) continue;
      EXPECT_FALSE((*reader)->Load(std::nullopt).ok()) << "byte " << at << " ^ " << int{mask};
    }
  }
}

TEST(MotionDatasetTest, ConcurrentReadsAgree) {
  auto reader = MotionDatasetReader::Open(WriteMotionDataset("threads.motion"));
  ASSERT_TRUE(reader.ok());
  std::vector<int> failures(2, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t) {
    threads.emplace_back([&, t] {
      auto frame = std::make_unique<MotionFrame>();
      for (int round = 0; round < 50; ++round) {
        const uint64_t i = (round * 7 + t) % 10;
        if (!(*reader)->ReadFrame(i, frame.get()).ok()) ++failures[t];
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(failures, (std::vector<int>{0, 0}));
}

// ===========================================================================
// GoalNet dataset

std::vector<float> MakeGrid(uint32_t seed, float offset) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> grid(L::kInteractionSize);
  for (int c = 0; c < L::kGridCells; ++c) {
    float* cell = &grid[L::kInteraction.At(c)];
    cell[0] = offset + u(rng) - 0.5f;
    cell[1] = u(rng);
    cell[2] = u(rng) - 0.5f;
    cell[3] = u(rng);
  }
  return grid;
}
std::vector<float> MakeGoal(float angle, float offset) {
  return {offset + 0.1f * angle, 0.45f, -0.2f, std::sin(angle), 0.0f, std::cos(angle)};
}

std::string WriteGoalDataset(const std::string& name) {
  const std::string path = TempPath(name);
  auto writer = GoalDatasetWriter::Create(path);
  EXPECT_TRUE(writer.ok()) << writer.status();
  GoalDatasetWriter& w = **writer;
  EXPECT_EQ(*w.AddObject("sofa-1", Split::kTrain), 0u);
  EXPECT_EQ(*w.AddObject("chair-9", Split::kTest), 1u);
  EXPECT_EQ(*w.AddObject("bed-2", Split::kTrain), 2u);
  // Interleaved objects, as a generator that rescales objects in turn writes.
  const uint32_t order[] = {0, 1, 2, 0, 2, 1, 0};
  for (int i = 0; i < 7; ++i) {
    const uint32_t o = order[i];
    const float offset = o == 1 ? 50.0f : 0.0f;
    EXPECT_TRUE(w.AddSample(o, Vec3(1.0f + 0.1f * i, 1.0f, 0.9f), MakeGrid(i, offset),
                            MakeGoal(0.3f * i, offset))
                    .ok());
  }
  auto summary = w.Finish();
  EXPECT_TRUE(summary.ok()) << summary.status();
  EXPECT_EQ(summary->samples, 7u);
  EXPECT_EQ(summary->train_samples, 5u);
  EXPECT_EQ(summary->test_samples, 2u);
  EXPECT_EQ(summary->objects, 3u);
  return path;
}

TEST(GoalDatasetTest, WriteReadRoundTrip) {
  auto reader = GoalDatasetReader::Open(WriteGoalDataset("round_trip.goal"));
  ASSERT_TRUE(reader.ok()) << reader.status();
  const GoalDatasetReader& r = **reader;
  ASSERT_EQ(r.objects().size(), 3u);
  EXPECT_EQ(r.objects()[1].id, "chair-9");
  EXPECT_EQ(r.objects()[1].split, Split::kTest);
  EXPECT_EQ(r.objects()[0].sample_count, 3u);
  EXPECT_EQ(r.SampleCount(Split::kTrain), 5u);
  GoalSample sample;
  ASSERT_TRUE(r.ReadSample(4, &sample).ok());
  EXPECT_EQ(sample.object, 2u);
  EXPECT_EQ(sample.scale, Vec3(1.0f + 0.1f * 4, 1.0f, 0.9f));
  const std::vector<float> grid = MakeGrid(4, 0.0f);
  const std::vector<float> goal = MakeGoal(0.3f * 4, 0.0f);
  EXPECT_TRUE(std::equal(grid.begin(), grid.end(), sample.grid.begin()));
  EXPECT_TRUE(std::equal(goal.begin(), goal.end(), sample.goal.begin()));
  EXPECT_EQ(r.ReadSample(7, &sample).code(), absl::StatusCode::kOutOfRange);

  auto test = r.Load(Split::kTest);
  ASSERT_TRUE(test.ok()) << test.status();
  EXPECT_EQ(test->samples, 2u);
  EXPECT_EQ(test->object, (std::vector<uint32_t>{1, 1}));
  EXPECT_EQ(test->grid.size(), 2u * L::kInteractionSize);
  EXPECT_EQ(test->goal[6], MakeGoal(0.3f * 5, 50.0f)[0]);
  auto all = r.Load(std::nullopt);
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->object, (std::vector<uint32_t>{0, 1, 2, 0, 2, 1, 0}));
  EXPECT_EQ(all->scale[3 * 6], 1.0f + 0.1f * 6);
}

TEST(GoalDatasetTest, StatisticsCoverTrainingObjectsOnly) {
  auto reader = GoalDatasetReader::Open(WriteGoalDataset("stats.goal"));
  ASSERT_TRUE(reader.ok()) << reader.status();
  const GoalStats& stats = (*reader)->stats();
  EXPECT_EQ(stats.sample_count, 5u);
  const int train[] = {0, 2, 3, 4, 6};
  double sum = 0;
  for (int i : train) sum += MakeGoal(0.3f * i, 0.0f)[0];
  EXPECT_NEAR(stats.goal.mean[0], sum / 5, 1e-6);
  double sq = 0;
  for (int i : train) sq += std::pow(MakeGoal(0.3f * i, 0.0f)[0] - sum / 5, 2);
  EXPECT_NEAR(stats.goal.stddev[0], std::sqrt(sq / 5), 1e-6);
  EXPECT_EQ(stats.goal.stddev[1], 1.0f);  // constant height
  EXPECT_EQ(stats.goal.mean[1], 0.45f);
  double grid_sum = 0;
  for (int i : train) grid_sum += MakeGrid(i, 0.0f)[L::kInteraction.At(5)];
  EXPECT_NEAR(stats.grid.mean[L::kInteraction.At(5)], grid_sum / 5, 1e-6);
}

TEST(GoalDatasetTest, WriterRefusesBadSamples) {
  auto writer = GoalDatasetWriter::Create(TempPath("bad.goal"));
  ASSERT_TRUE(writer.ok());
  GoalDatasetWriter& w = **writer;
  const std::vector<float> grid = MakeGrid(1, 0.0f);
  const std::vector<float> goal = MakeGoal(0.5f, 0.0f);
  EXPECT_EQ(w.AddSample(0, Vec3::Ones(), grid, goal).code(), absl::StatusCode::kInvalidArgument);
  ASSERT_TRUE(w.AddObject("a", Split::kTrain).ok());
  EXPECT_EQ(w.AddObject("a", Split::kTest).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(w.AddObject("", Split::kTest).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(w.AddSample(0, Vec3(1, 0, 1), grid, goal).code(), absl::StatusCode::kInvalidArgument);
  std::vector<float> long_forward = goal;
  long_forward[3] *= 2;
  const absl::Status unit = w.AddSample(0, Vec3::Ones(), grid, long_forward);
  EXPECT_EQ(unit.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(Message(unit), HasSubstr("goal forward: must be unit"));
  std::vector<float> bad_grid = grid;
  bad_grid[L::kInteraction.At(0, L::kCellOccupancy)] = -0.1f;
  EXPECT_EQ(w.AddSample(0, Vec3::Ones(), bad_grid, goal).code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(w.AddSample(0, Vec3::Ones(), absl::MakeSpan(grid).subspan(4), goal).code(),
            absl::StatusCode::kInvalidArgument);
  ASSERT_TRUE(w.AddSample(0, Vec3::Ones(), grid, goal).ok());
  auto summary = w.Finish();
  ASSERT_TRUE(summary.ok());
  EXPECT_EQ(summary->samples, 1u);
}

TEST(GoalDatasetTest, TruncatedAndCorruptedFilesAreErrors) {
  const std::string bytes = ReadAll(WriteGoalDataset("corrupt.goal"));
  for (size_t cut = 0; cut < bytes.size(); cut += 509) {
    EXPECT_EQ(GoalDatasetReader::FromBytes(bytes.substr(0, cut)).status().code(),
              absl::StatusCode::kDataLoss)
        << "cut at " << cut;
  }
  EXPECT_EQ(GoalDatasetReader::FromBytes(bytes + std::string(4, '\0')).status().code(),
            absl::StatusCode::kDataLoss);
  const size_t records_end = 64 + 7 * 8236;
  std::vector<size_t> offsets;
  for (size_t i = 0; i < 64; ++i) offsets.push_back(i);
  for (size_t i = 64; i < records_end; i += 173) offsets.push_back(i);
  for (size_t i = records_end; i < bytes.size(); i += (i < records_end + 120 ? 1 : 89)) {
    offsets.push_back(i);
  }
  for (size_t at : offsets) {
    std::string bad = bytes;
    bad[at] = static_cast<char>(bad[at] ^ 0x10);
    auto reader = GoalDatasetReader::FromBytes(bad);
    if (!reader.ok()) continue;
    EXPECT_FALSE((*reader)->Load(std::nullopt).ok()) << "byte " << at;
  }
  // A MotionNet file is not a GoalNet file.
  const std::string motion = ReadAll(WriteMotionDataset("not_goal.motion"));
  EXPECT_THAT(Message(GoalDatasetReader::FromBytes(motion).status()),
              HasSubstr("not a GoalNet dataset"));
}

TEST(GoalDatasetTest, HugeCountsAreRefused) {
  std::string bytes = ReadAll(WriteGoalDataset("huge.goal"));
  PutLe(&bytes, 40, uint64_t{1} << 30, 8);
  ResealHeader(&bytes);
  EXPECT_EQ(GoalDatasetReader::FromBytes(bytes).status().code(),
            absl::StatusCode::kResourceExhausted);
  DatasetLimits limits;
  limits.max_objects = 2;
  EXPECT_EQ(GoalDatasetReader::Open(WriteGoalDataset("limit.goal"), limits).status().code(),
            absl::StatusCode::kResourceExhausted);
}

}  // namespace
}  // namespace samp::model
