#include "core/nn/safetensors.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "absl/strings/str_cat.h"
#include "core/base/seeded_random.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::nn {
namespace {

using ::samp::base::SeededRandom;
using ::testing::AllOf;
using ::testing::HasSubstr;

// A raw file: the 8-byte little-endian length, `header` verbatim, `data`.
std::string RawFile(const std::string& header, const std::string& data = "") {
  std::string bytes;
  const uint64_t length = header.size();
  for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<char>((length >> (8 * i)) & 0xFF));
  return bytes + header + data;
}

std::string FloatBytes(std::initializer_list<float> values) {
  std::string bytes;
  for (float value : values) {
    char raw[4];
    std::memcpy(raw, &value, 4);
    bytes.append(raw, 4);
  }
  return bytes;
}

uint32_t Bits(float value) {
  uint32_t bits;
  std::memcpy(&bits, &value, 4);
  return bits;
}

void ExpectBitExact(const TensorFile& actual, const TensorFile& expected) {
  EXPECT_EQ(actual.metadata, expected.metadata);
  ASSERT_EQ(actual.tensors.size(), expected.tensors.size());
  for (const auto& [name, tensor] : expected.tensors) {
    auto it = actual.tensors.find(name);
    ASSERT_NE(it, actual.tensors.end()) << name;
    EXPECT_EQ(it->second.shape, tensor.shape) << name;
    ASSERT_EQ(it->second.values.size(), tensor.values.size()) << name;
    for (size_t i = 0; i < tensor.values.size(); ++i) {
      EXPECT_EQ(Bits(it->second.values[i]), Bits(tensor.values[i])) << name << "[" << i << "]";
    }
  }
}

TensorFile SampleFile() {
  TensorFile file;
  file.metadata["format"] = "motionnet";
  file.metadata["note"] = "caf\xC3\xA9 \"quoted\"\n";
  file.tensors["a.scalar"] = {{}, {3.5f}};
  file.tensors["b.vector"] = {{3}, {-0.0f, std::numeric_limits<float>::denorm_min(), 1e-30f}};
  file.tensors["c.matrix"] = {{2, 3},
                              {std::numeric_limits<float>::max(),
                               std::numeric_limits<float>::lowest(), 1.0f, 2.0f, 3.0f, 4.0f}};
  file.tensors["d.rank3"] = {{2, 1, 2}, {0.1f, 0.2f, 0.3f, 0.4f}};
  file.tensors["e.empty"] = {{0, 4}, {}};
  file.tensors["f.empty1"] = {{0}, {}};
  return file;
}

absl::Status DecodeError(const std::string& bytes, const TensorFileLimits& limits = {}) {
  absl::StatusOr<TensorFile> file = DecodeSafetensors(bytes, limits);
  EXPECT_FALSE(file.ok()) << "decoded a bad file";
  return file.ok() ? absl::OkStatus() : file.status();
}

// One valid F32 entry as header JSON text.
std::string Entry(const std::string& name, const std::string& shape, int begin, int end,
                  const std::string& dtype = "F32") {
  return absl::StrCat("\"", name, "\":{\"dtype\":\"", dtype, "\",\"shape\":", shape,
                      ",\"data_offsets\":[", begin, ",", end, "]}");
}

TEST(SafetensorsTest, RoundTripIsBitExactForRanksZeroToThreeAndEmptyTensors) {
  const TensorFile file = SampleFile();
  absl::StatusOr<std::string> bytes = EncodeSafetensors(file);
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  absl::StatusOr<TensorFile> decoded = DecodeSafetensors(*bytes);
  ASSERT_TRUE(decoded.ok()) << decoded.status();
  ExpectBitExact(*decoded, file);
}

TEST(SafetensorsTest, EncodingPadsTheHeaderAndStoresTensorsInNameOrder) {
  const TensorFile file = SampleFile();
  absl::StatusOr<std::string> bytes = EncodeSafetensors(file);
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  uint64_t header_bytes = 0;
  for (int i = 0; i < 8; ++i) {
    header_bytes |= static_cast<uint64_t>(static_cast<unsigned char>((*bytes)[i])) << (8 * i);
  }
  EXPECT_EQ(header_bytes % 8, 0u);
  EXPECT_EQ((*bytes)[8], '{');
  std::string expected_data;
  for (const auto& [name, tensor] : file.tensors) {
    for (float value : tensor.values) expected_data += FloatBytes({value});
  }
  EXPECT_EQ(bytes->substr(8 + header_bytes), expected_data);
  // Deterministic: the same file encodes to the same bytes.
  EXPECT_EQ(*EncodeSafetensors(file), *bytes);
}

