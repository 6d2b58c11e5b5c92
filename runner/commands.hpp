#pragma once
// The subcommands of the `pdtrack` program, one file each.
#include <CLI/CLI.hpp>
#include <functional>

namespace pdtrack::cli {

// Each registers its subcommand on `app` and returns the action to run when
// that subcommand was chosen (returning the process exit code).
using Action = std::function<int()>;
Action add_model_command(CLI::App& app);
Action add_motion_command(CLI::App& app);
Action add_eval_command(CLI::App& app);
Action add_sweep_command(CLI::App& app);
Action add_stress_command(CLI::App& app);

}  // namespace pdtrack::cli
