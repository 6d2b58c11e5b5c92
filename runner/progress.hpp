#pragma once
// A progress bar on stderr, drawn only when stderr is a terminal.
#include <cstddef>
#include <mutex>

namespace pdtrack::cli {

class Progress {
 public:
  explicit Progress(const char* label);
  ~Progress();
  void update(size_t done, size_t total);  // thread-safe

 private:
  const char* label_;
  bool enabled_;
  std::mutex mutex_;
};

}  // namespace pdtrack::cli