TEST(SafetensorsTest, EmptyFileRoundTrips) {
  absl::StatusOr<std::string> bytes = EncodeSafetensors(TensorFile{});
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  absl::StatusOr<TensorFile> decoded = DecodeSafetensors(*bytes);
  ASSERT_TRUE(decoded.ok()) << decoded.status();
  EXPECT_TRUE(decoded->tensors.empty());
  EXPECT_TRUE(decoded->metadata.empty());
}

TEST(SafetensorsTest, DecodesAHandWrittenFileWithoutMetadata) {
  const std::string bytes =
      RawFile(absl::StrCat("{", Entry("w", "[2]", 0, 8), "}  "), FloatBytes({1.5f, -2.0f}));
  absl::StatusOr<TensorFile> file = DecodeSafetensors(bytes);
  ASSERT_TRUE(file.ok()) << file.status();
  ASSERT_EQ(file->tensors.count("w"), 1u);
  EXPECT_EQ(file->tensors.at("w").shape, std::vector<int64_t>{2});
  EXPECT_EQ(file->tensors.at("w").values, (std::vector<float>{1.5f, -2.0f}));
}

TEST(SafetensorsTest, WriteThenReadRoundTripsAndLeavesNoTemporary) {
  const std::string path = testing::TempDir() + "/nn_safetensors_roundtrip.safetensors";
  const TensorFile file = SampleFile();
  ASSERT_TRUE(WriteSafetensors(path, file).ok());
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  absl::StatusOr<TensorFile> read = ReadSafetensors(path);
  ASSERT_TRUE(read.ok()) << read.status();
  ExpectBitExact(*read, file);
  // Overwriting replaces the file.
  TensorFile smaller;
  smaller.tensors["only"] = {{1}, {7.0f}};
  ASSERT_TRUE(WriteSafetensors(path, smaller).ok());
  read = ReadSafetensors(path);
  ASSERT_TRUE(read.ok()) << read.status();
  ExpectBitExact(*read, smaller);
  std::filesystem::remove(path);
}

TEST(SafetensorsTest, ReadingAMissingFileIsNotFound) {
  absl::StatusOr<TensorFile> read = ReadSafetensors(testing::TempDir() + "/nn_no_such_file");
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(read.status().message(), HasSubstr("nn_no_such_file"));
}

TEST(SafetensorsTest, ReadingChecksTheFileSizeLimitAndNamesThePath) {
  const std::string path = testing::TempDir() + "/nn_safetensors_big.safetensors";
  ASSERT_TRUE(WriteSafetensors(path, SampleFile()).ok());
  TensorFileLimits limits;
  limits.max_file_bytes = 64;
  absl::StatusOr<TensorFile> read = ReadSafetensors(path, limits);
  ASSERT_FALSE(read.ok());
  EXPECT_THAT(read.status().message(),
              AllOf(HasSubstr("nn_safetensors_big"), HasSubstr("above the limit of 64")));
  // A decoding error is prefixed with the path too.
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << RawFile("[]");
  }
  read = ReadSafetensors(path);
  ASSERT_FALSE(read.ok());
  EXPECT_THAT(read.status().message(),
              AllOf(HasSubstr("nn_safetensors_big"), HasSubstr("not a JSON object")));
  std::filesystem::remove(path);
}

TEST(SafetensorsTest, WritingIntoAMissingDirectoryFails) {
  const absl::Status status =
      WriteSafetensors(testing::TempDir() + "/nn_no_such_dir/x.safetensors", SampleFile());
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(status.message(), HasSubstr("nn_no_such_dir"));
}

TEST(SafetensorsEncodeTest, RejectsValuesThatDoNotMatchTheShape) {
  TensorFile file;
  file.tensors["w"] = {{2, 2}, {1, 2, 3}};
  absl::StatusOr<std::string> bytes = EncodeSafetensors(file);
  ASSERT_FALSE(bytes.ok());
  EXPECT_THAT(bytes.status().message(),
              HasSubstr("tensor \"w\": 3 values but shape [2, 2] needs 4"));
}

