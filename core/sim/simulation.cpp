#include "core/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "core/common/error.hpp"
#include "core/geometry/ground_plane.hpp"
#include "core/sim/cutouts.hpp"
#include "core/sim/route.hpp"
#include "core/sim/world_builder.hpp"

namespace blindnav::sim {
namespace {

constexpr double kCornerRadius = 0.7;
constexpr double kOffRouteMetres = 0.60;
constexpr double kLookAheadMetres = 1.5;

struct Corner {
    double s;        // arc length along the rounded centre path
    double outside;  // sign of a lateral offset away from the inside of the turn
};

std::vector<Corner> corners_of(const std::vector<Eigen::Vector2d>& route,
                               const geometry::Polyline2d& centre) {
    std::vector<Corner> out;
    for (std::size_t i = 1; i + 1 < route.size(); ++i) {
        const double turn = geometry::signed_angle_right(route[i] - route[i - 1], route[i + 1] - route[i]);
        out.push_back({centre.project(route[i]).arc_length, turn > 0 ? -1.0 : 1.0});
    }
    return out;
}

// Excursions of 0.8-1.2 m (indoors: as far as the corridor allows), stepping out over
// kRampPerOffset metres of route per metre and back the same, with 0.5-1.5 m aside between, after
// the first 2.5 m and before the last 1.5 m. One that spans a corner swings to the outside of the
// turn, as people cut no corners when stepping round something.
std::vector<Excursion> draw_excursions(const SceneSpec& spec, const geometry::Polyline2d& centre,
                                       double speed, cv::RNG& rng) {
    const double length = centre.length();
    const std::vector<Corner> corners = corners_of(spec.route, centre);
    const int wanted = std::max(1, static_cast<int>(length / 7.0));
    const double max_offset = spec.outdoor ? 1.2 : std::min(1.2, spec.corridor_width / 2 - 0.3);
    std::vector<Excursion> out;
    for (int attempt = 0; attempt < 2000 && static_cast<int>(out.size()) < wanted; ++attempt) {
        Excursion e;
        const double magnitude = rng.uniform(0.8, std::max(0.81, max_offset));
        e.duration = (2 * kRampPerOffset * magnitude + rng.uniform(0.5, 1.5)) / speed;
        double side = rng.uniform(0, 2) == 0 ? -1.0 : 1.0;
        e.start_s = rng.uniform(2.5, std::max(2.51, length - 1.5 - e.duration * speed));
        const double end = e.start_s + e.duration * speed;
        if (end > length - 1.5)
            continue;
        bool ok = true;
        for (const Corner& c : corners) {
            if (c.s > e.start_s - 0.8 && c.s < end + 0.8) {
                if (c.s > e.start_s - 0.8 && c.s < e.start_s + excursion_ramp(magnitude, end - e.start_s))
                    ok = false;  // not while stepping out
                side = c.outside;
            }
        }
        for (const Corner& c : corners) {
            if (c.s > e.start_s - 0.8 && c.s < end + 0.8 && c.outside != side)
                ok = false;
        }
        for (const Excursion& o : out) {
            const double o_end = o.start_s + o.duration * speed;
            ok = ok && (end + 1.5 < o.start_s || e.start_s > o_end + 1.5);
        }
        if (!ok)
            continue;
        e.offset = side * magnitude;
        out.push_back(e);
    }
    std::sort(out.begin(), out.end(),
              [](const Excursion& a, const Excursion& b) { return a.start_s < b.start_s; });
    return out;
}

// The photos obstacle boards show: those with a life-size cut-out (person, dog) first, then the
// horses as a poster board; any photo when none of these is there.
std::vector<std::string> obstacle_photos(const PhotoLibrary& photos) {
    std::vector<std::string> out;
    for (const char* name : {"person.jpg", "dog.jpg", "horses.jpg"}) {
        if (std::find(photos.names.begin(), photos.names.end(), name) != photos.names.end())
            out.push_back(name);
    }
    if (out.empty() && !photos.empty())
        out = photos.names;
    return out;
}

// Width and height of a life-size cut-out of `photo`, scaled by `scale` (people and dogs differ).
std::optional<Eigen::Vector2d> cutout_size(const std::string& photo, const PhotoLibrary& photos,
                                           double scale) {
    const std::optional<Cutout> cutout = find_cutout(photo);
    const auto it = std::find(photos.names.begin(), photos.names.end(), photo);
    if (!cutout || it == photos.names.end())
        return std::nullopt;
    const cv::Rect px =
        cutout_pixels(*cutout, photos.colour[static_cast<std::size_t>(it - photos.names.begin())].size());
    const double height = cutout->height_m * scale;
    return Eigen::Vector2d(height * px.width / px.height, height);
}

// One board on the route where each excursion peaks (the walker steps round it): a life-size
// person or dog when the photos allow; and boards beside the route elsewhere.
std::vector<Obstacle> place_obstacles(const SceneSpec& spec, const WalkPlan& plan, const PhotoLibrary& photos,
                                      cv::RNG& rng) {
    const std::vector<std::string> pics = obstacle_photos(photos);
    std::vector<std::string> on_route_pics;
    for (const std::string& p : pics) {
        if (find_cutout(p))
            on_route_pics.push_back(p);
    }
    if (on_route_pics.empty())
        on_route_pics = pics;
    std::size_t next_pic = static_cast<std::size_t>(rng.uniform(0, 16));
    auto make = [&](double s, double lateral, bool on_route) {
        Obstacle o;
        const std::vector<std::string>& from = on_route ? on_route_pics : pics;
        if (!from.empty()) {
            o.photo = from[next_pic++ % from.size()];
            o.label = photo_class(o.photo);
        } else {
            o.label = "board";
        }
        const Eigen::Vector2d dir = plan.centre.direction_at(s);
        o.centre = plan.centre.point_at(s) + lateral * geometry::right_of(dir);
        o.facing = -dir;
        // Drawn for every board, so that the scene's other draws do not depend on the photos.
        o.width = rng.uniform(0.5, 0.7);
        o.height = rng.uniform(1.2, 1.8);
        if (const auto size = cutout_size(o.photo, photos, rng.uniform(0.9, 1.1))) {
            o.width = size->x();
            o.height = size->y();
        }
        o.on_route = on_route;
        return o;
    };
    std::vector<Obstacle> out;
    for (const Excursion& e : plan.excursions) {
        out.push_back(make(e.start_s + 0.5 * e.duration * plan.style.speed, 0.0, true));
    }
    const double length = plan.centre.length();
    const std::vector<Corner> corners = corners_of(spec.route, plan.centre);
    const double side_lateral = spec.outdoor ? 1.4 : spec.corridor_width / 2 - 0.35;
    double last = -1e9;
    for (double s = 3.0; s < length - 1.0; s += 0.25) {
        bool clear = s - last >= 5.0;
        for (const Excursion& e : plan.excursions) {
            clear = clear && (s < e.start_s - 1.5 || s > e.start_s + e.duration * plan.style.speed + 1.5);
        }
        for (const Corner& c : corners)
            clear = clear && std::abs(c.s - s) > 1.2;
        if (!clear)
            continue;
        out.push_back(make(s, rng.uniform(0, 2) == 0 ? -side_lateral : side_lateral, false));
        last = s;
    }
    return out;
}

void validate_route(const SceneSpec& spec) {
    if (spec.route.size() < 2)
        throw Error("scene \"" + spec.name + "\": a route needs at least two points");
    const geometry::Polyline2d line(spec.route);
    if (line.length() < 2.0)
        throw Error("scene \"" + spec.name + "\": the route is shorter than 2 m");
}

}  // namespace

const char* to_string(Pass pass) {
    return pass == Pass::record ? "record" : "navigate";
}

camera::PinholeCamera SimCamera::pinhole() const {
    return camera::PinholeCamera(fx, fy, (width - 1) / 2.0, (height - 1) / 2.0, width, height, distortion);
}

Simulation::Simulation(SceneSpec spec, SimCamera camera, const PhotoLibrary& photos, EffectSettings effects)
    : spec_(std::move(spec)),
      camera_(camera),
      record_effects_(camera.pinhole(), effects, spec_.seed * 2),
      navigate_effects_(camera.pinhole(), effects, spec_.seed * 2 + 1) {
    validate_route(spec_);
    cv::RNG rng(spec_.seed * 6364136223846793005ULL + 1442695040888963407ULL);
    std::vector<Eigen::Vector2d> walked = spec_.route;
    if (spec_.closed() && spec_.walker.past_start_m > 0) {
        const Eigen::Vector2d leg = spec_.route[1] - spec_.route[0];
        walked.push_back(spec_.route[0] +
                         std::min(spec_.walker.past_start_m, 0.8 * leg.norm()) * leg.normalized());
    }
    const geometry::Polyline2d centre(rounded_path(walked, kCornerRadius, 0.02));

    record_plan_.centre = centre;
    record_plan_.style = HeadStyle::random(spec_.seed * 2);
    if (spec_.walker.record_speed)
        record_plan_.style.speed = *spec_.walker.record_speed;
    record_plan_.eye_height = spec_.eye_height;
    record_plan_.fps = camera_.fps;
    record_plan_.start_turn_deg = spec_.walker.start_turn_deg;
    // Glances aside over the whole walk (the walk's length bounds them: a slower walker gets none
    // past the end), drawn per pass.
    const double longest_s = centre.length() / 0.8 + record_plan_.standing_s();
    record_plan_.looks = draw_look_bursts(spec_.walker.look_around, longest_s, spec_.seed * 2);
    record_samples_ = walk(record_plan_);
    std::vector<Eigen::Vector2d> track;
    for (const WalkSample& w : record_samples_)
        track.push_back(geometry::to_ground(w.camera_to_world.translation()));
    recorded_path_ = geometry::Polyline2d(track);

    navigate_plan_ = record_plan_;
    navigate_plan_.style = HeadStyle::random(spec_.seed * 2 + 1);
    if (spec_.walker.navigate_speed)
        navigate_plan_.style.speed = *spec_.walker.navigate_speed;
    navigate_plan_.excursions = spec_.walker.excursions
                                    ? *spec_.walker.excursions
                                    : draw_excursions(spec_, centre, navigate_plan_.style.speed, rng);
    if (spec_.walker.start_offset) {
        navigate_plan_.start_offset = *spec_.walker.start_offset;
    } else {
        const double r = 0.3 * std::sqrt(rng.uniform(0.0, 1.0)), a = rng.uniform(0.0, 2 * std::numbers::pi);
        navigate_plan_.start_offset = Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
    }
    navigate_plan_.looks = draw_look_bursts(spec_.walker.look_around, longest_s, spec_.seed * 2 + 1);
    navigate_samples_ = walk(navigate_plan_);
    record_effects_.plan_pass(record_samples_.back().t);
    navigate_effects_.plan_pass(navigate_samples_.back().t);

    record_world_ = build_structure(spec_, photos);
    navigate_world_ = record_world_;
    add_obstacles(navigate_world_,
                  spec_.obstacles ? *spec_.obstacles : place_obstacles(spec_, navigate_plan_, photos, rng),
                  photos, spec_.seed);
    record_renderer_ = std::make_unique<Renderer>(record_world_, camera_.pinhole(), camera_.supersampling);
    navigate_renderer_ =
        std::make_unique<Renderer>(navigate_world_, camera_.pinhole(), camera_.supersampling);
}

cv::Mat Simulation::render(Pass pass, const Eigen::Isometry3d& camera_to_world) const {
    return (pass == Pass::record ? record_renderer_ : navigate_renderer_)->render(camera_to_world);
}

FrameLabel Simulation::label(const Eigen::Isometry3d& camera_to_world, double route_s_hint,
                             const RenderTarget* rendered) const {
    FrameLabel l;
    const Eigen::Vector2d g = geometry::to_ground(camera_to_world.translation());
    const geometry::PolylineProjection p =
        recorded_path_.project_within(g, route_s_hint - 3.0, route_s_hint + 3.0);
    l.lateral_m = p.distance;
    l.signed_lateral_m = p.signed_offset;
    l.off_route = p.distance > kOffRouteMetres;
    l.route_s = p.arc_length;
    const Eigen::Vector2d target = recorded_path_.point_at(p.arc_length + kLookAheadMetres);
    const Eigen::Vector2d to_target = target - g;
    if (to_target.norm() > 1e-6) {
        l.angle_to_route_deg =
            geometry::signed_angle_right(geometry::ground_heading(camera_to_world), to_target) * 180.0 /
            std::numbers::pi;
    }
    if (rendered == nullptr)
        return l;

    const World& world = navigate_world_;
    std::vector<ObstacleInView> seen(world.obstacles.size());
    std::vector<int> min_x(seen.size(), 1 << 30), min_y(seen.size(), 1 << 30), max_x(seen.size(), -1),
        max_y(seen.size(), -1);
    const cv::Mat& ids = rendered->surface_ids;
    for (int y = 0; y < ids.rows; ++y) {
        const std::uint16_t* row = ids.ptr<std::uint16_t>(y);
        for (int x = 0; x < ids.cols; ++x) {
            if (row[x] == 0)
                continue;
            const int o = world.surfaces[row[x] - 1u].obstacle;
            if (o < 0)
                continue;
            const auto k = static_cast<std::size_t>(o);
            ++seen[k].visible_pixels;
            min_x[k] = std::min(min_x[k], x), max_x[k] = std::max(max_x[k], x);
            min_y[k] = std::min(min_y[k], y), max_y[k] = std::max(max_y[k], y);
        }
    }
    for (std::size_t k = 0; k < seen.size(); ++k) {
        if (seen[k].visible_pixels < 50)
            continue;
        const Obstacle& o = world.obstacles[k];
        const Eigen::Vector2d along(o.facing.y(), -o.facing.x());
        const geometry::Polyline2d board(
            {o.centre - 0.5 * o.width * along, o.centre + 0.5 * o.width * along});
        ObstacleInView v = seen[k];
        v.obstacle = static_cast<int>(k);
        v.distance_m = board.project(g).distance;
        v.box = cv::Rect(min_x[k], min_y[k], max_x[k] - min_x[k] + 1, max_y[k] - min_y[k] + 1);
        l.obstacles.push_back(v);
    }
    return l;
}

RenderedFrame Simulation::frame(Pass pass, std::size_t i) {
    const WalkSample& w = samples(pass).at(i);
    CameraEffects& effects = pass == Pass::record ? record_effects_ : navigate_effects_;
    (pass == Pass::record ? record_renderer_ : navigate_renderer_)
        ->render(w.camera_to_world, target_, effects.gain(w.t));
    RenderedFrame f;
    f.t = w.t;
    f.camera_to_world = w.camera_to_world;
    f.label = label(w.camera_to_world, w.s, &target_);
    effects.apply(target_.bgr, w.angular_velocity, i, w.t);
    f.bgr = target_.bgr.clone();
    return f;
}

camera::CameraSettings Simulation::camera_settings() const {
    camera::CameraSettings settings;
    settings.camera = camera_.pinhole();
    settings.fps = camera_.fps;
    settings.readout_s = record_effects_.settings().rolling_shutter_s;
    return settings;
}

}  // namespace blindnav::sim
