#include "core/trial/footprints.hpp"

#include <algorithm>
#include <cmath>

#include "core/geometry/ground_plane.hpp"

namespace blindnav::trial {

std::vector<Footprint> footprints(const sim::World& world) {
    std::vector<Footprint> out;
    for (const sim::Surface& s : world.surfaces) {
        if (std::abs(s.normal().y()) > std::sin(10.0 * M_PI / 180.0))
            continue;  // floor, ceiling, a box's top
        double low = 1e9, high = -1e9;
        std::vector<Eigen::Vector2d> corners;
        for (int i = 0; i < 4; ++i) {
            const Eigen::Vector3d c = s.corner(i);
            low = std::min(low, c.y());
            high = std::max(high, c.y());
            corners.push_back(geometry::to_ground(c));
        }
        if (low > 0.5 || high < 0.8)
            continue;
        // The two ground corners farthest apart: the surface's foot.
        Footprint f{corners[0], corners[0], s.obstacle};
        double best = -1;
        for (std::size_t i = 0; i < corners.size(); ++i) {
            for (std::size_t j = i + 1; j < corners.size(); ++j) {
                const double d = (corners[i] - corners[j]).squaredNorm();
                if (d > best) {
                    best = d;
                    f.a = corners[i];
                    f.b = corners[j];
                }
            }
        }
        out.push_back(f);
    }
    return out;
}

NearestFootprint nearest_footprint(const std::vector<Footprint>& all, const Eigen::Vector2d& p) {
    NearestFootprint best;
    best.distance = 1e18;
    for (const Footprint& f : all) {
        const Eigen::Vector2d ab = f.b - f.a;
        const double len2 = ab.squaredNorm();
        const double u = len2 > 0 ? std::clamp((p - f.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        const Eigen::Vector2d c = f.a + u * ab;
        const double d = (p - c).norm();
        if (d < best.distance) {
            best = {&f, d, c};
        }
    }
    if (best.footprint == nullptr)
        best.distance = 0;
    return best;
}

}  // namespace blindnav::trial
