#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace pdtrack::cli {

Progress::Progress(const char* label) : label_(label), enabled_(isatty(STDERR_FILENO) == 1) {}

Progress::~Progress() {
  if (enabled_) std::fprintf(stderr, "\n");
}

void Progress::update(size_t done, size_t total) {
  if (!enabled_ || total == 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const int width = 40, filled = static_cast<int>(width * done / total);
  std::fprintf(stderr, "\r%s [", label_);
  for (int i = 0; i < width; ++i) std::fputc(i < filled ? '#' : '.', stderr);
  std::fprintf(stderr, "] %zu/%zu", done, total);
  std::fflush(stderr);
}

}  // namespace pdtrack::cli
