// The two training datasets of method.md and their files (docs/datasets.md):
// - the MotionNet dataset: per frame X (647), Y (647) and I (2048) float32,
//   grouped into sequences (one clip each) that carry the clip's id, the id
//   of the object it interacts with and the train/test split. I is stored
//   as what it is made of (version 2): the frame's root and the index of
//   an interaction grid in world coordinates, kept once per object
//   placement in a grid table; readers rebuild it bit for bit
//   (ExpressGrid), so a frame takes 5,240 bytes instead of 13,380;
// - the GoalNet dataset: per sample an object's interaction grid (2048,
//   relative to the object centre) and a goal (position 3, forward 3, in the
//   same frame), grouped by object, each object in one split.
// Each file also holds the per-feature normalisation statistics (mean and
// standard deviation over the TRAINING part only; a deviation below
// kMinStddev is replaced by 1) and the feature layout identity
// (core/model/feature_layout.h), which the reader checks.
//
// Writers stream: frames go to disk as they are added (only the current
// record and the running statistics are in memory); Finish() appends the
// tables and statistics, writes the header and renames "<path>.partial" to
// `path`, so an interrupted run never leaves a file that looks complete.
// Readers check every size against the limits and the bytes present before
// allocating, verify a CRC-32 per record, table and header, and return
// DataLoss / InvalidArgument / FailedPrecondition for truncated, corrupt or
// foreign files; they never crash on bad input.
//
// Thread safety: a writer belongs to one thread. Readers are immutable after
// Open; their const methods (ReadFrame, Load, ...) may run concurrently (the
// file is read with pread).
#ifndef SAMP_CORE_MODEL_DATASET_H_
#define SAMP_CORE_MODEL_DATASET_H_

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/geometry/geometry.h"
#include "core/model/feature_layout.h"

namespace samp::model {

namespace internal {
class ByteSource;  // where a reader's bytes come from (a file or memory)
}  // namespace internal

enum class Split : uint8_t { kTrain = 0, kTest = 1 };
std::string_view SplitName(Split split);  // "train" / "test"

// A deviation below this (constant up to float noise, e.g. the pelvis's x
// relative to its own root) is replaced by 1 so normalising never divides by
// ~0 and amplifies rounding noise.
inline constexpr float kMinStddev = 1e-4f;

// Per-feature statistics of one block of features.
struct FeatureStats {
  std::vector<float> mean;    // per feature
  std::vector<float> stddev;  // per feature, > 0 (population deviation)
};

// Hard caps of the formats and the defaults of the size limits.
inline constexpr size_t kMaxDatasetIdBytes = 256;

struct DatasetLimits {
  // [Limit: <= 2^26] MotionNet frames per file (5,240 bytes each; the
  // default is about 10 GB).
  uint64_t max_frames = 2'000'000;
  uint32_t max_sequences = 1'000'000;  // [Limit: <= 2^24]
  // [Limit: <= 2^24] MotionNet interaction grids per file (8,192 bytes
  // each; the default is about 1.6 GB).
  uint32_t max_grids = 200'000;
  // [Limit: <= 2^26] GoalNet samples per file (8,236 bytes each; the
  // default is about 16 GB).
  uint64_t max_goal_samples = 2'000'000;
  uint32_t max_objects = 100'000;  // [Limit: <= 2^24]
};
// Errors: InvalidArgument naming the field beyond its cap or zero.
absl::Status ValidateDatasetLimits(const DatasetLimits& limits);

// ===========================================================================
// MotionNet dataset

struct MotionSequence {
  std::string id;         // [Limit: 1 .. 256 bytes] unique in the file (the clip's sequence_id)
  std::string object_id;  // [Limit: 0 .. 256 bytes] empty when no object is involved
  Split split = Split::kTrain;
  uint64_t first_frame = 0;  // index of its first frame in the file
  uint64_t frame_count = 0;  // its frames are first_frame .. first_frame + frame_count - 1
};

// Statistics of the training frames.
struct MotionStats {
  uint64_t frame_count = 0;  // training frames they were computed over
  FeatureStats x;            // 647
  FeatureStats y;            // 647
  FeatureStats interaction;  // 2048
};

// An interaction grid in world coordinates, laid out as I
// (FeatureLayout::kInteraction): per cell its centre's world x, y, z and
// its occupancy in [0, 1]. A frame's I is this grid expressed in the
// frame's root (scene::InteractionGrid::Query).
inline constexpr uint32_t kNoGrid = 0xffffffffu;  // a frame with no target: I is all zeros

// `world_grid` expressed in `frame` (frame-local -> world): each centre
// mapped by frame^-1, occupancy copied; the arithmetic of
// scene::InteractionGrid::Query, so the result is the same bits. Sizes
// 2048 (the process aborts otherwise, as Query does).
void ExpressGrid(absl::Span<const float> world_grid, const geometry::Rigid& frame,
                 absl::Span<float> out);

// One frame as stored.
struct MotionFrame {
  uint32_t sequence = 0;           // index into the sequence table
  uint32_t frame_in_sequence = 0;  // 0-based position within its sequence
  std::array<float, FeatureLayout::kMotionSize> x;
  std::array<float, FeatureLayout::kMotionSize> y;
  std::array<float, FeatureLayout::kInteractionSize> interaction;
};

struct MotionDatasetSummary {
  uint64_t frames = 0;
  uint64_t train_frames = 0;
  uint64_t test_frames = 0;
  uint32_t sequences = 0;
  uint64_t file_bytes = 0;
};

class MotionDatasetWriter {
 public:
  // Creates "<path>.partial" (truncating it). Errors: those of
  // ValidateDatasetLimits; Internal naming the path when it cannot be opened.
  static absl::StatusOr<std::unique_ptr<MotionDatasetWriter>> Create(
      const std::string& path, const DatasetLimits& limits = {});
  // Removes the partial file unless Finish succeeded.
  ~MotionDatasetWriter();
  MotionDatasetWriter(const MotionDatasetWriter&) = delete;
  MotionDatasetWriter& operator=(const MotionDatasetWriter&) = delete;