TEST(SafetensorsEncodeTest, RejectsNonFiniteValuesAndNegativeDimensions) {
  TensorFile file;
  file.tensors["w"] = {{2}, {1.0f, std::nanf("")}};
  absl::StatusOr<std::string> bytes = EncodeSafetensors(file);
  ASSERT_FALSE(bytes.ok());
  EXPECT_THAT(bytes.status().message(),
              HasSubstr("tensor \"w\": value 1 (flat index, C order) is NaN"));

  file.tensors["w"] = {{-1}, {}};
  bytes = EncodeSafetensors(file);
  ASSERT_FALSE(bytes.ok());
  EXPECT_THAT(bytes.status().message(), HasSubstr("shape[0] is -1"));
}

TEST(SafetensorsEncodeTest, RejectsReservedEmptyAndIllFormedNames) {
  for (const std::string& name : {std::string("__metadata__"), std::string(""),
                                  std::string("bad\xFF"), std::string("\xED\xA0\x80")}) {
    TensorFile file;
    file.tensors[name] = {{1}, {1.0f}};
    EXPECT_FALSE(EncodeSafetensors(file).ok()) << name;
  }
  TensorFile file;
  file.metadata["k"] = "\xC0\xAF";  // an overlong '/'
  absl::StatusOr<std::string> bytes = EncodeSafetensors(file);
  ASSERT_FALSE(bytes.ok());
  EXPECT_THAT(bytes.status().message(), HasSubstr("metadata \"k\" is not valid UTF-8"));
}

TEST(SafetensorsDecodeTest, TruncatedFilesAreErrors) {
  absl::StatusOr<std::string> bytes = EncodeSafetensors(SampleFile());
  ASSERT_TRUE(bytes.ok());
  uint64_t header_bytes = 0;
  for (int i = 0; i < 8; ++i) {
    header_bytes |= static_cast<uint64_t>(static_cast<unsigned char>((*bytes)[i])) << (8 * i);
  }
  // Inside the length field.
  for (size_t cut : {size_t{0}, size_t{3}, size_t{7}}) {
    EXPECT_THAT(DecodeError(bytes->substr(0, cut)).message(),
                HasSubstr("shorter than the 8-byte header length"))
        << cut;
  }
  // Inside the header.
  for (size_t cut : {size_t{8}, size_t{9}, static_cast<size_t>(8 + header_bytes / 2),
                     static_cast<size_t>(8 + header_bytes - 1)}) {
    EXPECT_THAT(DecodeError(bytes->substr(0, cut)).message(), HasSubstr("truncated file")) << cut;
  }
  // Inside (or at the start of) the data: the last tensor no longer fits.
  for (size_t cut : {static_cast<size_t>(8 + header_bytes),
                     static_cast<size_t>(8 + header_bytes + 5), bytes->size() - 1}) {
    EXPECT_THAT(DecodeError(bytes->substr(0, cut)).message(),
                AllOf(HasSubstr("tensor \""), HasSubstr("end beyond the")))
        << cut;
  }
}

TEST(SafetensorsDecodeTest, OversizeHeaderLengthIsAnError) {
  std::string bytes = RawFile("{}");
  bytes[5] = 1;  // length 2^40 + 2
  EXPECT_THAT(DecodeError(bytes).message(), HasSubstr("above the limit of 1048576 bytes"));
  TensorFileLimits limits;
  limits.max_header_bytes = 1;
  EXPECT_THAT(DecodeError(RawFile("{}"), limits).message(),
              HasSubstr("header length 2 is above the limit of 1 bytes"));
}

TEST(SafetensorsDecodeTest, HeaderLengthBeyondTheFileIsAnError) {
  std::string bytes = RawFile("{}");
  bytes[0] = 100;
  EXPECT_THAT(DecodeError(bytes).message(),
              HasSubstr("header length 100 is beyond the 2 bytes after the length field"));
}

TEST(SafetensorsDecodeTest, FileAboveTheSizeLimitIsAnError) {
  TensorFileLimits limits;
  limits.max_file_bytes = 9;
  EXPECT_THAT(DecodeError(RawFile("{}  "), limits).message(),
              HasSubstr("12 bytes, above the limit of 9"));
}

