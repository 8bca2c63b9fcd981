// A progress line for long work (batch compiles, trade, fuzzing): `[n/N] text` on one line of a terminal,
// redrawn in place with '\r'. It draws only when its stream is a terminal (never into pipes, files or CI logs),
// at most every `interval` (the final n == N always), and truncates the text to the terminal's width.
// Not thread-safe: one thread (the one that prints) owns it.
#pragma once
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

namespace hlslc {

class Progress {
 public:
  // Enabled when `out` is a terminal (isatty).
  explicit Progress(std::FILE* out = stderr);
  // Explicitly enabled or not (tests), with the given rate limit and line width (0 = ask the terminal, else 80).
  Progress(std::FILE* out, bool enabled, std::chrono::milliseconds interval, size_t width = 0);
  ~Progress();  // clears the line
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  bool Enabled() const { return enabled_; }
  // Shows `[done/total] text` (rate-limited; a cleared line is redrawn at once).
  void Update(size_t done, size_t total, std::string_view text);
  // Erases the line, so that ordinary output can be printed; the next Update draws it again.
  void Clear();

 private:
  std::FILE* out_;
  bool enabled_;
  std::chrono::milliseconds interval_;
  size_t width_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace hlslc
