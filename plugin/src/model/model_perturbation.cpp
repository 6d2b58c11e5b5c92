#include "model/model_perturbation.hpp"

#include <stdexcept>

namespace pdtrack {
namespace {

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double uniform_pm1(std::uint64_t& s) {  // in [-1, 1)
  return static_cast<double>(splitmix64(s) >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

}  // namespace

Model perturbed_model(const Model& model, double fraction, std::uint64_t seed) {
  if (!(fraction >= 0.0 && fraction < 1.0)) throw std::invalid_argument("perturbed_model: fraction must be in [0, 1)");
  std::vector<Body> bodies(model.bodies().begin(), model.bodies().end());
  std::uint64_t s = seed;
  for (Body& b : bodies) {
    const double f = 1.0 + fraction * uniform_pm1(s);
    b.mass_kg *= f;
    b.inertia_com_kgm2 *= f;
  }
  return Model(std::move(bodies), model.gravity_world());
}

}  // namespace pdtrack
