// The progress line (compiler/support/progress.h): `\r[n/N] text` + erase-to-end, truncated to the width,
// never a control byte from the text, nothing at all when disabled (not a terminal).
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

#include "compiler/support/progress.h"

using namespace hlslc;

namespace {

std::string Contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  int c;
  while ((c = std::fgetc(f)) != EOF) s += char(c);
  return s;
}

}  // namespace

TEST_CASE("progress line format, truncation and clearing", "[progress]") {
  std::FILE* f = std::tmpfile();
  REQUIRE(f);
  {
    Progress p(f, true, std::chrono::milliseconds(0), 20);
    CHECK(p.Enabled());
    p.Update(3, 10, "a.hlsl /T ps_2_0");
    p.Update(4, 10, "a\x1b[31mb");                    // the escape byte is dropped
    p.Update(5, 10, "0123456789abcdefghijklmnop");   // "[5/10] " + 12 columns (the last column stays free)
    p.Update(6, 10, "caf\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9");  // UTF-8 counts by character
    p.Clear();
    p.Clear();  // nothing drawn: nothing to erase
  }
  CHECK(Contents(f) ==
        "\r[3/10] a.hlsl /T ps\x1b[K"  // 12 columns of text
        "\r[4/10] a[31mb\x1b[K"
        "\r[5/10] 0123456789ab\x1b[K"
        "\r[6/10] caf\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\x1b[K"
        "\r\x1b[K");
  std::fclose(f);
}

TEST_CASE("progress is rate-limited but always shows the last step", "[progress]") {
  std::FILE* f = std::tmpfile();
  REQUIRE(f);
  {
    Progress p(f, true, std::chrono::hours(1), 80);
    p.Update(1, 3, "one");
    p.Update(2, 3, "two");   // within the interval: skipped
    p.Update(3, 3, "three");  // the last: drawn
  }  // the destructor erases the line
  CHECK(Contents(f) == "\r[1/3] one\x1b[K\r[3/3] three\x1b[K\r\x1b[K");
  std::fclose(f);
}

TEST_CASE("progress draws nothing when disabled or not on a terminal", "[progress]") {
  std::FILE* f = std::tmpfile();
  REQUIRE(f);
  {
    Progress off(f, false, std::chrono::milliseconds(0), 80);
    off.Update(1, 2, "x");
    off.Clear();
    Progress automatic(f);  // a file is not a terminal
    CHECK(!automatic.Enabled());
    automatic.Update(1, 2, "x");
  }
  CHECK(Contents(f).empty());
  std::fclose(f);
}
