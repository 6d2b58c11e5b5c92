#pragma once
// Per-step, per-body error output of one run: CSV and an OpenEXR "error map"
// (one row per body, one column per step; float channels angular_deg and linear_cm).
#include <filesystem>
#include <string>

#include "evaluation.hpp"

namespace pdtrack::cli {

// "<clip stem>_<method>_scale<scale>", unique per run of an evaluation.
std::string run_file_stem(const Clip& clip, const Run& run);

// Both refuse to overwrite an existing file unless `force` (std::runtime_error).
void write_error_csv(const std::filesystem::path& file, const Model& model, const Run& run, double step_s, bool force);
void write_error_exr(const std::filesystem::path& file, const Model& model, const Run& run, bool force);

}  // namespace pdtrack::cli
