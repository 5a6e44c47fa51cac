#pragma once
// The scene a command walks: a scene file, or one of the named routes (indoor, or outdoor with
// scattered walls), as `blindnav sim` and `blindnav trial` both offer it.

#include <string>

#include "core/sim/route.hpp"
#include "core/sim/scene_spec.hpp"

namespace blindnav::cli {

// The scene file's own seed is kept; a named route gets `seed`.
inline sim::SceneSpec chosen_scene(const std::string& scene_file, const std::string& route, bool outdoor,
                                   std::uint64_t seed) {
    if (!scene_file.empty())
        return sim::load_scene_spec(scene_file);
    sim::SceneSpec spec;
    spec.name = route + (outdoor ? "-outdoor" : "");
    spec.route = sim::named_route(route);
    spec.outdoor = outdoor;
    spec.ceiling = !outdoor;
    spec.seed = seed;
    return spec;
}

}  // namespace blindnav::cli
