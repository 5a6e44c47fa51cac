#include "core/slam/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "core/match/matcher.hpp"
#include "core/optimize/pose_optimizer.hpp"
#include "core/slam/map_tracking.hpp"

namespace blindnav::slam {
const char* to_string(TrackingState s) {
    switch (s) {
        case TrackingState::initializing:
            return "initializing";
        case TrackingState::ok:
            return "ok";
        case TrackingState::lost:
            return "lost";
    }
    return "?";
}

Tracker::Tracker(const SlamContext& context, data::Map& map,
                 std::function<void(data::KeyframeId)> on_keyframe, std::function<bool()> mapping_accepts,
                 std::function<void()> interrupt_mapping, TrackerOptions options)
    : ctx_(context),
      map_(map),
      on_keyframe_(std::move(on_keyframe)),
      mapping_accepts_(std::move(mapping_accepts)),
      interrupt_mapping_(std::move(interrupt_mapping)),
      options_(options) {}

bool Tracker::has_live_map() const {
    for (data::KeyframeId id : map_.keyframes_in_order()) {
        if (!abandoned_.count(map_.keyframe(id)->segment()))
            return true;
    }
    return false;
}

void Tracker::start_over(bool abandon_current) {
    if (abandon_current)
        abandoned_.insert(segment_);
    segment_ = next_segment_++;
    state_ = TrackingState::initializing;
    init_reference_.reset();
    init_frames_.clear();
    // A young map given up leaves its frames without a pose: the next map tries them again.
    before_reference_.clear();
    if (abandon_current)
        before_reference_.swap(young_frames_);
    young_frames_.clear();
    init_previous_.reset();
    init_rates_.clear();
    for (Frame& f : lost_frames_)
        hold(before_reference_, std::move(f));
    lost_frames_.clear();
    velocity_.reset();
    reference_kf_ = data::kNone;
    last_inliers_ = 0;
    frames_lost_ = 0;
}

TrackResult Tracker::track(Frame frame) {
    bool relocalizing_while_initializing = false;
    if (state_ == TrackingState::initializing) {
        bool live = false;
        {
            auto lock = map_.lock();
            live = has_live_map();
        }
        if (!live)
            return initialize(frame);
        // A new segment is on its way, but the map so far is still the better place to be.
        relocalizing_while_initializing = true;
    }
    TrackResult r;
    bool ok = false, sudden_drop = false;
    {
        auto lock = map_.lock();
        const bool was_tracking = state_ == TrackingState::ok;
        if (was_tracking) {
            ok = (velocity_ && track_with_motion_model(frame)) || track_reference_keyframe(frame);
        } else {
            ok = relocalize(frame);
            if (ok)
                last_relocalized_ = frame.index;
        }
        // For a second after a relocalization the pose must rest on more points (as ORB-SLAM):
        // after a 2 s blackout a pose 1.4 m short of the truth, found on far facades, was tracked
        // on 30-40 points and took the map with it.
        const bool recently_relocalized =
            last_relocalized_ &&
            frame.index <
                *last_relocalized_ + static_cast<std::uint64_t>(options_.max_frames_between_keyframes);
        if (ok) {
            r.inliers = track_local_map(frame);
            ok = r.inliers >=
                 (recently_relocalized ? options_.min_inliers_after_relocalization : options_.min_inliers);
            sudden_drop = ok && was_tracking && r.inliers < options_.sudden_drop_below &&
                          r.inliers < options_.sudden_drop_share * last_inliers_;
            ok = ok && !sudden_drop;
        }
    }
    if (!ok && relocalizing_while_initializing) {
        TrackResult init = initialize(frame);
        if (init.state != TrackingState::ok)
            init.note = "lost; starting a new map segment: " + init.note;
        return init;
    }
    if (!ok) {
        ++frames_lost_;
        hold(lost_frames_, frame);
        state_ = TrackingState::lost;
        velocity_.reset();
        r.state = TrackingState::lost;
        r.note = sudden_drop ? "map matches dropped suddenly (" + std::to_string(r.inliers) + " of " +
                                   std::to_string(last_inliers_) + "): turning too fast?"
                             : "too few map points matched";
        last_inliers_ = 0;
        std::size_t segment_keyframes = 0;
        {
            auto lock = map_.lock();
            segment_keyframes = map_.keyframes_in_order(segment_).size();
        }
        if (segment_keyframes < options_.young_segment_keyframes) {
            r.note += "; the young map failed (" + std::to_string(segment_keyframes) +
                      " keyframes): initializing again";
            start_over(true);
        } else if (options_.new_segment_after_frames > 0 &&
                   frames_lost_ >= options_.new_segment_after_frames) {
            r.note += "; lost for " + std::to_string(frames_lost_) + " frames: starting a new map segment";
            start_over(false);
        }
        return r;
    }
    if (relocalizing_while_initializing) {
        // Back in the map: the new segment's initialization is given up.
        init_reference_.reset();
        init_frames_.clear();
        before_reference_.clear();
        r.note = "relocalized in the map";
    }
    last_inliers_ = r.inliers;
    frames_lost_ = 0;
    lost_frames_.clear();
    // The last frame before a relocalization may be seconds old: its motion to this one is no
    // frame's velocity (after a 2 s blackout it put the next frame 1.9 m ahead, where a wrong pose
    // was tracked on far points). The next frame is looked for where this one is, from this
    // one's matches: matching it against the relocalization's keyframe, metres back, instead
    // tracked two frames 2 m ahead on a foreign walk.
    if (state_ == TrackingState::ok) {
        velocity_ = frame.world_to_camera * readout_.last_as_read_pose().inverse();
        auto lock = map_.lock();
        r.inliers = readout_.correct(ctx_, map_, frame, r.inliers, options_.min_inliers);
    } else {
        velocity_ = Eigen::Isometry3d::Identity();
        readout_.restart(frame);
    }
    state_ = TrackingState::ok;
    bool make_kf = false;
    {
        auto lock = map_.lock();
        make_kf = need_keyframe(frame, r.inliers);
    }
    if (make_kf) {
        data::KeyframeId id = data::kNone;
        {
            auto lock = map_.lock();
            id = create_keyframe(frame);
        }
        r.keyframe = true;
        on_keyframe_(id);
    }
    {
        auto lock = map_.lock();
        // The reference may have been culled by local mapping.
        if (map_.keyframe(reference_kf_) == nullptr) {
            const auto order = map_.keyframes_in_order(segment_);
            reference_kf_ = order.empty() ? data::kNone : order.back();
        }
        r.reference = reference_kf_;
        if (const data::Keyframe* ref = map_.keyframe(reference_kf_)) {
            r.camera_from_reference = frame.world_to_camera * ref->world_to_camera().inverse();
        }
    }
    r.state = TrackingState::ok;
    r.sightings = sightings_of(frame);
    if (last_relocalized_ && frame.index < *last_relocalized_ + options_.confirm_relocalization_frames) {
        // Tracked, but not given: a relocalized pose found on far points can be a metre short along
        // the view and takes a few frames of tracking to settle (after a 2 s blackout on a foreign
        // walk, 1 m off, then 0.9, 0.5 and 0.2 m in the next three frames).
        r.state = TrackingState::lost;
        r.note = "relocalized; confirming the pose";
        r.sightings.clear();
    }
    {
        auto lock = map_.lock();
        if (map_.keyframes_in_order(segment_).size() < options_.young_segment_keyframes) {
            hold(young_frames_, frame);
        } else {
            young_frames_.clear();
        }
    }
    keep_as_last(std::move(frame));
    return r;
}

int Tracker::optimize_and_prune(Frame& frame) {
    return slam::optimize_and_prune(ctx_, map_, frame);
}

bool Tracker::track_with_motion_model(Frame& frame) {
    frame.world_to_camera = *velocity_ * readout_.last_as_read_pose();
    for (double radius : {15.0, 30.0}) {
        if (match_from_frame(ctx_, map_, last_, frame, radius) >= 20)
            break;
    }
    if (frame.matched() < 20)
        return false;
    return optimize_and_prune(frame) >= 10;
}

bool Tracker::track_reference_keyframe(Frame& frame) {
    const data::Keyframe* ref = map_.keyframe(reference_kf_);
    if (ref == nullptr)
        return false;
    if (match_keyframe_brute_force(*ref, frame, 0.7) < 15)
        return false;
    frame.world_to_camera = readout_.last_as_read_pose();
    return optimize_and_prune(frame) >= 10;
}

bool Tracker::relocalize(Frame& frame) {
    // Candidates: the most recent keyframes, then every fifth older one (place recognition by
    // brute-force matching; a bag-of-words index replaces this for large maps).
    std::vector<data::KeyframeId> order;
    for (data::KeyframeId id : map_.keyframes_in_order()) {
        if (!abandoned_.count(map_.keyframe(id)->segment()))
            order.push_back(id);
    }
    std::vector<data::KeyframeId> candidates;
    for (std::size_t k = order.size(); k-- > 0;) {
        if (order.size() - k <= 10 || k % 5 == 0)
            candidates.push_back(order[k]);
    }
    // PnP on 30 points; the local map must then give 50 (track()).
    if (const auto found = relocalize_against(ctx_, map_, frame, candidates, options_.min_inliers)) {
        reference_kf_ = *found;
        segment_ = map_.keyframe(*found)->segment();  // maybe an earlier segment
        return true;
    }
    return false;
}

int Tracker::track_local_map(Frame& frame) {
    const LocalMapResult r = slam::track_local_map(ctx_, map_, frame);
    if (r.reference != data::kNone)
        reference_kf_ = r.reference;
    // Recording keeps the statistics that decide which points are worth keeping.
    for (data::PointId id : r.in_view) {
        if (data::MapPoint* p = map_.point(id))
            p->increase_visible();
    }
    for (data::PointId id : r.newly_matched) {
        if (data::MapPoint* p = map_.point(id))
            p->increase_found();
    }
    return r.inliers;
}

void Tracker::keep_as_last(Frame&& frame) {
    last_ = std::move(frame);
    last_.pyramid.reset();  // shallow: stale once the next frame is extracted
}

TrackerOptions TrackerOptions::for_frame_rate(double fps) {
    TrackerOptions o;
    o.max_frames_between_keyframes = std::max(1, static_cast<int>(std::lround(1.0 * fps)));
    o.min_frames_between_keyframes = std::max(1, static_cast<int>(std::lround(0.1 * fps)));
    o.new_segment_after_frames = std::max(1, static_cast<int>(std::lround(1.0 * fps)));
    o.confirm_relocalization_frames = static_cast<std::uint64_t>(std::max(1L, std::lround(0.2 * fps)));
    return o;
}

bool Tracker::need_keyframe(const Frame& frame, int inliers) const {
    const data::Keyframe* ref = map_.keyframe(reference_kf_);
    if (ref == nullptr)
        return true;
    // No keyframe from a pose just relocalized: let tracking confirm it first (as ORB-SLAM).
    const auto spacing = static_cast<std::uint64_t>(options_.max_frames_between_keyframes);
    if (last_relocalized_ && frame.index < *last_relocalized_ + spacing &&
        map_.keyframes_in_order(segment_).size() > spacing)
        return false;
    // A young segment's points have two observations at first, whatever the rest of the map holds.
    const int min_obs = map_.keyframes_in_order(segment_).size() <= 2 ? 2 : 3;
    int ref_tracked = 0;
    for (data::PointId id : ref->points()) {
        // Provisional points are not tracked (LocalMapper::process): not counted against the frame.
        if (const data::MapPoint* p = map_.point(id);
            p != nullptr && !p->provisional() && p->observation_count() >= min_obs)
            ++ref_tracked;
    }
    const std::uint64_t since = frame.index - last_keyframe_frame_;
    const bool timeout = since >= static_cast<std::uint64_t>(options_.max_frames_between_keyframes);
    const bool accepts = mapping_accepts_();
    const bool weak = inliers < 0.9 * ref_tracked && inliers > 15;
    const bool critical = inliers < 0.5 * ref_tracked;
    const bool spaced =
        since >= static_cast<std::uint64_t>(options_.min_frames_between_keyframes) || critical;
    if (!accepts && spaced && weak && interrupt_mapping_)
        interrupt_mapping_();  // a keyframe is due: mapping's adjustment can wait
    return (timeout || (accepts && spaced)) && weak;
}

data::KeyframeId Tracker::create_keyframe(const Frame& frame) {
    data::Keyframe& kf = map_.add_keyframe(frame.index, frame.stamp, frame.features, frame.world_to_camera,
                                           ctx_.width, ctx_.height);
    kf.set_segment(segment_);
    if (!frame.row_time.empty())
        kf.set_readout_correction(frame.angular_velocity, frame.features.undistorted);
    kf.set_pyramid(kept_pyramid(frame));
    for (std::size_t i = 0; i < frame.points.size(); ++i) {
        if (frame.points[i] != data::kNone && map_.point(frame.points[i]) != nullptr)
            map_.associate(kf.id(), i, frame.points[i]);
    }
    reference_kf_ = kf.id();
    last_keyframe_frame_ = frame.index;
    return kf.id();
}

void Tracker::map_corrected(const std::map<data::KeyframeId, Eigen::Isometry3d>& old_poses) {
    auto lock = map_.lock();
    const auto old = old_poses.find(reference_kf_);
    const data::Keyframe* ref = map_.keyframe(reference_kf_);
    if (old == old_poses.end() || ref == nullptr)
        return;
    const Eigen::Isometry3d moved = old->second.inverse() * ref->world_to_camera();
    last_.world_to_camera = last_.world_to_camera * moved;
    readout_.set_last_as_read_pose(readout_.last_as_read_pose() * moved);
}

void Tracker::segment_merged(int from, int into, const Sim3& s) {
    if (segment_ != from)
        return;
    segment_ = into;
    last_.world_to_camera = carried_world_to_camera(last_.world_to_camera, s);
    readout_.set_last_as_read_pose(carried_world_to_camera(readout_.last_as_read_pose(), s));
    if (velocity_)
        velocity_->translation() *= s.scale;
}

}  // namespace blindnav::slam
