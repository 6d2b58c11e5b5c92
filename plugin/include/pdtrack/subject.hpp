#pragma once
// A subject: body mass and the 41 anthropometric inputs of the modified
// Hanavan-Kwon model (../shared/docs/body-model.md section 2; docs/body-model.md).
#include <array>
#include <filesystem>
#include <string>
#include <string_view>

namespace pdtrack {

inline constexpr int anthropometric_input_count = 41;

struct Subject {
  std::string name;
  double mass_kg = 0.0;
  // P1..P41 of the model, in centimetres, stored at index k - 1.
  std::array<double, anthropometric_input_count> inputs_cm{};

  double P(int k) const { return inputs_cm[static_cast<size_t>(k - 1)]; }  // 1-based, centimetres
  double P_m(int k) const { return 0.01 * P(k); }                          // 1-based, metres
};

// The JSON subject file format (data/subject_default.json):
// {"name": "...", "mass_kg": 80, "inputs_cm": [41 numbers]}.
// Errors name the source, the field and what was expected (std::runtime_error).
Subject parse_subject(std::string_view json_text, std::string_view source_name);
Subject load_subject(const std::filesystem::path& path);

// The project's default subject (the same numbers as data/subject_default.json,
// compiled in so that the library needs no data files to build a model).
Subject default_subject();

}  // namespace pdtrack
