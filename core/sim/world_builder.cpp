#include "core/sim/world_builder.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/geometry/polyline.hpp"
#include "core/sim/cutouts.hpp"
#include "core/sim/route.hpp"

namespace blindnav::sim {
namespace {

Eigen::Vector3d up() {
    return Eigen::Vector3d::UnitY();
}

class StructureBuilder {
  public:
    StructureBuilder(World& world, const PhotoLibrary& photos, bool texture_poor, std::uint64_t seed)
        : world_(world), photos_(photos), texture_poor_(texture_poor), rng_(seed) {}

    void add(const Eigen::Vector3d& origin, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double width,
             double height, Material material, double tpm, Eigen::Vector3f tint, bool posters = true) {
        if (width < 1e-3 || height < 1e-3)
            return;
        Surface s;
        s.origin = origin;
        s.u_axis = u.normalized();
        s.v_axis = v.normalized();
        s.width = width;
        s.height = height;
        s.texels_per_metre = tpm;
        s.tint = tint;
        const cv::Size size(std::max(2, static_cast<int>(std::ceil(width * tpm))),
                            std::max(2, static_cast<int>(std::ceil(height * tpm))));
        const Material m = texture_poor_ ? Material::blank : material;
        s.texture = static_cast<int>(world_.textures.size());
        world_.textures.emplace_back(make_material(m, size, tpm, photos_, rng_, posters));
        world_.surfaces.push_back(s);
    }

    // A vertical wall from ground point a to b.
    void wall(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double height, Material m,
              Eigen::Vector3f tint, double base = 0.0) {
        const Eigen::Vector3d pa(a.x(), base, a.y()), pb(b.x(), base, b.y());
        add(pa, pb - pa, up(), (pb - pa).norm(), height, m, 200, tint);
    }

    // An axis-free box standing on the floor: four sides and a top.
    void box(const Eigen::Vector2d& centre, double yaw, double sx, double sz, double height, Material m,
             Eigen::Vector3f tint) {
        const Eigen::Vector2d ex(std::cos(yaw) * sx / 2, std::sin(yaw) * sx / 2);
        const Eigen::Vector2d ez(-std::sin(yaw) * sz / 2, std::cos(yaw) * sz / 2);
        const Eigen::Vector2d c[4] = {centre - ex - ez, centre + ex - ez, centre + ex + ez, centre - ex + ez};
        for (int i = 0; i < 4; ++i)
            wall(c[i], c[(i + 1) % 4], height, m, tint);
        const Eigen::Vector3d o(c[0].x(), height, c[0].y());
        const Eigen::Vector3d u(c[1].x() - c[0].x(), 0, c[1].y() - c[0].y());
        const Eigen::Vector3d v(c[3].x() - c[0].x(), 0, c[3].y() - c[0].y());
        add(o, u, v, u.norm(), v.norm(), m, 200, tint, false);
    }

    void horizontal(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double y, Material m, double tpm,
                    Eigen::Vector3f tint) {
        add({lo.x(), y, lo.y()}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(), hi.x() - lo.x(),
            hi.y() - lo.y(), m, tpm, tint, false);
    }

    Eigen::Vector3f random_tint(double saturation) {
        const float base = static_cast<float>(rng_.uniform(0.85, 1.1));
        const float s = static_cast<float>(saturation);
        return {base * static_cast<float>(1 + s * rng_.uniform(-1.0, 1.0)),
                base * static_cast<float>(1 + s * rng_.uniform(-1.0, 1.0)),
                base * static_cast<float>(1 + s * rng_.uniform(-1.0, 1.0))};
    }
    Material random_wall_material() {
        static const Material choices[] = {Material::plaster,    Material::brick,   Material::wood,
                                           Material::photo_wall, Material::plaster, Material::tiles};
        return choices[rng_.uniform(0, 6)];
    }
    cv::RNG& rng() { return rng_; }

