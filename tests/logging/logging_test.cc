// Structured log events: logfmt-style text and one JSON object per line.
#include "logging/logging.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace mirage::logging {
namespace {

TEST(LoggingTest, TextEventsAreLogfmtWithQuotedValuesWhereNeeded) {
  EXPECT_EQ(FormatEvent(Format::kText, "reloaded models",
                        {{"generation", 2},
                         {"policies", int64_t{7}},
                         {"ok", true},
                         {"error", "cannot load 'x.model'"},
                         {"seconds", 0.25}}),
            "reloaded models generation=2 policies=7 ok=true error=\"cannot load 'x.model'\" "
            "seconds=0.25");
  EXPECT_EQ(FormatEvent(Format::kText, "m", {{"empty", ""}}), "m empty=\"\"");
}

TEST(LoggingTest, JsonEventsEscapeStringsAndKeepNumbersBare) {
  EXPECT_EQ(FormatEvent(Format::kJson, "say \"hi\"\n",
                        {{"path", "C:\\x"},
                         {"n", 3},
                         {"x", 1.5},
                         {"bad", std::nan("")},
                         {"ctl", std::string(1, '\x01')}}),
            "\"msg\":\"say \\\"hi\\\"\\n\",\"path\":\"C:\\\\x\",\"n\":3,\"x\":1.5,\"bad\":null,"
            "\"ctl\":\"\\u0001\"");
}

TEST(LoggingTest, SetupRejectsUnknownLevelsAndFiltersBelowTheLevel) {
  EXPECT_FALSE(logging::Setup("loud", Format::kText).ok());
  ASSERT_TRUE(logging::Setup("warn", Format::kJson).ok());
  EXPECT_FALSE(Enabled(Level::kInfo));
  EXPECT_TRUE(Enabled(Level::kWarn));
  ASSERT_TRUE(logging::Setup("debug", Format::kText).ok());
  EXPECT_TRUE(Enabled(Level::kDebug));
  EXPECT_FALSE(Enabled(Level::kTrace));
  ASSERT_TRUE(logging::Setup("off", Format::kText).ok());
  EXPECT_FALSE(Enabled(Level::kError));
}

}  // namespace
}  // namespace mirage::logging
