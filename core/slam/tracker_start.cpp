// The tracker's start: a first map from two views of a moving camera (Tracker::initialize), and
// the frames seen before it localized in it once it exists (backfill, backtrack).
#include <algorithm>

#include "core/camera/rolling_shutter.hpp"
#include "core/match/matcher.hpp"
#include "core/slam/map_initializer.hpp"
#include "core/slam/map_tracking.hpp"
#include "core/slam/tracker.hpp"
#include "core/solve/two_view_initializer.hpp"

namespace blindnav::slam {
namespace {

constexpr int kInitWindow = 100;  // pixels, initialization search window

}  // namespace

TrackResult Tracker::initialize(Frame& frame) {
    TrackResult r;
    r.state = TrackingState::initializing;
    if (frame.features.size() < 100) {
        r.note = "too few features (" + std::to_string(frame.features.size()) + ")";
        return r;
    }
    correct_while_initializing(frame);
    if (init_reference_ && turned_slower_than_reference(frame))
        retire_reference();  // its frames are kept for backtracking, as after a reset for matches
    if (!init_reference_) {
        retire_reference();
        init_reference_ = frame;
        init_reference_->pyramid = kept_pyramid(frame);
        init_search_centres_ = frame.features.undistorted;
        init_frames_.clear();
        r.note = "waiting for movement";
        return r;
    }
    const std::vector<int> m12 = match::match_in_window(init_reference_->features, frame.features, frame.grid,
                                                        init_search_centres_, kInitWindow);
    const int count = static_cast<int>(std::count_if(m12.begin(), m12.end(), [](int j) { return j >= 0; }));
    if (count < 100) {
        retire_reference();
        init_reference_ = frame;
        init_reference_->pyramid = kept_pyramid(frame);
        init_search_centres_ = frame.features.undistorted;
        init_frames_.clear();
        r.note = "only " + std::to_string(count) + " matches to the reference frame";
        return r;
    }
    for (std::size_t i = 0; i < m12.size(); ++i) {
        if (m12[i] >= 0)
            init_search_centres_[i] = frame.features.undistorted[static_cast<std::size_t>(m12[i])];
    }
    std::string why;
    solve::TwoViewOptions two_view;
    two_view.readout_skew_deg = ctx_.shutter.skew_deg(
        std::max(init_reference_->angular_velocity.norm(), frame.angular_velocity.norm()));
    const auto tv = solve::initialize_two_view(ctx_.camera, init_reference_->features, frame.features, m12,
                                               two_view, &why);
    if (!tv) {
        r.note = why;
        hold(init_frames_, frame);
        return r;
    }
    std::optional<InitialMap> initial;
    {
        auto lock = map_.lock();
        initial = create_initial_map(ctx_, map_, *init_reference_, frame, *tv, segment_, &why);
        if (!initial) {
            r.note = why;
            retire_reference();
            init_reference_.reset();
            return r;
        }
        const data::Keyframe* k2 = map_.keyframe(initial->second);
        frame.world_to_camera = k2->world_to_camera();
        frame.points = k2->points();
        reference_kf_ = initial->second;
        last_keyframe_frame_ = frame.index;
        r.inliers = k2->tracked_points();
        r.reference = reference_kf_;
        // The reference frame is the first keyframe itself: report it tracked too.
        r.backfilled.push_back({init_reference_->index, initial->first, Eigen::Isometry3d::Identity()});
        backfill(r, initial->first, initial->second, frame.index);
        backtrack(r, initial->first, initial->second);
    }
    on_keyframe_(initial->first);
    on_keyframe_(initial->second);
    state_ = TrackingState::ok;
    velocity_.reset();
    readout_.restart(frame);
    init_previous_.reset();
    init_rates_.clear();
    keep_as_last(std::move(frame));
    init_reference_.reset();
    r.state = TrackingState::ok;
    r.keyframe = true;
    r.note = "initialized (" + tv->model + ", " + std::to_string(tv->points.size()) + " points)";
    return r;
}

// A reference read while the head turned fast carries the rolling shutter's largest error: what its
// correction got wrong there passes for parallax against any later frame, and the map made from it
// is bent (realistic straight seed 3, 2026-12-25: a reference read at 86 deg/s in the turn on the
// spot, a map 29 deg and 10 cm later, the turn's frames 1.4 m off and the route 4 %). Once the turn
// slows to half its rate, a calmer frame becomes the reference.
bool Tracker::turned_slower_than_reference(const Frame& frame) const {
    if (!ctx_.shutter.active())
        return false;
    const double reference_rate = init_reference_->angular_velocity.norm();
    return ctx_.shutter.skew_deg(reference_rate) > solve::TwoViewOptions{}.min_rotation_residual_deg &&
           frame.angular_velocity.norm() < 0.5 * reference_rate;
}

int Tracker::localize_in_first_map(Frame& f, const data::Keyframe& k1, const data::Keyframe& k2,
                                   double radius) {
    f.reset_matches();
    std::vector<match::ProjectedPoint> pts;
    for (const data::Keyframe* kf : {&k1, &k2}) {
        for (std::size_t i = 0; i < kf->points().size(); ++i) {
            const data::MapPoint* p = map_.point(kf->point(i));
            if (p == nullptr)
                continue;
            const auto px = pixel_in_image(ctx_, f.world_to_camera, p->position());
            if (!px)
                continue;
            const int level = kf->features().keypoints[i].octave;
            pts.push_back({p->id(), *px, level, p->descriptor(),
                           radius * ctx_.level_scales[static_cast<std::size_t>(level)]});
        }
    }
    match::match_by_projection(f.features, f.grid, pts, f.points, 0.8);
    return optimize_and_prune(f);
}

// The frames between the two initial keyframes were seen before any map existed: localize them now
// against it, starting from a pose interpolated between the two keyframes.
void Tracker::backfill(TrackResult& r, data::KeyframeId first, data::KeyframeId second,
                       std::uint64_t second_index) {
    const data::Keyframe* k1 = map_.keyframe(first);
    const data::Keyframe* k2 = map_.keyframe(second);
    const Eigen::Isometry3d t1 = k1->world_to_camera(), t2 = k2->world_to_camera();
    const Eigen::Quaterniond q1(t1.linear()), q2(t2.linear());
    for (Frame& f : init_frames_) {
        const double u = static_cast<double>(f.index - k1->frame_index()) /
                         static_cast<double>(second_index - k1->frame_index());
        f.world_to_camera.linear() = q1.slerp(u, q2).toRotationMatrix();
        f.world_to_camera.translation() = (1 - u) * t1.translation() + u * t2.translation();
        if (localize_in_first_map(f, *k1, *k2, 20.0) >= options_.min_inliers) {
            r.backfilled.push_back({f.index, first, f.world_to_camera * t1.inverse()});
        }
    }
    init_frames_.clear();
}

void Tracker::correct_while_initializing(Frame& frame) {
    if (!ctx_.shutter.active())
        return;
    // With no map, the rate comes from the rotation that best carries the last frame's features
    // (as read) onto this one's: the turn on the spot a recording may begin with is what skews
    // the rows, and what a skew would pass off as parallax. The camera's move between two
    // frames is small against its turn there; walking, the rate is small either way.
    const double since = init_previous_ ? frame.stamp - init_previous_->stamp : 0.0;
    if (since > 0 && since < 0.1) {
        const std::vector<int> m = match::match_in_window(
            init_previous_->features, frame.features, frame.grid, init_previous_->as_read, kInitWindow / 2.0);
        std::vector<Eigen::Vector2d> x1, x2;
        for (std::size_t i = 0; i < m.size(); ++i) {
            if (m[i] < 0)
                continue;
            x1.push_back(init_previous_->as_read[i]);
            x2.push_back(frame.as_read[static_cast<std::size_t>(m[i])]);
        }
        if (x1.size() >= 50) {
            Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
            turn.linear() = solve::fit_rotation(ctx_.camera, x1, x2).rotation;
            init_rates_.push_back(
                camera::angular_velocity_between(Eigen::Isometry3d::Identity(), turn, since));
            if (init_rates_.size() > 3)
                init_rates_.pop_front();
        } else {
            init_rates_.clear();
        }
    } else {
        init_rates_.clear();
    }
    init_previous_ = frame;
    init_previous_->pyramid.reset();
    if (!init_rates_.empty())
        correct_rolling_shutter(ctx_, frame, median_rate(init_rates_));
}

void Tracker::retire_reference() {
    if (init_reference_) {
        hold(before_reference_, std::move(*init_reference_));
        init_reference_.reset();
    }
    for (Frame& f : init_frames_)
        hold(before_reference_, std::move(f));
    init_frames_.clear();
}

void Tracker::hold(std::deque<Frame>& frames, Frame frame) {
    frame.pyramid.reset();  // shallow: stale once the next frame is extracted
    frames.push_back(std::move(frame));
    if (frames.size() > kMaxHeldFrames)
        frames.pop_front();
}

// The frames before the first keyframe's, seen while no map could be made yet (a helper turning on
// the spot before walking off): localized backwards in time against the first map, each from the
// pose of the one after it, as long as they share enough of its points.
void Tracker::backtrack(TrackResult& r, data::KeyframeId first, data::KeyframeId second) {
    const data::Keyframe* k1 = map_.keyframe(first);
    const data::Keyframe* k2 = map_.keyframe(second);
    const Eigen::Isometry3d t1 = k1->world_to_camera();
    Eigen::Isometry3d pose = t1;
    std::uint64_t next_index = k1->frame_index();
    for (auto it = before_reference_.rbegin(); it != before_reference_.rend(); ++it) {
        Frame& f = *it;
        if (f.index + 1 != next_index)
            break;  // a frame is missing between (too few features): no pose to start from
        f.world_to_camera = pose;
        if (localize_in_first_map(f, *k1, *k2, 30.0) < options_.min_inliers)
            break;
        // A head turns a few degrees between frames: a jump further is a wrong pose.
        const Eigen::Isometry3d step = f.world_to_camera * pose.inverse();
        if (Eigen::AngleAxisd(step.linear()).angle() > 0.2 || step.translation().norm() > 0.3)
            break;
        pose = f.world_to_camera;
        next_index = f.index;
        r.backfilled.push_back({f.index, first, f.world_to_camera * t1.inverse(), sightings_of(f)});
    }
    before_reference_.clear();
}

}  // namespace blindnav::slam