TEST(SafetensorsDecodeTest, HeaderThatIsNotJsonIsAnError) {
  EXPECT_THAT(DecodeError(RawFile("{\"w\": ")).message(), HasSubstr("not valid JSON"));
  EXPECT_THAT(DecodeError(RawFile("")).message(), HasSubstr("not valid JSON"));
  EXPECT_THAT(DecodeError(RawFile("{} trailing")).message(), HasSubstr("not valid JSON"));
  EXPECT_THAT(DecodeError(RawFile("{\"\xFF\": 1}")).message(), HasSubstr("not valid JSON"));
}

TEST(SafetensorsDecodeTest, HeaderThatIsNotAnObjectIsAnError) {
  EXPECT_THAT(DecodeError(RawFile("[1, 2]")).message(), HasSubstr("an array, not a JSON object"));
  EXPECT_THAT(DecodeError(RawFile("12")).message(), HasSubstr("an integer, not a JSON object"));
}

TEST(SafetensorsDecodeTest, WrongDtypeNamesTheTensorAndDtype) {
  const std::string bytes =
      RawFile(absl::StrCat("{", Entry("w", "[2]", 0, 4, "F16"), "}"), std::string(4, '\0'));
  EXPECT_THAT(DecodeError(bytes).message(),
              HasSubstr("tensor \"w\": dtype \"F16\" is not supported (only F32)"));
}

TEST(SafetensorsDecodeTest, ShapeOffsetMismatchNamesTheTensor) {
  const std::string bytes =
      RawFile(absl::StrCat("{", Entry("decoder.gate.0.weight", "[2, 2]", 0, 12), "}"),
              FloatBytes({1, 2, 3}));
  EXPECT_THAT(DecodeError(bytes).message(),
              HasSubstr("tensor \"decoder.gate.0.weight\": data_offsets [0, 12] hold 3 floats "
                        "but shape [2, 2] needs 4"));
  const std::string odd =
      RawFile(absl::StrCat("{", Entry("w", "[1]", 0, 3), "}"), std::string(3, '\0'));
  EXPECT_THAT(DecodeError(odd).message(),
              HasSubstr("tensor \"w\": data_offsets [0, 3] hold 3 bytes but shape [1] needs 4"));
}

TEST(SafetensorsDecodeTest, OffsetsOutsideTheDataOrReversedAreErrors) {
  const std::string data = FloatBytes({1, 2});
  EXPECT_THAT(
      DecodeError(RawFile(absl::StrCat("{", Entry("w", "[3]", 0, 12), "}"), data)).message(),
      HasSubstr("tensor \"w\": data_offsets [0, 12] end beyond the 8-byte data section"));
  EXPECT_THAT(DecodeError(RawFile(absl::StrCat("{", Entry("w", "[0]", 8, 4), "}"), data)).message(),
              HasSubstr("tensor \"w\": data_offsets [8, 4] have begin after end"));
  EXPECT_THAT(
      DecodeError(RawFile("{\"w\":{\"dtype\":\"F32\",\"shape\":[1],\"data_offsets\":[0]}}", data))
          .message(),
      HasSubstr("tensor \"w\": data_offsets is not [begin, end]"));
}

TEST(SafetensorsDecodeTest, OverlappingOffsetsNameBothTensors) {
  const std::string bytes =
      RawFile(absl::StrCat("{", Entry("a", "[2]", 0, 8), ",", Entry("b", "[2]", 4, 12), "}"),
              FloatBytes({1, 2, 3}));
  EXPECT_THAT(DecodeError(bytes).message(),
              HasSubstr("tensors \"a\" [0, 8] and \"b\" [4, 12]: data_offsets overlap"));
  // Two entries sharing the same bytes overlap too.
  const std::string shared =
      RawFile(absl::StrCat("{", Entry("a", "[1]", 0, 4), ",", Entry("b", "[1]", 0, 4), "}"),
              FloatBytes({1}));
  EXPECT_THAT(DecodeError(shared).message(), HasSubstr("overlap"));
}

