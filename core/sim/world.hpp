#pragma once
// The synthetic world: textured rectangles (walls, floor, ceiling, boxes, posts, obstacle boards)
// in a right-handed world frame with y up and the floor at y = 0 (see core/geometry/ground_plane.hpp).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/sim/texture.hpp"

namespace blindnav::sim {

// A rectangle: points origin + a * u_axis + b * v_axis for a in [0, width], b in [0, height].
// Texture texel (a, b) * texels_per_metre covers the point; u_axis and v_axis are orthonormal.
struct Surface {
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    Eigen::Vector3d u_axis = Eigen::Vector3d::UnitX();
    Eigen::Vector3d v_axis = Eigen::Vector3d::UnitY();
    double width = 1, height = 1;
    int texture = 0;  // index into World::textures
    double texels_per_metre = 200;
    Eigen::Vector3f tint{1.f, 1.f, 1.f};  // BGR gain applied to grey textures
    int obstacle = -1;                    // index into World::obstacles, or -1 for structure

    Eigen::Vector3d normal() const { return u_axis.cross(v_axis); }
    Eigen::Vector3d corner(int i) const;  // 0: origin, 1: +u, 2: +u+v, 3: +v
};

// An upright board standing on the floor, showing a photo (person, dog, ...).
struct Obstacle {
    std::string label;                                  // COCO class name the photo shows, e.g. "person"
    std::string photo;                                  // source file name, or "" for a procedural board
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();   // ground point (x, z) of the board's middle
    Eigen::Vector2d facing = Eigen::Vector2d::UnitY();  // unit normal in the ground plane
    double width = 0.6, height = 1.5;
    bool on_route = false;  // placed on the route centre line (the walker steps round it)
};

struct World {
    std::vector<Surface> surfaces;
    std::vector<MipTexture> textures;
    std::vector<Obstacle> obstacles;
    Eigen::Vector3f background_top{235.f, 215.f, 200.f};  // BGR sky (seen outdoors only)
    Eigen::Vector3f background_bottom{250.f, 240.f, 230.f};

    std::size_t texture_bytes() const;
};

}  // namespace blindnav::sim
