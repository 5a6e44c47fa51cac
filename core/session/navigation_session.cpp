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
      localizer_(map.settings, *map.file.map, map.vocabulary),
      guide_(std::move(geometry.route), geometry.frame, options.guide),
      cues_(options.cues) {}

std::optional<Eigen::Isometry3d> NavigationSession::pose_at(double t) const {
    // The trusted pose nearest in time, if one is within a tenth of a second.
    std::optional<Eigen::Isometry3d> best;
    double best_dt = 0.1;
    for (const auto& [pt, pose] : recent_poses_) {
        if (std::abs(pt - t) <= best_dt) {
            best_dt = std::abs(pt - t);
            best = pose;
        }
    }
    return best;
}

NavigationStep NavigationSession::step(const cv::Mat& grey, double t,
                                       const std::vector<DetectedObject>* detections, double detections_t) {
    NavigationStep s;
    s.t = t;
    s.localization = localizer_.process(grey, Timestamp::from_seconds(t));
    s.quality = quality_of(s.localization.state);
    s.camera_to_world = s.localization.world_to_camera.inverse();
    s.guidance = guide_.update(s.camera_to_world, s.quality);
    if (s.quality == guidance::PoseQuality::trusted) {
        recent_poses_.emplace_back(t, s.camera_to_world);
        while (!recent_poses_.empty() && recent_poses_.front().first < t - 1.0)
            recent_poses_.pop_front();
    } else {
        recent_poses_.clear();  // a pose from before a loss says nothing about now
    }

    std::optional<guidance::ObstacleWarning> warning;
    if (detections && s.guidance.valid) {
        const auto then = pose_at(detections_t);
        for (const DetectedObject& d : *detections) {
            ObstacleReport report{d, std::nullopt};
            if (then) {
                report.estimate = guidance::estimate_obstacle(guide_.frame(), map_.settings.camera, *then,
                                                              d.box, guide_.route(), s.guidance.route_s);
                if (report.estimate) {
                    // Distance from where the user is now, not where the detector saw it from.
                    report.estimate->distance_m = (report.estimate->ground - s.guidance.position).norm();
                }
            }
            if (report.estimate && report.estimate->on_path &&
                report.estimate->distance_m < options_.warn_distance_m &&
                (!warning || report.estimate->distance_m < warning->distance_m)) {
                warning = guidance::ObstacleWarning{d.label, report.estimate->distance_m};
            }
            s.obstacles.push_back(std::move(report));
        }
    }
    s.cue = cues_.update(t, s.quality, s.guidance, warning);
    return s;
}

}  // namespace blindnav::session
