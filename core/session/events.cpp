#include "core/session/events.hpp"

#include "core/slam/localizer.hpp"

namespace blindnav::session {

nlohmann::ordered_json frame_event(const NavigationStep& s, double metres_per_unit) {
    nlohmann::ordered_json f;
    f["type"] = "frame";
    f["t"] = s.t;
    f["state"] = slam::to_string(s.localization.state);
    const auto& g = s.guidance;
    if (g.valid) {
        const Eigen::Vector3d p = s.camera_to_world.translation() * metres_per_unit;
        f["position"] = {p.x(), p.y(), p.z()};
        f["route_s"] = g.route_s;
        f["route_left"] = g.route_left;
        f["lateral_m"] = g.lateral_m;
        f["off_route"] = g.off_route;
        f["heading_err_deg"] = g.heading_error_deg;
        f["next_step"] = guidance::to_string(g.next_step);
        f["paper_step"] = guidance::to_string(g.paper_step);
    } else {
        f["next_step"] = "unknown";
        f["reason"] = s.localization.reason;
    }
    nlohmann::json obstacles = nlohmann::json::array();
    for (const auto& o : s.obstacles) {
        nlohmann::json j{{"class", o.object.label},
                         {"score", o.object.score},
                         {"box", {o.object.box.x, o.object.box.y, o.object.box.width, o.object.box.height}}};
        if (o.estimate) {
            j["distance_m"] = o.estimate->distance_m;
            j["on_path"] = o.estimate->on_path;
            j["track"] = o.track;
            j["confirmed"] = o.confirmed;
        }
        obstacles.push_back(std::move(j));
    }
    f["obstacles"] = std::move(obstacles);
    return f;
}

nlohmann::ordered_json cue_event(const guidance::Cue& cue) {
    nlohmann::ordered_json c;
    c["type"] = "cue";
    c["t"] = cue.t;
    c["kind"] = guidance::to_string(cue.kind);
    c["text"] = cue.text;
    c["priority"] = cue.priority;
    c["earcon"] = cue.earcon;
    c["haptic"] = cue.haptic;
    return c;
}

}  // namespace blindnav::session
