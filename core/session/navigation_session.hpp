#pragma once
// The blind user's walk, one frame at a time: localization in the stored map, guidance along the
// route, obstacle placement, and the cue policy's choice of what to say. The offline `navigate`
// command and the daemon's guidance stage run exactly this.

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "core/guidance/cue_policy.hpp"
#include "core/guidance/guide.hpp"
#include "core/guidance/obstacle_depth.hpp"
#include "core/guidance/obstacle_distance.hpp"
#include "core/guidance/obstacle_tracks.hpp"
#include "core/session/route_session.hpp"
#include "core/slam/localizer.hpp"

namespace blindnav::session {

// A detector's output, already filtered to what matters to a walker (no dependency on the detector).
struct DetectedObject {
    std::string label;
    float score = 0;
    guidance::ImageBox box;
};

struct ObstacleReport {
    DetectedObject object;
    // Nothing: neither triangulated features nor a foot on the floor in view placed it.
    std::optional<guidance::ObstacleEstimate> estimate;
    const char* method = "none";  // "features" (triangulated, obstacle_depth.hpp) or "foot" (box foot)
    // Placed detections are followed from run to run (obstacle_tracks.hpp): the estimate is the
    // track's filtered place, and only a confirmed track is warned of.
    int track = 0;
    bool confirmed = false;
};

struct NavigationOptions {
    guidance::GuideOptions guide;
    guidance::CuePolicyOptions cues;
    double warn_distance_m = 2.5;  // obstacles on the path nearer than this are announced
    // Obstacle depth by triangulation needs a view from this far back along the walk; the session
    // keeps the last 1.5 s of frames for it only when detections will come.
    double min_baseline_m = 0.25;
    bool with_detections = true;
};

struct NavigationStep {
    double t = 0;
    slam::LocalizationResult localization;
    guidance::PoseQuality quality = guidance::PoseQuality::lost;
    Eigen::Isometry3d camera_to_world = Eigen::Isometry3d::Identity();  // map frame; valid unless lost
    guidance::Guidance guidance;
    std::vector<ObstacleReport> obstacles;  // only on frames given detections
    std::optional<guidance::Cue> cue;
};

guidance::PoseQuality quality_of(slam::LocalizationState state);

class NavigationSession {
  public:
    // `map` must outlive the session. A route in several legs (a recording whose parts never met)
    // is guided leg by leg: at the end of one that is not the last, guidance pauses and says so
    // (Guidance::at_gap) until the user is localized in a later one.
    NavigationSession(const LoadedMap& map, RoutePlan plan, NavigationOptions options = {});
    NavigationSession(const LoadedMap& map, RouteGeometry geometry, NavigationOptions options = {});

    // One camera frame at time t (seconds). `detections`, when given, were found in the frame taken
    // at `detections_t` (<= t: the detector runs behind tracking); they are placed with the pose the
    // camera had then, so a late detection is not misplaced by the user's motion since.
    NavigationStep step(const cv::Mat& grey, double t,
                        const std::vector<DetectedObject>* detections = nullptr, double detections_t = 0);

    std::optional<guidance::Cue> repeat_last() const { return cues_.repeat_last(); }
    // The leg being walked (the first until the user is localized).
    const guidance::Guide& guide() const { return guides_[leg_]; }
    const guidance::GroundFrame& ground() const { return guide().frame(); }
    std::size_t leg() const { return leg_; }
    const RoutePlan& plan() const { return plan_; }

  private:
    struct PastView {
        double t = 0;
        Eigen::Isometry3d camera_to_world;
        feature::Features features;
    };
    const PastView* view_at(double t) const;
    const PastView* view_before(const PastView& now) const;
    std::optional<std::pair<guidance::ObstacleEstimate, const char*>> place(const DetectedObject& d, double t,
                                                                            double user_route_s) const;

    // The leg the pose is in: of its reference keyframe's segment, the one whose route passes
    // nearest (a segment can hold two legs); the current leg when the pose has no reference.
    std::size_t leg_of(const slam::LocalizationResult& r, const Eigen::Isometry3d& camera_to_world) const;

    const LoadedMap& map_;
    NavigationOptions options_;
    camera::PinholeCamera ideal_camera_;  // of the undistorted feature coordinates
    slam::Localizer localizer_;
    RoutePlan plan_;
    std::vector<guidance::Guide> guides_;  // one per leg
    std::size_t leg_ = 0;
    bool at_gap_ = false;  // the end of leg_ was reached and it is not the last
    guidance::CuePolicy cues_;
    guidance::ObstacleTracks tracks_;
    std::deque<PastView> recent_;  // trusted frames of the last 1.5 s: poses and features
};

}  // namespace blindnav::session
