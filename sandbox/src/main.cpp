// pdtrack-sandbox: the demo in which the three state-error methods of
// Notman, Carlisle & Manning track motion capture live (docs/sandbox.md).
#include <cstdio>
#include <exception>

#include "app.hpp"
#include "options.hpp"

int main(int argc, char** argv) {
  sandbox::Options options;
  if (auto code = sandbox::parse_options(argc, argv, options)) return *code;
  try {
    sandbox::App app(options);
    return app.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdtrack-sandbox: %s\n", e.what());
    return 2;
  }
}
