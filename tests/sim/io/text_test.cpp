// io/text: format_value, and the two ways text read from files is made safe: one_line (a
// message stays one line) and valid_utf8 (JSON takes UTF-8 only). The UTF-8 cases are the
// classes of ill-formed sequences in Unicode 15 §3.9 (Table 3-7: the well-formed byte
// sequences), each expected byte for byte.
#include "trajsim/io/text.hpp"

#include <gtest/gtest.h>

#include <string>

namespace trajsim::sim {
namespace {

const std::string kReplacement = "\xef\xbf\xbd";  // U+FFFD

TEST(TextTest, FormatValueIsOnePrintfConversion) { EXPECT_EQ(format_value("%.4f", 0.5), "0.5000"); }

TEST(TextTest, FormatListJoinsEachValueThroughTheFormat) {
  EXPECT_EQ(format_list({}, "%g"), "");
  EXPECT_EQ(format_list({1, 2.5}, "%g"), "1, 2.5");
  EXPECT_EQ(format_list({0.25, 1e-9, 3}, "%.3g", " "), "0.25 1e-09 3");
}

TEST(TextTest, OneLineEscapesControlBytesOnly) {
  EXPECT_EQ(one_line("a\nb\r\tc"), "a\\nb\\r\\tc");
  EXPECT_EQ(one_line(std::string("x\0y\x1b\x7f", 5)), "x\\x00y\\x1b\\x7f");
  EXPECT_EQ(one_line("caf\xc3\xa9 [1, 2]"), "caf\xc3\xa9 [1, 2]");  // UTF-8 and punctuation kept
}

TEST(TextTest, ValidUtf8KeepsWellFormedTextByteForByte) {
  const std::string text = "ascii, caf\xc3\xa9, \xe2\x82\xac, \xf0\x9f\x98\x80, \xf4\x8f\xbf\xbf (U+10FFFF)";
  EXPECT_EQ(valid_utf8(text), text);
  EXPECT_EQ(valid_utf8(""), "");
}

TEST(TextTest, ValidUtf8ReplacesEachIllFormedByte) {
  const std::string r = kReplacement;
  EXPECT_EQ(valid_utf8("caf\xe9!"), "caf" + r + "!");        // Latin-1 é: a lone lead byte
  EXPECT_EQ(valid_utf8("\x80"), r);                          // a lone continuation byte
  EXPECT_EQ(valid_utf8("\xc3"), r);                          // truncated at the end
  EXPECT_EQ(valid_utf8("\xc0\xaf"), r + r);                  // overlong '/' (2 bytes)
  EXPECT_EQ(valid_utf8("\xe0\x80\xaf"), r + r + r);          // overlong '/' (3 bytes)
  EXPECT_EQ(valid_utf8("\xed\xa0\x80"), r + r + r);          // the surrogate U+D800
  EXPECT_EQ(valid_utf8("\xf4\x90\x80\x80"), r + r + r + r);  // U+110000, beyond Unicode
  EXPECT_EQ(valid_utf8("\xff\xfe"), r + r);                  // never in UTF-8
  EXPECT_EQ(valid_utf8("a\xe2\x82z"), "a" + r + r + "z");    // a sequence cut short
}

}  // namespace
}  // namespace trajsim::sim
