#pragma once
// A deliberately wrong copy of a model, for the runner's --model-error study:
// each body's mass and principal inertia multiplied by (1 + u), u uniform in
// [-fraction, fraction], drawn per body from a seeded generator
// (deterministic across platforms: a 64-bit SplitMix generator, not <random>).
#include <cstdint>

#include "pdtrack/model.hpp"

namespace pdtrack {

Model perturbed_model(const Model& model, double fraction, std::uint64_t seed);

}  // namespace pdtrack