  // Starts a sequence; the frames added next belong to it. Returns its index.
  // Errors: InvalidArgument for an id out of range or already used, an object
  // id out of range, or an object already used in the other split (the split
  // is by object, so no test object reaches training); ResourceExhausted
  // beyond max_sequences; FailedPrecondition after Finish or a failed write.
  absl::StatusOr<uint32_t> BeginSequence(std::string_view id, std::string_view object_id,
                                         Split split);
  // Registers an interaction grid in world coordinates (2048 floats, see
  // kNoGrid's comment) for the frames that follow; returns its index.
  // Grids are kept in memory until Finish. Errors: InvalidArgument for a
  // wrong size, a value that is not finite or an occupancy outside [0, 1];
  // ResourceExhausted beyond max_grids; FailedPrecondition after Finish or
  // a failed write.
  absl::StatusOr<uint32_t> AddGrid(absl::Span<const float> world_grid);
  // Appends one frame to the current sequence and, for a training sequence,
  // to the statistics: X and Y (647 each), and I as grid `grid` (an index
  // AddGrid returned, or kNoGrid) expressed in `frame`, the frame's root.
  // Errors: FailedPrecondition before the first BeginSequence / after
  // Finish or a failed write; InvalidArgument for a wrong size, a value
  // that is not finite (naming it, e.g. "frame 12: y[5]
  // (pose[pelvis].forward.z): not finite"), a grid index not registered
  // or a frame that is not finite and rigid; ResourceExhausted beyond
  // max_frames; Internal for I/O errors (the writer is then failed).
  absl::Status AddFrame(absl::Span<const float> x, absl::Span<const float> y, uint32_t grid,
                        const geometry::Rigid& frame);
  // The same with I given whole (2048 floats, the occupancies in [0, 1]):
  // all zeros is kNoGrid; anything else is registered as a grid (the
  // previous one again when the bytes are the same) with an identity
  // frame, which expresses it unchanged. For small files and tests: a grid
  // per distinct I costs 8 KB.
  absl::Status AddFrame(absl::Span<const float> x, absl::Span<const float> y,
                        absl::Span<const float> interaction);
  // Writes the sequence table, the statistics and the header, closes and
  // renames the file. Errors: Internal for I/O; FailedPrecondition when
  // called twice or after a failed write.
  absl::StatusOr<MotionDatasetSummary> Finish();

