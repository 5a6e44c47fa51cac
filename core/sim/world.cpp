#include "core/sim/world.hpp"

namespace blindnav::sim {

Eigen::Vector3d Surface::corner(int i) const {
    switch (i & 3) {
        case 0:
            return origin;
        case 1:
            return origin + width * u_axis;
        case 2:
            return origin + width * u_axis + height * v_axis;
        default:
            return origin + height * v_axis;
    }
}

std::size_t World::texture_bytes() const {
    std::size_t total = 0;
    for (const auto& t : textures)
        total += t.bytes();
    return total;
}

}  // namespace blindnav::sim
