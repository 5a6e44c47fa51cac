#pragma once
// What a synthetic scene is made of, before anything is rendered: the route, the kind of place,
// the walker, and the obstacles. Built from a named route or read from a scene file.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/sim/materials.hpp"
#include "core/sim/world.hpp"

namespace blindnav::sim {

struct ExtraSurface {
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    Eigen::Vector3d u_axis = Eigen::Vector3d::UnitX();
    Eigen::Vector3d v_axis = Eigen::Vector3d::UnitY();
    double width = 1, height = 1;
    Material material = Material::plaster;
    double texels_per_metre = 200;
};

struct Excursion {
    double start_s = 0;   // arc length along the route where the walker starts stepping aside
    double duration = 3;  // seconds, out and back: spans duration * speed metres of route
    double offset = 1.0;  // metres; > 0 to the right of the direction of travel
};

// A person looking around while walking: the head turns aside and back in bursts (a glance at a
// shop window, a check over the shoulder), faster than walking ever turns it.
struct LookAroundSpec {
    double every_s = 0;           // mean time between bursts; 0: none
    double max_yaw_deg = 60;      // each burst turns the head 25 deg to this far, left or right
    double max_rate_deg_s = 120;  // peak rate of a burst, drawn from half of it to this
    double max_pitch_deg = 12;    // and tilts it up or down up to this far
};

struct WalkerSpec {
    std::optional<double> record_speed, navigate_speed;  // m/s; drawn in [1.0, 1.3] when unset
    std::optional<std::vector<Excursion>> excursions;    // navigate pass; drawn when unset
    std::optional<Eigen::Vector2d> start_offset;         // navigate pass; drawn within 0.3 m when unset
    // Closed routes: both walks go on this far along the first leg after coming back to the start,
    // as a helper recording a loop does so that the end sees what the start saw (0: stop at the start).
    double past_start_m = 0;
    // Both walks begin facing this far (degrees, > 0 right) from the route's first direction and
    // turn on the spot towards it at 60 deg/s before walking off, as a helper who starts a
    // recording and then turns to the route does.
    double start_turn_deg = 0;
    LookAroundSpec look_around;
};

struct SceneSpec {
    std::string name = "scene";
    std::vector<Eigen::Vector2d> route;  // ground points (x, z), metres
    bool outdoor = false;
    double corridor_width = 2.4;
    double wall_height = 2.6;
    bool ceiling = true;
    double eye_height = 1.6;
    bool texture_poor = false;  // blank surfaces (a test of texture-poor places)
    std::vector<ExtraSurface> extra_surfaces;
    std::optional<std::vector<Obstacle>> obstacles;  // navigate pass; placed automatically when unset
    WalkerSpec walker;
    std::uint64_t seed = 1;

    bool closed() const { return route.size() > 2 && (route.front() - route.back()).norm() < 1e-6; }
};

// Reads a scene file (JSON, or YAML when the name ends in .yaml/.yml). Throws blindnav::Error with
// the file and the field at fault. See docs in tools/cli/sim_command.cpp and README.md.
SceneSpec load_scene_spec(const std::string& path);

}  // namespace blindnav::sim