 private:
  struct State;
  explicit MotionDatasetWriter(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

class MotionDatasetReader {
 public:
  // Opens and validates header, sequence table and statistics (frames are
  // checked when read). Errors: NotFound / Internal for I/O; DataLoss for
  // truncation, trailing bytes or a checksum mismatch; InvalidArgument for a
  // bad magic, version, size or table entry; FailedPrecondition for another
  // feature layout; ResourceExhausted for counts beyond `limits`.
  static absl::StatusOr<std::unique_ptr<const MotionDatasetReader>> Open(
      const std::string& path, const DatasetLimits& limits = {});
  // The same over bytes in memory (tests, fuzzing, small files).
  static absl::StatusOr<std::unique_ptr<const MotionDatasetReader>> FromBytes(
      std::string bytes, const DatasetLimits& limits = {});
  ~MotionDatasetReader();

  uint64_t frame_count() const { return frame_count_; }
  const std::vector<MotionSequence>& sequences() const { return sequences_; }
  const MotionStats& stats() const { return stats_; }
  // Frames in sequences of `split`.
  uint64_t FrameCount(Split split) const;

  // Reads frame `index` (in [0, frame_count())) into `out`, its I rebuilt
  // from its grid and root. Errors: OutOfRange for the index; DataLoss when
  // its checksum fails; InvalidArgument when its sequence fields disagree
  // with the table, a value is not finite, its grid is not in the table or
  // its root is not rigid. Thread-safe.
  absl::Status ReadFrame(uint64_t index, MotionFrame* out) const;

  // All frames of `split` (or of both when nullopt), in file order, as
  // row-major arrays: x and y are frames x 647; I as stored (per frame its
  // grid and root, the grid table once), rebuilt by Interaction.
  struct Arrays {
    uint64_t frames = 0;
    std::vector<float> x;
    std::vector<float> y;
    std::vector<uint32_t> grid;               // per frame, an index into grids or kNoGrid
    std::vector<geometry::Rigid> frame;       // per frame, its root
    std::vector<float> grids;                 // the file's grid table, grids x 2048
    std::vector<uint32_t> sequence;           // per frame
    std::vector<uint32_t> frame_in_sequence;  // per frame
    // Row `row`'s I (2048 floats), as ReadFrame gives it. Precondition:
    // row < frames, out.size() == 2048.
    void Interaction(uint64_t row, absl::Span<float> out) const;
  };
  // Errors: those of ReadFrame. Allocates exactly the frames' size (5.2 KB
  // a frame, and the grid table).
  absl::StatusOr<Arrays> Load(std::optional<Split> split) const;
  uint32_t grid_count() const {
    return static_cast<uint32_t>(grids_.size() / FeatureLayout::kInteractionSize);
  }

 private:
  MotionDatasetReader() = default;
  static absl::StatusOr<std::unique_ptr<const MotionDatasetReader>> OpenSource(
      std::unique_ptr<internal::ByteSource> source, const DatasetLimits& limits);
  // Frame `index`'s X and Y into x and y (647 each), the rest into `out`,
  // checked (ReadFrame's errors).
  struct FrameFields;
  absl::Status ReadRecordFields(uint64_t index, float* x, float* y, FrameFields* out) const;

  std::unique_ptr<internal::ByteSource> source_;
  uint64_t frame_count_ = 0;
  std::vector<MotionSequence> sequences_;
  MotionStats stats_;
  std::vector<float> grids_;  // the grid table, grids x 2048
};

// ===========================================================================
// GoalNet dataset

struct GoalObject {
  std::string id;  // [Limit: 1 .. 256 bytes] unique in the file (the furniture id)
  Split split = Split::kTrain;
  uint64_t sample_count = 0;  // samples that name this object
};

struct GoalStats {
  uint64_t sample_count = 0;  // training samples they were computed over
  FeatureStats grid;          // 2048
  FeatureStats goal;          // 6
};

struct GoalSample {
  uint32_t object = 0;  // index into the object table
  // Scale factors along the object's x, y, z applied before the grid was
  // built (the paper's augmentation); all > 0, 1 for the catalogue size.
  geometry::Vec3 scale = geometry::Vec3::Ones();
  // The object's grid: cell centres (m) relative to the object centre and
  // occupancy (FeatureLayout::kInteraction).
  std::array<float, FeatureLayout::kInteractionSize> grid;
  // Goal position (m) and unit forward relative to the object centre
  // (FeatureLayout::kGoalNetGoal, EncodeGoalNetGoal).
  std::array<float, FeatureLayout::kGoalNetGoalSize> goal;
};

struct GoalDatasetSummary {
  uint64_t samples = 0;
  uint64_t train_samples = 0;
  uint64_t test_samples = 0;
  uint32_t objects = 0;
  uint64_t file_bytes = 0;
};

class GoalDatasetWriter {
 public:
  // As MotionDatasetWriter::Create.
  static absl::StatusOr<std::unique_ptr<GoalDatasetWriter>> Create(
      const std::string& path, const DatasetLimits& limits = {});
  ~GoalDatasetWriter();
  GoalDatasetWriter(const GoalDatasetWriter&) = delete;
  GoalDatasetWriter& operator=(const GoalDatasetWriter&) = delete;

  // Registers an object; returns its index. Errors: InvalidArgument for an id
  // out of range or already registered; ResourceExhausted beyond
  // max_objects; FailedPrecondition after Finish or a failed write.
  absl::StatusOr<uint32_t> AddObject(std::string_view id, Split split);
  // Appends one sample of object `object` (a registered index). Errors:
  // InvalidArgument for an unknown object, wrong sizes, values that are not
  // finite, an occupancy outside [0, 1], a goal forward that is not unit
  // (within 1e-3) or a scale that is not positive; ResourceExhausted beyond
  // max_goal_samples; FailedPrecondition / Internal as AddFrame.
  absl::Status AddSample(uint32_t object, const geometry::Vec3& scale, absl::Span<const float> grid,
                         absl::Span<const float> goal);
  absl::StatusOr<GoalDatasetSummary> Finish();

 private:
  struct State;
  explicit GoalDatasetWriter(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

class GoalDatasetReader {
 public:
  // Errors as MotionDatasetReader::Open.
  static absl::StatusOr<std::unique_ptr<const GoalDatasetReader>> Open(
      const std::string& path, const DatasetLimits& limits = {});
  static absl::StatusOr<std::unique_ptr<const GoalDatasetReader>> FromBytes(
      std::string bytes, const DatasetLimits& limits = {});
  ~GoalDatasetReader();

  uint64_t sample_count() const { return sample_count_; }
  const std::vector<GoalObject>& objects() const { return objects_; }
  const GoalStats& stats() const { return stats_; }
  uint64_t SampleCount(Split split) const;

  // Errors as MotionDatasetReader::ReadFrame (InvalidArgument also for an
  // object index the table does not have). Thread-safe.
  absl::Status ReadSample(uint64_t index, GoalSample* out) const;

  struct Arrays {
    uint64_t samples = 0;
    std::vector<float> grid;       // samples x 2048
    std::vector<float> goal;       // samples x 6
    std::vector<float> scale;      // samples x 3
    std::vector<uint32_t> object;  // per sample
  };
  absl::StatusOr<Arrays> Load(std::optional<Split> split) const;

 private:
  GoalDatasetReader() = default;
  static absl::StatusOr<std::unique_ptr<const GoalDatasetReader>> OpenSource(
      std::unique_ptr<internal::ByteSource> source, const DatasetLimits& limits);

  std::unique_ptr<internal::ByteSource> source_;
  uint64_t sample_count_ = 0;
  std::vector<GoalObject> objects_;
  GoalStats stats_;
};

}  // namespace samp::model

#endif  // SAMP_CORE_MODEL_DATASET_H_
