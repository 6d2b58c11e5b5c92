// pdtrack: the headless runner (docs/runner.md).
#include <cstdio>
#include <exception>
#include <vector>

#include "cli11_numbers.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pdtrack: PD tracking of motion capture with inverse dynamics (Local, World, Linear Compensation)"};
  app.require_subcommand(1);
  std::vector<std::pair<CLI::App*, pdtrack::cli::Action>> actions;
  auto remember = [&](pdtrack::cli::Action a) { actions.emplace_back(app.get_subcommands({}).back(), std::move(a)); };
  remember(pdtrack::cli::add_model_command(app));
  remember(pdtrack::cli::add_motion_command(app));
  remember(pdtrack::cli::add_eval_command(app));
  remember(pdtrack::cli::add_sweep_command(app));
  remember(pdtrack::cli::add_stress_command(app));
  pdtrack::cli11::refuse_non_finite_numbers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (auto& [sub, action] : actions)
      if (sub->parsed()) return action();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdtrack: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
