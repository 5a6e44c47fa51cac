#pragma once
// Turns a scene description into textured geometry: corridors along the route indoors, an open
// square with scattered walls, boxes and posts outdoors, and obstacle boards.

#include "core/sim/materials.hpp"
#include "core/sim/scene_spec.hpp"
#include "core/sim/world.hpp"

namespace blindnav::sim {

// The static structure (identical for every pass of the same spec and seed).
World build_structure(const SceneSpec& spec, const PhotoLibrary& photos);

// Adds upright photo boards for `obstacles` (their textures are drawn from `seed`).
void add_obstacles(World& world, const std::vector<Obstacle>& obstacles, const PhotoLibrary& photos,
                   std::uint64_t seed);

// The COCO class a photo shows, from its file name ("dog.jpg" -> "dog", "horses.jpg" -> "horse").
std::string photo_class(const std::string& file_name);

}  // namespace blindnav::sim