  private:
    World& world_;
    const PhotoLibrary& photos_;
    bool texture_poor_;
    cv::RNG rng_;
};

// Offset of a polyline by `d` (> 0 to the right), with mitred joins; closed routes join at the ends.
std::vector<Eigen::Vector2d> offset_polyline(const std::vector<Eigen::Vector2d>& pts, double d, bool closed) {
    const std::size_t n = pts.size();
    auto dir = [&](std::size_t i) { return (pts[i + 1] - pts[i]).normalized(); };
    auto right = [](const Eigen::Vector2d& f) { return Eigen::Vector2d(-f.y(), f.x()); };
    std::vector<Eigen::Vector2d> out(n);
    for (std::size_t i = 0; i < n; ++i) {
        Eigen::Vector2d d_in, d_out;
        if (i == 0) {
            d_out = dir(0);
            d_in = closed ? dir(n - 2) : d_out;
        } else if (i == n - 1) {
            d_in = dir(n - 2);
            d_out = closed ? dir(0) : d_in;
        } else {
            d_in = dir(i - 1);
            d_out = dir(i);
        }
        const Eigen::Vector2d r_in = right(d_in), r_out = right(d_out);
        const Eigen::Vector2d miter = (r_in + r_out).normalized();
        const double scale = d / std::max(0.2, miter.dot(r_in));
        out[i] = pts[i] + scale * miter;
    }
    return out;
}

void build_corridor(const SceneSpec& spec, StructureBuilder& b) {
    std::vector<Eigen::Vector2d> centre = spec.route;
    const bool closed = spec.closed();
    if (!closed) {
        // The corridor goes on a metre behind the start and past the end, closed by end walls.
        const Eigen::Vector2d d0 = (centre[1] - centre[0]).normalized();
        const Eigen::Vector2d d1 = (centre[centre.size() - 1] - centre[centre.size() - 2]).normalized();
        centre.front() -= 1.0 * d0;
        centre.back() += 1.5 * d1;
    }
    const double half = spec.corridor_width / 2;
    const auto left = offset_polyline(centre, -half, closed);
    const auto right = offset_polyline(centre, half, closed);
    for (std::size_t i = 0; i + 1 < centre.size(); ++i) {
        b.wall(left[i], left[i + 1], spec.wall_height, b.random_wall_material(), b.random_tint(0.08));
        b.wall(right[i], right[i + 1], spec.wall_height, b.random_wall_material(), b.random_tint(0.08));
    }
    if (!closed) {
        b.wall(left.front(), right.front(), spec.wall_height, b.random_wall_material(), b.random_tint(0.08));
        b.wall(left.back(), right.back(), spec.wall_height, b.random_wall_material(), b.random_tint(0.08));
    }
    Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
    for (const auto* side : {&left, &right}) {
        for (const auto& p : *side) {
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
    }
    lo -= Eigen::Vector2d(0.3, 0.3);
    hi += Eigen::Vector2d(0.3, 0.3);
    const Material floor = b.rng().uniform(0, 2) == 0 ? Material::tiles : Material::wood;
    b.horizontal(lo, hi, 0.0, floor, 150, b.random_tint(0.02));
    if (spec.ceiling) {
        b.horizontal(lo, hi, spec.wall_height, Material::plaster, 100, b.random_tint(0.02) * 1.1f);
    }
}

void build_outdoor(const SceneSpec& spec, StructureBuilder& b) {
    Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
    for (const auto& p : spec.route) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    const geometry::Polyline2d path(spec.route);
    cv::RNG& rng = b.rng();
    // Ground: paving tiles 5 m square, each its own texture, so nothing repeats.
    const Eigen::Vector2d glo = lo - Eigen::Vector2d(10, 10), ghi = hi + Eigen::Vector2d(10, 10);
    for (double x = glo.x(); x < ghi.x(); x += 5) {
        for (double z = glo.y(); z < ghi.y(); z += 5) {
            b.horizontal({x, z}, {std::min(x + 5, ghi.x()), std::min(z + 5, ghi.y())}, 0.0,
                         rng.uniform(0, 2) == 0 ? Material::paving : Material::concrete, 100,
                         b.random_tint(0.01));
        }
    }
    // Scattered walls, boxes and posts 2-6 m from the path.
    const double length = path.length();
    const int items = static_cast<int>(length * 1.6) + 6;
    int placed = 0;
    for (int attempt = 0; attempt < 40 * items && placed < items; ++attempt) {
        const double s = rng.uniform(-2.0, length + 2.0);
        const Eigen::Vector2d base = path.point_at(s);
        const Eigen::Vector2d dir = path.direction_at(s);
        const double side = rng.uniform(0, 2) == 0 ? -1.0 : 1.0;
        const Eigen::Vector2d c = base + side * rng.uniform(2.3, 6.0) * Eigen::Vector2d(-dir.y(), dir.x());
        const int kind = rng.uniform(0, 3);
        const double yaw = rng.uniform(0.0, CV_PI);
        if (kind == 0) {  // a wall segment, roughly along the path
            const double len = rng.uniform(2.0, 5.0), h = rng.uniform(1.5, 3.0);
            const Eigen::Vector2d a = c - 0.5 * len * dir, e = c + 0.5 * len * dir;
            if (path.project(a).distance < 2.0 || path.project(e).distance < 2.0)
                continue;
            b.wall(a, e, h, b.random_wall_material(), b.random_tint(0.1));
        } else if (kind == 1) {
            const double sx = rng.uniform(0.5, 1.5);
            if (path.project(c).distance < 2.0 + sx)
                continue;
            b.box(c, yaw, sx, rng.uniform(0.5, 1.5), rng.uniform(0.5, 1.4), b.random_wall_material(),
                  b.random_tint(0.1));
        } else {
            if (path.project(c).distance < 2.0)
                continue;
            b.box(c, yaw, 0.15, 0.15, rng.uniform(2.0, 3.0), Material::concrete, b.random_tint(0.05) * 0.7f);
        }
        ++placed;
    }
    // Building fronts around the square, 14-18 m away, for texture on the horizon.
    const Eigen::Vector2d mid = 0.5 * (lo + hi);
    const double radius = 0.5 * (hi - lo).norm() + rng.uniform(14.0, 18.0);
    const int fronts = 10;
    for (int i = 0; i < fronts; ++i) {
        const double a0 = 2 * CV_PI * i / fronts, a1 = 2 * CV_PI * (i + 1) / fronts;
        b.wall(mid + radius * Eigen::Vector2d(std::cos(a0), std::sin(a0)),
               mid + radius * Eigen::Vector2d(std::cos(a1), std::sin(a1)), rng.uniform(3.5, 6.0),
               rng.uniform(0, 3) == 0 ? Material::photo_wall : Material::brick, b.random_tint(0.1));
    }
}

// The board's face: a cut-out of the photo's subject, or a grey-noise poster board with the
// photo fitted to its width.
cv::Mat board_texture(const Obstacle& o, const PhotoLibrary& photos, double tpm, cv::RNG& rng) {
    const cv::Size size(std::max(8, static_cast<int>(o.width * tpm)),
                        std::max(8, static_cast<int>(o.height * tpm)));
    cv::Mat grey = make_material(Material::plaster, size, tpm, PhotoLibrary{}, rng);
    cv::Mat img;
    cv::cvtColor(grey, img, cv::COLOR_GRAY2BGR);
    const auto it = std::find(photos.names.begin(), photos.names.end(), o.photo);
    if (it == photos.names.end()) {
        return img;
    }
    const cv::Mat& photo = photos.colour[static_cast<std::size_t>(it - photos.names.begin())];
    if (const std::optional<Cutout> cutout = find_cutout(o.photo)) {
        // A life-size cut-out: the subject's crop fills the whole board.
        cv::resize(photo(cutout_pixels(*cutout, photo.size())), img, size, 0, 0, cv::INTER_AREA);
        return img;
    }
    const int w = size.width;
    const int h = std::min(size.height,
                           static_cast<int>(std::lround(static_cast<double>(photo.rows) * w / photo.cols)));
    cv::Mat fitted;
    cv::resize(photo, fitted, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    fitted.copyTo(img(cv::Rect(0, (size.height - h) / 3, w, h)));
    return img;
}

}  // namespace

std::string photo_class(const std::string& file_name) {
    std::string stem = file_name.substr(0, file_name.find_last_of('.'));
    if (stem == "horses")
        return "horse";
    if (stem == "eagle")
        return "bird";
    return stem;
}

World build_structure(const SceneSpec& spec, const PhotoLibrary& photos) {
    World world;
    StructureBuilder b(world, photos, spec.texture_poor, spec.seed * 7919 + 17);
    if (spec.outdoor) {
        build_outdoor(spec, b);
    } else {
        build_corridor(spec, b);
    }
    for (const ExtraSurface& e : spec.extra_surfaces) {
        b.add(e.origin, e.u_axis, e.v_axis, e.width, e.height, e.material, e.texels_per_metre,
              b.random_tint(0.05));
    }
    return world;
}

void add_obstacles(World& world, const std::vector<Obstacle>& obstacles, const PhotoLibrary& photos,
                   std::uint64_t seed) {
    cv::RNG rng(seed * 104729 + 3);
    constexpr double kTexelsPerMetre = 400;
    for (const Obstacle& o : obstacles) {
        // The width direction is the right hand of someone facing the board, so the photo reads
        // unmirrored from the front.
        const Eigen::Vector2d along(o.facing.y(), -o.facing.x());
        const Eigen::Vector2d left_edge = o.centre - 0.5 * o.width * along;
        Surface s;
        // Origin at the top-left corner, v pointing down, so the photo stands upright.
        s.origin = Eigen::Vector3d(left_edge.x(), o.height, left_edge.y());
        s.u_axis = Eigen::Vector3d(along.x(), 0, along.y());
        s.v_axis = -Eigen::Vector3d::UnitY();
        s.width = o.width;
        s.height = o.height;
        s.texels_per_metre = kTexelsPerMetre;
        s.texture = static_cast<int>(world.textures.size());
        s.obstacle = static_cast<int>(world.obstacles.size());
        world.textures.emplace_back(board_texture(o, photos, kTexelsPerMetre, rng));
        world.surfaces.push_back(s);
        world.obstacles.push_back(o);
    }
}

}  // namespace blindnav::sim
