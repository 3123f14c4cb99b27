#include "core/base/quote.h"

#include <string>

#include "gtest/gtest.h"

namespace samp {
namespace {

TEST(QuoteForErrorTest, QuotesEscapesAndCutsLongBytes) {
  EXPECT_EQ(QuoteForError("abc"), "'abc'");
  EXPECT_EQ(QuoteForError("\x1b[31m"), "'\\x1b[31m'");
  const std::string huge(10 << 20, 'x');
  const std::string quoted = QuoteForError(huge);
  EXPECT_EQ(quoted, "'" + std::string(kQuotedChars, 'x') + "...' (10485760 bytes)");
}

TEST(BoundedLineTest, EscapesControlBytesAndKeepsAtMostTheBound) {
  EXPECT_EQ(BoundedLine("plain text, \xc3\xa9"), "plain text, \xc3\xa9");  // UTF-8 stays
  EXPECT_EQ(BoundedLine("a\nb\x1b[2J\x7f"), "a\\x0ab\\x1b[2J\\x7f");
  const std::string line = BoundedLine(std::string(10000, 'y'), 100);
  EXPECT_EQ(line, std::string(100, 'y') + "... (9900 more bytes)");
}

}  // namespace
}  // namespace samp
