// Message text (examples/survival/input/text.hpp): input shown safely, numbers printed briefly or exactly,
// edit distances for suggestions.
#include "survival/input/text.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

using survival::edit_distance;
using survival::format_number_brief;
using survival::format_number_exact;
using survival::printable;

TEST_CASE("printable: one line of valid UTF-8, cut short", "[text]") {
  CHECK(printable("plain text") == "plain text");
  CHECK(printable("a\nb\tc\\d") == "a\\nb\\tc\\\\d");
  CHECK(printable("a\\b", 80, false) == "a\\b");
  CHECK(printable("say \"hi\"") == "say \\\"hi\\\"");
  CHECK(printable(std::string("nul\0end", 7)) == "nul\\x00end");
  CHECK(printable("\x7f\x1b[31m") == "\\x7f\\x1b[31m");
  // Well-formed UTF-8 is kept; stray, overlong, surrogate and truncated sequences are escaped byte by byte.
  CHECK(printable("r\xc3\xa9sultats \xe2\x82\xac \xf0\x9f\x98\x80") ==
        "r\xc3\xa9sultats \xe2\x82\xac \xf0\x9f\x98\x80");
  CHECK(printable("\xff\xfe") == "\\xff\\xfe");
  CHECK(printable("\xc0\xaf") == "\\xc0\\xaf");          // overlong '/'
  CHECK(printable("\xed\xa0\x80") == "\\xed\\xa0\\x80");  // U+D800
  CHECK(printable("\xe2\x82") == "\\xe2\\x82");          // truncated
  CHECK(printable("\xf4\x90\x80\x80") == "\\xf4\\x90\\x80\\x80");  // above U+10FFFF
  // Cut after max characters (a multi-byte character counts once).
  CHECK(printable(std::string(100, 'x'), 5) == "xxxxx...");
  CHECK(printable("\xc3\xa9\xc3\xa9\xc3\xa9", 2) == "\xc3\xa9\xc3\xa9...");
  CHECK(printable("abc", 3) == "abc");
}

TEST_CASE("format_number_exact and format_number_brief", "[text]") {
  CHECK(format_number_exact(0.1) == "0.1");
  CHECK(format_number_exact(1e300) == "1e+300");
  CHECK(format_number_exact(1.0 / 3.0) == "0.3333333333333333");
  CHECK(format_number_exact(std::numeric_limits<double>::quiet_NaN()) == "nan");
  CHECK(format_number_exact(-std::numeric_limits<double>::infinity()) == "-inf");
  CHECK(format_number_brief(1e6) == "1000000");
  CHECK(format_number_brief(0.001) == "0.001");
  CHECK(format_number_brief(1.0 / 3.0) == "0.333333333333");
}

TEST_CASE("edit_distance: Levenshtein", "[text]") {
  CHECK(edit_distance("", "") == 0);
  CHECK(edit_distance("robots", "robots") == 0);
  CHECK(edit_distance("robotz", "robots") == 1);
  CHECK(edit_distance("robot", "robots") == 1);
  CHECK(edit_distance("kitten", "sitting") == 3);
  CHECK(edit_distance("", "abc") == 3);
}
