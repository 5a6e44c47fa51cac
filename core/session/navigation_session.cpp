#include "core/session/navigation_session.hpp"

#include <cmath>

namespace blindnav::session {

guidance::PoseQuality quality_of(slam::LocalizationState state) {
    switch (state) {
        case slam::LocalizationState::localized:
            return guidance::PoseQuality::trusted;
        case slam::LocalizationState::low_confidence:
            return guidance::PoseQuality::low_confidence;
        case slam::LocalizationState::lost:
            return guidance::PoseQuality::lost;
    }
    return guidance::PoseQuality::lost;
}

NavigationSession::NavigationSession(const LoadedMap& map, RouteGeometry geometry, NavigationOptions options)
    : map_(map),
      options_(options),
      ideal_camera_(map.settings.camera.fx(), map.settings.camera.fy(), map.settings.camera.cx(),
                    map.settings.camera.cy(), map.settings.camera.width(), map.settings.camera.height()),
      localizer_(map.settings, *map.file.map, map.vocabulary),
      guide_(std::move(geometry.route), geometry.frame, options.guide),
      cues_(options.cues) {}

const NavigationSession::PastView* NavigationSession::view_at(double t) const {
    // The trusted frame nearest in time, if one is within a tenth of a second.
    const PastView* best = nullptr;
    double best_dt = 0.1;
    for (const PastView& v : recent_) {
        if (std::abs(v.t - t) <= best_dt) {
            best_dt = std::abs(v.t - t);
            best = &v;
        }
    }
    return best;
}

const NavigationSession::PastView* NavigationSession::view_before(const PastView& now) const {
    // The newest earlier frame far enough back for a stereo baseline (the user stands still: none).
    const PastView* best = nullptr;
    for (const PastView& v : recent_) {
        if (v.t >= now.t)
            break;
        const double baseline = (v.camera_to_world.translation() - now.camera_to_world.translation()).norm() *
                                guide_.frame().metres_per_unit();
        if (baseline >= options_.min_baseline_m)
            best = &v;
    }
    return best;
}

std::optional<std::pair<guidance::ObstacleEstimate, const char*>> NavigationSession::place(
    const DetectedObject& d, double t, double user_route_s) const {
    const PastView* now = view_at(t);
    if (now == nullptr)
        return std::nullopt;
    // Triangulated features inside the box first: they need no floor contact; the box foot next.
    if (const PastView* before = view_before(*now)) {
        const auto depth =
            guidance::obstacle_from_features(ideal_camera_, {now->camera_to_world, &now->features},
                                             {before->camera_to_world, &before->features}, d.box);
        if (depth) {
            if (auto e =
                    guidance::estimate_obstacle_towards(guide_.frame(), now->camera_to_world, depth->point,
                                                        depth->bearing, guide_.route(), user_route_s))
                return std::make_pair(*e, "features");
        }
    }
    if (auto e = guidance::estimate_obstacle(guide_.frame(), map_.settings.camera, now->camera_to_world,
                                             d.box, guide_.route(), user_route_s))
        return std::make_pair(*e, "foot");
    return std::nullopt;
}

NavigationStep NavigationSession::step(const cv::Mat& grey, double t,
                                       const std::vector<DetectedObject>* detections, double detections_t) {
    NavigationStep s;
    s.t = t;
    s.localization = localizer_.process(grey, Timestamp::from_seconds(t));
    s.quality = quality_of(s.localization.state);
    s.camera_to_world = s.localization.world_to_camera.inverse();
    s.guidance = guide_.update(s.camera_to_world, s.quality);
    if (s.quality == guidance::PoseQuality::trusted && options_.with_detections) {
        recent_.push_back({t, s.camera_to_world, localizer_.localized_features()});
        while (!recent_.empty() && recent_.front().t < t - 1.5)
            recent_.pop_front();
    } else {
        recent_.clear();  // a pose from before a loss says nothing about now
    }

    std::optional<guidance::ObstacleWarning> warning;
    if (detections && s.guidance.valid) {
        std::vector<Eigen::Vector2d> placements;
        for (const DetectedObject& d : *detections) {
            ObstacleReport report{d, std::nullopt};
            if (auto placed = place(d, detections_t, s.guidance.route_s)) {
                report.estimate = placed->first;
                report.method = placed->second;
                placements.push_back(placed->first.ground);
            }
            s.obstacles.push_back(std::move(report));
        }
        const std::vector<guidance::TrackedObstacle> tracked = tracks_.update(detections_t, placements);
        std::size_t next = 0;
        for (ObstacleReport& report : s.obstacles) {
            if (!report.estimate)
                continue;
            const guidance::TrackedObstacle& k = tracked[next++];
            report.track = k.id;
            report.confirmed = k.confirmed;
            // From where the user is now, not where the detector saw it from.
            report.estimate = guidance::estimate_obstacle_on_ground(k.ground, s.guidance.position,
                                                                    guide_.route(), s.guidance.route_s);
            const guidance::ObstacleEstimate& e = *report.estimate;
            if (k.confirmed && e.on_path && e.distance_m < options_.warn_distance_m &&
                (!warning || e.distance_m < warning->distance_m))
                warning = guidance::ObstacleWarning{report.object.label, e.distance_m, e.ground};
        }
    }
    s.cue = cues_.update(t, s.quality, s.guidance, warning);
    return s;
}

}  // namespace blindnav::session
