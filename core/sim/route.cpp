#include "core/sim/route.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"

namespace blindnav::sim {

const std::vector<std::string>& route_names() {
    static const std::vector<std::string> names = {"straight", "L", "U", "square", "zigzag"};
    return names;
}

std::vector<Eigen::Vector2d> named_route(const std::string& name) {
    // Ground points (x, z). Facing +z at the start the right hand is -x, so a "right" turn goes
    // towards -x.
    if (name == "straight")
        return {{0, 0}, {0, 11}};
    if (name == "L")
        return {{0, 0}, {0, 6}, {-5, 6}};  // right turn
    if (name == "U")
        return {{0, 0}, {0, 4}, {-3, 4}, {-3, 0}};  // two right turns
    if (name == "square")
        return {{0, 0}, {0, 4}, {-4, 4}, {-4, 0}, {0, 0}};  // loop, 16 m
    if (name == "zigzag") {
        return {{0, 0}, {0, 2.5}, {1.6, 4.4}, {1.6, 6.6}, {0, 8.5}, {0, 11}};  // left-right-right-left
    }
    throw Error("unknown route \"" + name + "\" (straight, L, U, square, zigzag, or --scene FILE)");
}

std::vector<Eigen::Vector2d> rounded_path(const std::vector<Eigen::Vector2d>& route, double radius,
                                          double step) {
    std::vector<Eigen::Vector2d> coarse;
    if (route.size() < 2)
        return route;
    coarse.push_back(route.front());
    for (std::size_t i = 1; i + 1 < route.size(); ++i) {
        const Eigen::Vector2d a = route[i - 1], b = route[i], c = route[i + 1];
        const Eigen::Vector2d d_in = (b - a).normalized(), d_out = (c - b).normalized();
        const double turn = std::acos(std::clamp(d_in.dot(d_out), -1.0, 1.0));
        if (turn < 1e-3) {
            coarse.push_back(b);
            continue;
        }
        // Tangent distance from the corner for the radius, limited to 45 % of each segment.
        double tangent = radius * std::tan(turn / 2);
        tangent = std::min({tangent, 0.45 * (b - a).norm(), 0.45 * (c - b).norm()});
        const double r = tangent / std::tan(turn / 2);
        const Eigen::Vector2d p_in = b - tangent * d_in;
        const double cross = d_in.x() * d_out.y() - d_in.y() * d_out.x();
        const Eigen::Vector2d normal =
            cross > 0 ? Eigen::Vector2d(-d_in.y(), d_in.x()) : Eigen::Vector2d(d_in.y(), -d_in.x());
        const Eigen::Vector2d centre = p_in + r * normal;
        const int n = std::max(4, static_cast<int>(std::ceil(r * turn / step)));
        const Eigen::Vector2d start = p_in - centre;
        const double sign = cross > 0 ? 1.0 : -1.0;
        for (int k = 0; k <= n; ++k) {
            const double ang = sign * turn * k / n;
            const Eigen::Vector2d v(std::cos(ang) * start.x() - std::sin(ang) * start.y(),
                                    std::sin(ang) * start.x() + std::cos(ang) * start.y());
            coarse.push_back(centre + v);
        }
    }
    coarse.push_back(route.back());
    // Resample evenly.
    std::vector<Eigen::Vector2d> out{coarse.front()};
    double carry = 0;
    for (std::size_t i = 1; i < coarse.size(); ++i) {
        const Eigen::Vector2d a = coarse[i - 1], b = coarse[i];
        const double len = (b - a).norm();
        double at = step - carry;
        while (at <= len) {
            out.push_back(a + (b - a) * (at / len));
            at += step;
        }
        carry = len - (at - step);
    }
    if ((out.back() - coarse.back()).norm() > 1e-6)
        out.push_back(coarse.back());
    return out;
}

}  // namespace blindnav::sim
