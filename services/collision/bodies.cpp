#include "bodies.hpp"

namespace vdr::collision_service {

SceneBodies load_bodies(const scene::Scene& world) {
  SceneBodies out{model::Model::from_urdf_file(world.hand_model_path), {}, {}, {}, {}, 0};
  out.num_objects = world.objects.size();
  for (const auto* list : {&world.objects, &world.supports}) {
    for (const auto& b : *list) {
      out.models.push_back(model::Model::from_urdf_file(b.model_path));
      out.names.push_back(b.name);
      out.T_world_body.push_back(b.T_world_body);
    }
  }
  for (std::size_t i = 0; i < out.models.size(); ++i) {
    out.specs.push_back({out.names[i], &out.models[i],
                         i < out.num_objects ? collision::ObjectRole::kGraspable
                                             : collision::ObjectRole::kSupport});
  }
  return out;
}

}  // namespace vdr::collision_service