TEST(SafetensorsDecodeTest, HolesInTheDataSectionAreErrors) {
  const std::string between =
      RawFile(absl::StrCat("{", Entry("a", "[1]", 0, 4), ",", Entry("b", "[1]", 8, 12), "}"),
              FloatBytes({1, 2, 3}));
  EXPECT_THAT(DecodeError(between).message(),
              HasSubstr("tensors \"a\" [0, 4] and \"b\" [8, 12]: data_offsets leave 4 unused "
                        "bytes between them"));
  const std::string leading =
      RawFile(absl::StrCat("{", Entry("a", "[1]", 4, 8), "}"), FloatBytes({1, 2}));
  EXPECT_THAT(DecodeError(leading).message(),
              HasSubstr("tensor \"a\": data_offsets [4, 8] leave the first 4 bytes"));
  const std::string trailing =
      RawFile(absl::StrCat("{", Entry("a", "[1]", 0, 4), "}"), FloatBytes({1, 2}));
  EXPECT_THAT(DecodeError(trailing).message(),
              HasSubstr("the last 4 bytes of the 8-byte data section belong to no tensor"));
  EXPECT_THAT(DecodeError(RawFile("{}", "x")).message(), HasSubstr("belong to no tensor"));
}

TEST(SafetensorsDecodeTest, NanAndInfiniteValuesNameTheTensor) {
  const std::string header = absl::StrCat("{", Entry("w", "[3]", 0, 12), "}");
  EXPECT_THAT(DecodeError(RawFile(header, FloatBytes({1, std::nanf(""), 2}))).message(),
              HasSubstr("tensor \"w\": value 1 (flat index, C order) is NaN"));
  EXPECT_THAT(
      DecodeError(RawFile(header, FloatBytes({1, 2, -std::numeric_limits<float>::infinity()})))
          .message(),
      HasSubstr("tensor \"w\": value 2 (flat index, C order) is infinite"));
}

TEST(SafetensorsDecodeTest, MetadataMustBeAnObjectOfStrings) {
  EXPECT_THAT(DecodeError(RawFile("{\"__metadata__\": {\"epochs\": 100}}")).message(),
              HasSubstr("\"__metadata__\" entry \"epochs\" is an integer, not a string"));
  EXPECT_THAT(DecodeError(RawFile("{\"__metadata__\": [\"a\"]}")).message(),
              HasSubstr("\"__metadata__\" is an array, not an object of strings"));
  absl::StatusOr<TensorFile> ok = DecodeSafetensors(RawFile("{\"__metadata__\": {\"a\": \"b\"}}"));
  ASSERT_TRUE(ok.ok()) << ok.status();
  EXPECT_EQ(ok->metadata.at("a"), "b");
}

TEST(SafetensorsDecodeTest, TooManyTensorsIsAnError) {
  const std::string bytes =
      RawFile(absl::StrCat("{\"__metadata__\": {}, ", Entry("a", "[0]", 0, 0), ",",
                           Entry("b", "[0]", 0, 0), ",", Entry("c", "[0]", 0, 0), "}"));
  TensorFileLimits limits;
  limits.max_tensors = 2;
  EXPECT_THAT(DecodeError(bytes, limits).message(),
              HasSubstr("lists 3 tensors, above the limit of 2"));
  limits.max_tensors = 3;  // the metadata does not count
  EXPECT_TRUE(DecodeSafetensors(bytes, limits).ok());
}

TEST(SafetensorsDecodeTest, BadShapesNameTheTensorAndField) {
  TensorFileLimits limits;
  limits.max_rank = 2;
  EXPECT_THAT(
      DecodeError(RawFile(absl::StrCat("{", Entry("w", "[1, 1, 1]", 0, 4), "}"), FloatBytes({1})),
                  limits)
          .message(),
      HasSubstr("tensor \"w\": shape has rank 3, above the limit of 2"));
  EXPECT_THAT(DecodeError(RawFile(absl::StrCat("{", Entry("w", "[1, -1]", 0, 0), "}"))).message(),
              HasSubstr("tensor \"w\": shape[1] is -1, not a non-negative integer"));
  EXPECT_THAT(
      DecodeError(RawFile(absl::StrCat("{", Entry("w", "[1.0]", 0, 4), "}"), FloatBytes({1})))
          .message(),
      HasSubstr("tensor \"w\": shape[0] is a non-integer number"));
  EXPECT_THAT(
      DecodeError(RawFile(absl::StrCat("{", Entry("w", "3", 0, 12), "}"), FloatBytes({1, 2, 3})))
          .message(),
      HasSubstr("tensor \"w\": shape is an integer, not an array"));
  // A product that would overflow is refused, not wrapped around.
  EXPECT_THAT(DecodeError(RawFile(absl::StrCat(
                              "{", Entry("w", "[4294967296, 4294967296, 4294967296]", 0, 0), "}")))
                  .message(),
              HasSubstr("too many elements"));
}

