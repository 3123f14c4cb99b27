#include "core/furniture/properties.h"

#include <string>
#include <utility>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::furniture {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// (key, value) pairs, for readable expectations.
std::vector<std::pair<std::string, std::string>> Pairs(std::string_view text) {
  absl::StatusOr<std::vector<Property>> parsed = ParseProperties(text);
  EXPECT_TRUE(parsed.ok()) << parsed.status();
  std::vector<std::pair<std::string, std::string>> pairs;
  if (!parsed.ok()) return pairs;
  for (const Property& p : *parsed) pairs.emplace_back(p.key, p.value);
  return pairs;
}

using P = std::pair<std::string, std::string>;

TEST(ParsePropertiesTest, SkipsCommentsAndBlankLines) {
  EXPECT_THAT(Pairs("# a comment\n"
                    "   ! another = comment\n"
                    "\n"
                    "  \t \n"
                    "id#1=Lib#sofa\n"
                    "name#1 = Sofa\n"),
              ElementsAre(P{"id#1", "Lib#sofa"}, P{"name#1", "Sofa"}));
}

TEST(ParsePropertiesTest, SeparatorsAreEqualsColonOrWhitespace) {
  EXPECT_THAT(
      Pairs("a=1\nb:2\nc 3\nd \t = : 4\ne\nf=\n"),
      ElementsAre(P{"a", "1"}, P{"b", "2"}, P{"c", "3"}, P{"d", ": 4"}, P{"e", ""}, P{"f", ""}));
}

TEST(ParsePropertiesTest, KeepsTrailingWhitespaceOfValues) {
  EXPECT_THAT(Pairs("a = x y  \n"), ElementsAre(P{"a", "x y  "}));
}

TEST(ParsePropertiesTest, AcceptsEveryLineTerminator) {
  EXPECT_THAT(Pairs("a=1\rb=2\r\nc=3\nd=4"),
              ElementsAre(P{"a", "1"}, P{"b", "2"}, P{"c", "3"}, P{"d", "4"}));
}

TEST(ParsePropertiesTest, ResolvesEscapes) {
  EXPECT_THAT(Pairs("key\\ with\\=odd\\:chars = tab\\there\\n\\r\\f\\\\ \\q\n"),
              ElementsAre(P{"key with=odd:chars", "tab\there\n\r\f\\ q"}));
}

TEST(ParsePropertiesTest, DecodesUnicodeEscapesToUtf8) {
  // é (2 bytes), € (3 bytes), U+1F600 from a surrogate pair (4 bytes).
  EXPECT_THAT(Pairs("name=Caf\\u00e9 \\u20AC \\uD83D\\uDE00\n"),
              ElementsAre(P{"name", "Caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80"}));
}

TEST(ParsePropertiesTest, ReadsBytesAsLatin1) {
  EXPECT_THAT(Pairs("name=Caf\xE9\n"), ElementsAre(P{"name", "Caf\xC3\xA9"}));
}

TEST(ParsePropertiesTest, JoinsContinuedLinesSkippingLeadingWhitespace) {
  EXPECT_THAT(Pairs("tags = Blend Swap, \\\n"
                    "       Seat, \\\r\n"
                    "\t# not a comment\n"
                    "next=1\n"),
              ElementsAre(P{"tags", "Blend Swap, Seat, # not a comment"}, P{"next", "1"}));
}

TEST(ParsePropertiesTest, EvenBackslashRunDoesNotContinue) {
  EXPECT_THAT(Pairs("path=C:\\\\\nnext=1\n"), ElementsAre(P{"path", "C:\\"}, P{"next", "1"}));
}

TEST(ParsePropertiesTest, CommentLinesNeverContinue) {
  EXPECT_THAT(Pairs("# comment \\\na=1\n"), ElementsAre(P{"a", "1"}));
}

TEST(ParsePropertiesTest, ReportsLineNumbersOfLogicalLines) {
  absl::StatusOr<std::vector<Property>> parsed = ParseProperties("# c\n\na=1\\\n 2\nb=3\n");
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  ASSERT_EQ(parsed->size(), 2u);
  EXPECT_EQ((*parsed)[0].line, 3);
  EXPECT_EQ((*parsed)[0].value, "12");
  EXPECT_EQ((*parsed)[1].line, 5);
}

TEST(ParsePropertiesTest, RejectsMalformedUnicodeEscape) {
  for (std::string_view text : {"a=\\u12G4\n", "a=\\u12\n", "a\\u=1\n"}) {
    absl::StatusOr<std::vector<Property>> parsed = ParseProperties(text);
    EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument) << text;
    EXPECT_THAT(parsed.status().message(), HasSubstr("line 1")) << text;
    EXPECT_THAT(parsed.status().message(), HasSubstr("\\uXXXX")) << text;
  }
}

TEST(ParsePropertiesTest, RejectsLoneSurrogates) {
  EXPECT_THAT(ParseProperties("a=\\uD83Dx\n").status().message(), HasSubstr("high surrogate"));
  EXPECT_THAT(ParseProperties("a=\\uD83D\n").status().message(), HasSubstr("high surrogate"));
  EXPECT_THAT(ParseProperties("a=\\uDE00\n").status().message(), HasSubstr("low surrogate"));
}

TEST(ParsePropertiesTest, RejectsContinuationAtEndOfText) {
  absl::StatusOr<std::vector<Property>> parsed = ParseProperties("a=1\nb=2\\");
  EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(parsed.status().message(), HasSubstr("line 2"));
}

TEST(ParsePropertiesTest, RejectsDuplicateKeysNamingBothLines) {
  absl::StatusOr<std::vector<Property>> parsed = ParseProperties("a=1\nb=2\na=3\n");
  EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(parsed.status().message(), HasSubstr("line 3: duplicate key 'a' (first at line 1)"));
}

TEST(ParsePropertiesTest, EnforcesLimits) {
  PropertiesLimits limits;
  limits.max_bytes = 8;
  EXPECT_EQ(ParseProperties("a=123456789\n", limits).status().code(),
            absl::StatusCode::kResourceExhausted);
  limits = {};
  limits.max_properties = 2;
  EXPECT_EQ(ParseProperties("a=1\nb=2\nc=3\n", limits).status().code(),
            absl::StatusCode::kResourceExhausted);
  EXPECT_TRUE(ParseProperties("a=1\nb=2\n", limits).ok());
}

TEST(ParsePropertiesTest, EmptyTextHasNoProperties) {
  EXPECT_THAT(Pairs(""), ElementsAre());
  EXPECT_THAT(Pairs("\n\n# only comments"), ElementsAre());
}

}  // namespace
}  // namespace samp::furniture
