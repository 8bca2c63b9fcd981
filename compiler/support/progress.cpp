#include "compiler/support/progress.h"

#include <fmt/format.h>
#include <sys/ioctl.h>
#include <unistd.h>

namespace hlslc {

Progress::Progress(std::FILE* out)
    : Progress(out, out && isatty(fileno(out)), std::chrono::milliseconds(100)) {}

Progress::Progress(std::FILE* out, bool enabled, std::chrono::milliseconds interval, size_t width)
    : out_(out), enabled_(enabled && out), interval_(interval), width_(width) {
  if (enabled_ && width_ == 0) {
    winsize ws{};
    width_ = ioctl(fileno(out_), TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0 ? ws.ws_col : 80;
  }
}

Progress::~Progress() { Clear(); }

void Progress::Update(size_t done, size_t total, std::string_view text) {
  if (!enabled_) return;
  auto now = std::chrono::steady_clock::now();
  if (drawn_ && done < total && now - last_ < interval_) return;
  last_ = now;
  std::string line = fmt::format("[{}/{}] ", done, total);
  // One terminal line: keep the last column free (a full line would wrap on some terminals).
  size_t room = width_ > line.size() + 1 ? width_ - line.size() - 1 : 0;
  for (char c : text) {
    unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) continue;  // never a control byte on the terminal
    // A UTF-8 continuation byte takes no column of its own.
    if ((u & 0xC0u) != 0x80u) {
      if (room == 0) break;
      --room;
    }
    line += c;
  }
  // \r, the text, then erase to the end of the line (a shorter text leaves no leftovers).
  std::fprintf(out_, "\r%s\x1b[K", line.c_str());
  std::fflush(out_);
  drawn_ = true;
}

void Progress::Clear() {
  if (!enabled_ || !drawn_) return;
  std::fputs("\r\x1b[K", out_);
  std::fflush(out_);
  drawn_ = false;
}

}  // namespace hlslc
