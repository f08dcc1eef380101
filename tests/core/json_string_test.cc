// itraj::json_quote: the one hand-written JSON string escape (apps/codes, the interpreter's JSON).
#include "interacttraj/core/json_string.h"

#include <gtest/gtest.h>

#include <string>

namespace itraj {
namespace {

TEST(JsonQuote, QuotesAndEscapesQuotesAndBackslashes) {
  EXPECT_EQ(json_quote(""), "\"\"");
  EXPECT_EQ(json_quote("plain 637f20cafde22ff8@10"), "\"plain 637f20cafde22ff8@10\"");
  EXPECT_EQ(json_quote("a \"b\" c\\d"), "\"a \\\"b\\\" c\\\\d\"");
}

TEST(JsonQuote, ControlCharactersAreEscapedAndUtf8IsKept) {
  EXPECT_EQ(json_quote("line\nbreak"), "\"line\\nbreak\"");
  EXPECT_EQ(json_quote(std::string("t\tr\r") + '\x01' + '\x1f'), "\"t\\u0009r\\u000d\\u0001\\u001f\"");
  EXPECT_EQ(json_quote(std::string(1, '\0')), "\"\\u0000\"");
  EXPECT_EQ(json_quote("caf\xc3\xa9 \xe2\x80\x99"), "\"caf\xc3\xa9 \xe2\x80\x99\"");
  EXPECT_EQ(json_quote("\x7f"), "\"\x7f\"");
}

}  // namespace
}  // namespace itraj
