#include "core/common/quote.h"

#include <string>

#include "gtest/gtest.h"

namespace mirage::common {
namespace {

TEST(QuoteForMessageTest, ShortValuesAreQuotedWhole) {
  EXPECT_EQ(QuoteForMessage("hlsd-1.0"), "'hlsd-1.0'");
  EXPECT_EQ(QuoteForMessage(""), "''");
  EXPECT_EQ(QuoteForMessage(std::string(kQuotedBytes, 'a')),
            "'" + std::string(kQuotedBytes, 'a') + "'");
}

TEST(QuoteForMessageTest, LongValuesAreCutAndSaySo) {
  const std::string name(60000, 'x');
  const std::string q = QuoteForMessage(name);
  EXPECT_EQ(q, "'" + std::string(kQuotedBytes, 'x') + "'... (+59936 bytes)");
  EXPECT_LT(q.size(), 100u);
  EXPECT_EQ(QuoteForMessage("abcdef", 3), "'abc'... (+3 bytes)");
}

TEST(QuoteForMessageTest, ControlAndNonAsciiBytesAreEscaped) {
  const std::string q = QuoteForMessage(std::string("a\nb\0c\xff'", 7));
  // A hex digit after a \x escape is escaped too, so the escape cannot read it as its own.
  EXPECT_EQ(q, "'a\\nb\\x00\\x63\\xff\\''");
  for (char c : q) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << static_cast<int>(c);
}

}  // namespace
}  // namespace mirage::common
