// Builds the default human against the installed library and steps it once.
#include <cstdio>

#include "pdtrack/bullet_character.hpp"
#include "pdtrack/human.hpp"
#include "pdtrack/physics_world.hpp"

int main() {
  const pdtrack::Subject subject = pdtrack::default_subject();
  const pdtrack::Model model = pdtrack::build_human_model(subject, pdtrack::default_skeleton(subject));
  pdtrack::PhysicsWorld world;
  pdtrack::BulletCharacter character(model);
  character.add_to(world.bullet());
  world.step();
  character.remove_from(world.bullet());
  std::printf("consumer ok: %d dof, %.1f kg\n", model.dof(), model.total_mass_kg());
  return model.dof() == 57 ? 0 : 1;
}