TEST(SafetensorsDecodeTest, EntryFieldsAreCheckedByName) {
  EXPECT_THAT(DecodeError(RawFile("{\"w\": [1]}")).message(),
              HasSubstr("tensor \"w\": entry is an array, not an object"));
  EXPECT_THAT(DecodeError(RawFile("{\"w\": {\"dtype\": \"F32\", \"shape\": [0]}}")).message(),
              HasSubstr("tensor \"w\": missing field \"data_offsets\""));
  EXPECT_THAT(DecodeError(RawFile("{\"w\": {\"dtype\": \"F32\", \"shape\": [0], "
                                  "\"data_offsets\": [0, 0], \"scale\": 2}}"))
                  .message(),
              HasSubstr("tensor \"w\": unknown field \"scale\""));
  EXPECT_THAT(DecodeError(RawFile("{\"w\": {\"dtype\": 32, \"shape\": [0], "
                                  "\"data_offsets\": [0, 0]}}"))
                  .message(),
              HasSubstr("tensor \"w\": dtype is an integer, not a string"));
}

TEST(SafetensorsDecodeTest, RepeatedTensorNameIsAnError) {
  const std::string bytes =
      RawFile(absl::StrCat("{", Entry("w", "[1]", 0, 4), ",", Entry("w", "[1]", 4, 8), "}"),
              FloatBytes({1, 2}));
  EXPECT_THAT(DecodeError(bytes).message(), HasSubstr("repeats the key \"w\""));
}

// A libFuzzer-style robustness check that runs with the ordinary tests:
// corrupted variants of a valid file must decode to an error or to a file
// that satisfies every documented invariant, never crash or hang.
TEST(SafetensorsDecodeTest, RandomCorruptionsFailCleanlyOrDecodeConsistently) {
  absl::StatusOr<std::string> valid = EncodeSafetensors(SampleFile());
  ASSERT_TRUE(valid.ok());
  SeededRandom random(0x5afe);
  int decoded_count = 0;
  for (int variant = 0; variant < 2000; ++variant) {
    std::string bytes = *valid;
    const int mutation = random.UniformInt(0, 3);
    if (mutation == 0 || mutation == 3) {  // bit flips
      const int flips = random.UniformInt(1, 8);
      for (int i = 0; i < flips; ++i) {
        const int position = random.UniformInt(0, static_cast<int>(bytes.size()) - 1);
        bytes[position] = static_cast<char>(bytes[position] ^ (1 << random.UniformInt(0, 7)));
      }
    }
    if (mutation == 1 || mutation == 3) {  // truncation
      bytes.resize(random.UniformInt(0, static_cast<int>(bytes.size())));
    }
    if (mutation == 2) {  // a structural JSON character dropped into the header
      static constexpr char kChars[] = "{}[],:\"0123456789-.e ";
      const int position = random.UniformInt(8, static_cast<int>(bytes.size()) - 1);
      bytes[position] = kChars[random.UniformInt(0, sizeof(kChars) - 2)];
    }
    absl::StatusOr<TensorFile> file = DecodeSafetensors(bytes);
    if (!file.ok()) {
      EXPECT_EQ(file.status().code(), absl::StatusCode::kInvalidArgument);
      EXPECT_FALSE(file.status().message().empty());
      continue;
    }
    ++decoded_count;
    for (const auto& [name, tensor] : file->tensors) {
      EXPECT_LE(tensor.shape.size(), 4u) << name;
      int64_t count = 1;
      for (int64_t dimension : tensor.shape) {
        EXPECT_GE(dimension, 0) << name;
        count *= dimension;
      }
      EXPECT_EQ(static_cast<int64_t>(tensor.values.size()), count) << name;
      for (float value : tensor.values) EXPECT_TRUE(std::isfinite(value)) << name;
    }
    // What was accepted re-encodes and decodes to the same content.
    absl::StatusOr<std::string> again = EncodeSafetensors(*file);
    ASSERT_TRUE(again.ok()) << again.status();
    absl::StatusOr<TensorFile> round_trip = DecodeSafetensors(*again);
    ASSERT_TRUE(round_trip.ok()) << round_trip.status();
    ExpectBitExact(*round_trip, *file);
  }
  // Flips inside the float data mostly give valid files: the check above ran.
  EXPECT_GT(decoded_count, 50);
}

}  // namespace
}  // namespace samp::nn
