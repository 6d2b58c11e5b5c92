// The names of the settings (pdtrack/settings.hpp), one spelling each: the
// runner's options, its JSON and CSV, and the sandbox's panel all use these.
#include "pdtrack/settings.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pdtrack {

std::string_view to_string(ErrorMethod m) {
  switch (m) {
    case ErrorMethod::local: return "local";
    case ErrorMethod::world: return "world";
    case ErrorMethod::linear_compensation: return "lincomp";
    case ErrorMethod::feedforward_compensation: return "ffcomp";
  }
  return "?";
}

std::string_view to_string(ReferenceFrame f) { return f == ReferenceFrame::world ? "world" : "root"; }

std::string_view to_string(VelocitySource v) {
  return v == VelocitySource::backward_difference ? "backward_difference" : "simulator";
}

std::string_view to_string(Differences d) { return d == Differences::paper ? "paper" : "aligned"; }

ErrorMethod parse_error_method(std::string_view s) {
  if (s == "local") return ErrorMethod::local;
  if (s == "world") return ErrorMethod::world;
  if (s == "lincomp" || s == "linear_compensation") return ErrorMethod::linear_compensation;
  if (s == "ffcomp" || s == "feedforward_compensation") return ErrorMethod::feedforward_compensation;
  throw std::invalid_argument("unknown error method '" + std::string(s) +
                              "' (expected local, world, lincomp or ffcomp)");
}

ReferenceFrame parse_reference_frame(std::string_view s) {
  if (s == "world") return ReferenceFrame::world;
  if (s == "root") return ReferenceFrame::root;
  throw std::invalid_argument("unknown reference frame '" + std::string(s) + "' (expected world or root)");
}

VelocitySource parse_velocity_source(std::string_view s) {
  if (s == "backward_difference") return VelocitySource::backward_difference;
  if (s == "simulator") return VelocitySource::simulator;
  throw std::invalid_argument("unknown velocity source '" + std::string(s) +
                              "' (expected backward_difference or simulator)");
}

Differences parse_differences(std::string_view s) {
  if (s == "paper") return Differences::paper;
  if (s == "aligned") return Differences::aligned;
  throw std::invalid_argument("unknown differences '" + std::string(s) + "' (expected paper or aligned)");
}

Gains Gains::critically_damped(double kp) {
  Gains g;
  g.kp = kp;
  g.kv = 2.0 * std::sqrt(kp);
  return g;
}

double Gains::kp_of(int body) const {
  const auto u = static_cast<size_t>(body);
  return u < kp_per_body.size() && kp_per_body[u] >= 0 ? kp_per_body[u] : kp;
}

double Gains::kv_of(int body) const {
  const auto u = static_cast<size_t>(body);
  return u < kv_per_body.size() && kv_per_body[u] >= 0 ? kv_per_body[u] : kv;
}

}  // namespace pdtrack
