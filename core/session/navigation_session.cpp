#include "core/session/navigation_session.hpp"

#include <cmath>

#include "core/common/error.hpp"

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

NavigationSession::NavigationSession(const LoadedMap& map, RoutePlan plan, NavigationOptions options)
    : map_(map),
      options_(options),
      ideal_camera_(map.settings.camera.fx(), map.settings.camera.fy(), map.settings.camera.cx(),
                    map.settings.camera.cy(), map.settings.camera.width(), map.settings.camera.height()),
      localizer_(map.settings, *map.file.map, map.vocabulary),
      plan_(std::move(plan)),
      cues_(options.cues) {
    if (plan_.legs.empty())
        throw Error("the route has no mapped part to guide along");
    for (const RouteLeg& leg : plan_.legs)
        guides_.emplace_back(leg.geometry.route, leg.geometry.frame, options.guide);
}

NavigationSession::NavigationSession(const LoadedMap& map, RouteGeometry geometry, NavigationOptions options)
    : NavigationSession(map, RoutePlan{{RouteLeg{0, std::move(geometry), 0, 0}}}, options) {}

std::size_t NavigationSession::leg_of(const slam::LocalizationResult& r,
                                      const Eigen::Isometry3d& camera_to_world) const {
    if (plan_.legs.size() == 1)
        return 0;
    const data::Keyframe* reference = map_.file.map->keyframe(r.reference);
    if (reference == nullptr)
        return leg_;
    std::size_t best = leg_;
    double nearest = 1e300;
    for (std::size_t k = 0; k < plan_.legs.size(); ++k) {
        if (plan_.legs[k].segment != reference->segment())
            continue;
        const double d = guides_[k]
                             .route()
                             .dense()
                             .project(guides_[k].frame().to_ground(camera_to_world.translation()))
                             .distance;
        if (d < nearest) {
            nearest = d;
            best = k;
        }
    }
    return best;
}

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
                                guide().frame().metres_per_unit();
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
                    guidance::estimate_obstacle_towards(guide().frame(), now->camera_to_world, depth->point,
                                                        depth->bearing, guide().route(), user_route_s))
                return std::make_pair(*e, "features");
        }
    }
    if (auto e = guidance::estimate_obstacle(guide().frame(), map_.settings.camera, now->camera_to_world,
                                             d.box, guide().route(), user_route_s))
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
    // A pose in another part of the route is in that part's coordinates: it is guided there only
    // once it is trusted and on that part's route (a walker coming out of a gap stands before the
    // next part's start, where "off route" would send them sideways); until then guidance pauses.
    guidance::PoseQuality cue_quality = s.quality;
    bool elsewhere = false;
    if (s.quality != guidance::PoseQuality::lost) {
        const std::size_t leg = leg_of(s.localization, s.camera_to_world);
        if (leg != leg_) {
            const guidance::Guide& other = guides_[leg];
            const double off = other.route()
                                   .dense()
                                   .project(other.frame().to_ground(s.camera_to_world.translation()))
                                   .distance;
            if (s.quality == guidance::PoseQuality::trusted && off <= options_.guide.back_on_route_m) {
                leg_ = leg;
                at_gap_ = false;
                recent_.clear();  // poses in another part's coordinates
            } else {
                elsewhere = true;
            }
        }
    }
    if (elsewhere) {
        s.guidance = guidance::Guidance{};
        if (!at_gap_)
            cue_quality = guidance::PoseQuality::lost;  // no pose guidance can use: said as lost
    } else {
        s.guidance = guides_[leg_].update(s.camera_to_world, s.quality);
        s.guidance.last_part = leg_ + 1 == guides_.size();
    }
    if (s.guidance.arrived && leg_ + 1 < guides_.size())
        at_gap_ = true;  // the end of a part, not of the route
    else if (at_gap_ && s.guidance.valid && s.guidance.route_left > 4 * options_.guide.arrive_m)
        at_gap_ = false;  // walked back into the part
    if (at_gap_) {
        s.guidance = guidance::Guidance{};
        s.guidance.at_gap = true;
    }
    if (s.quality == guidance::PoseQuality::trusted && !elsewhere && options_.with_detections) {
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
                                                                    guide().route(), s.guidance.route_s);
            const guidance::ObstacleEstimate& e = *report.estimate;
            if (k.confirmed && e.on_path && e.distance_m < options_.warn_distance_m &&
                (!warning || e.distance_m < warning->distance_m))
                warning = guidance::ObstacleWarning{report.object.label, e.distance_m, e.ground};
        }
    }
    s.cue = cues_.update(t, cue_quality, s.guidance, warning);
    return s;
}

}  // namespace blindnav::session
