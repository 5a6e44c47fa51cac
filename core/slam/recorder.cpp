#include "core/slam/recorder.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <set>

#include "core/slam/map_maintenance.hpp"

namespace blindnav::slam {
namespace {

camera::OrbSettings doubled(camera::OrbSettings s) {
    s.n_features *= 2;
    return s;
}

TrackerOptions tracker_options(double fps, const RecorderOptions& options) {
    TrackerOptions o = TrackerOptions::for_frame_rate(fps);
    if (!options.new_segments)
        o.new_segment_after_frames = 0;
    return o;
}

}  // namespace

Recorder::Recorder(const camera::CameraSettings& settings, RecorderOptions options)
    : options_(options),
      aligning_(options.align_observations),
      extractor_(settings.orb, settings.camera),
      init_extractor_(doubled(settings.orb), settings.camera),
      mapper_(ctx_, map_, aligning_, {.sigma = options.local_eye_height_sigma}),
      loop_closer_(ctx_, map_),
      merger_(ctx_, map_),
      tracker_(
          ctx_, map_, [this](data::KeyframeId id) { on_keyframe(id); }, [this] { return accepts_keyframe(); },
          [this] { mapper_.interrupt(); }, tracker_options(settings.fps, options)) {
    ctx_ = make_slam_context(settings, extractor_);
    ctx_.aligned_sigma = options_.aligned_observation_sigma;
    ctx_.shared_view_deg = options_.shared_view_deg;
    if (!options_.sequential)
        thread_ = std::thread([this] { mapping_loop(); });
}

Recorder::~Recorder() {
    stop_.store(true);
    if (thread_.joinable())
        thread_.join();
}

bool Recorder::accepts_keyframe() const {
    // Threaded, a keyframe is taken when mapping is idle, and also while it runs its local
    // adjustment if tracking has banked the time the keyframe will cost it (FrameSlack); the
    // keyframe then cuts the adjustment short. Waiting for mapping to be idle (as ORB-SLAM's
    // monocular tracking does) let the tracker make a keyframe only every other frame on KITTI 07 at
    // its own 10 Hz (69-73 against the sequential 125), since mapping takes longer than a frame:
    // ATE 0.34-0.36 m. Taken during the adjustment: 113-138 keyframes and 0.245-0.305 m (median
    // 0.269 over 40 runs; issue 4's third note of 2026-12-20). Taken whenever tracking had a quarter of a
    // frame to spare, a 30 fps camera fell behind (the 800-frame route took 48 s for 27 s of frames,
    // against 31 s), and frames handed over as fast as taken took twice the time.
    if (options_.sequential)
        return true;
    if (queued() > 0)
        return false;
    if (options_.paced_by_mapping)  // the source waits as long as it takes
        return !busy_.load() || mapper_.adjusting();
    // Taking it costs tracking about as long as mapping last held the map.
    return !busy_.load() || (mapper_.adjusting() && slack_.has_slack(mapper_.last_locked_ms() / 1000));
}

std::size_t Recorder::queued() const {
    std::lock_guard lock(queue_mutex_);
    return queue_.size();
}

void Recorder::wait_for_mapping_to_take_up() const {
    // No lock is held here: mapping may pause tracking (a loop closure, a merge) meanwhile.
    while (queued() > 0 || (busy_.load() && !mapper_.adjusting()))
        std::this_thread::sleep_for(std::chrono::microseconds(200));
}

void Recorder::on_keyframe(data::KeyframeId id) {
    if (options_.sequential) {
        pending_.push_back(id);
        return;
    }
    slack_.spend();
    // Mapping takes a keyframe while its local adjustment runs (accepts_keyframe): that solve stops
    // after its current iteration, and the keyframe is mapped next. Asked before the keyframe is
    // queued, so that the ask is cleared when mapping starts on it and cannot cut its own
    // adjustment short.
    mapper_.interrupt();
    std::lock_guard lock(queue_mutex_);
    queue_.push_back(id);
}

void Recorder::mapping_loop() {
    for (;;) {
        busy_.store(true);
        std::optional<data::KeyframeId> id;
        {
            std::lock_guard lock(queue_mutex_);
            if (!queue_.empty()) {
                id = queue_.front();
                queue_.pop_front();
            }
        }
        if (id) {
            map_keyframe(*id);
            continue;
        }
        busy_.store(false);
        if (stop_.load())
            return;
        std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
}

void Recorder::map_keyframe(data::KeyframeId id) {
    mapper_.process(id);
    if (options_.merge_segments)
        merge_segments(id);
    if (!options_.loop_closing)
        return;
    const auto found = loop_closer_.detect(id);
    if (!found)
        return;
    std::lock_guard pause(tracking_mutex_);  // between two frames
    if (auto closure = loop_closer_.close(*found)) {
        tracker_.map_corrected(closure->old_poses);
        loops_.fetch_add(1);
    }
}

void Recorder::merge_segments(data::KeyframeId id) {
    {
        // Most recordings have one segment: nothing to merge, and tracking is not paused to ask.
        auto lock = map_.lock();
        const auto order = map_.keyframes_in_order();
        if (order.empty() ||
            map_.keyframes_in_order(map_.keyframe(order.front())->segment()).size() == order.size())
            return;
    }
    std::set<int> abandoned;
    {
        std::lock_guard pause(tracking_mutex_);
        abandoned = tracker_.abandoned_segments();
    }
    const auto found = merger_.detect(id, abandoned);
    if (!found)
        return;
    std::lock_guard pause(tracking_mutex_);  // between two frames
    if (!merger_.merge(*found))
        return;
    tracker_.segment_merged(found->from_segment, found->into_segment, found->correction);
    // Frames tracked in the moved segment: their poses relative to its keyframes take its new scale.
    for (FrameRecord& f : frames_) {
        if (f.segment != found->from_segment)
            continue;
        f.segment = found->into_segment;
        f.camera_from_reference.translation() *= found->correction.scale;
        f.world_to_camera = carried_world_to_camera(f.world_to_camera, found->correction);
    }
    merges_.fetch_add(1);
}

void Recorder::settle_segments() {
    std::map<int, std::size_t> sizes;
    for (data::KeyframeId id : map_.keyframes_in_order())
        ++sizes[map_.keyframe(id)->segment()];
    const std::set<int>& abandoned = tracker_.abandoned_segments();
    std::map<int, std::pair<double, double>> spans;  // first and last tracked frame of each segment
    for (const FrameRecord& f : frames_) {
        if (f.state != TrackingState::ok)
            continue;
        auto [it, fresh] = spans.try_emplace(f.segment, f.stamp.seconds(), f.stamp.seconds());
        it->second.first = std::min(it->second.first, f.stamp.seconds());
        it->second.second = std::max(it->second.second, f.stamp.seconds());
    }
    auto long_enough = [&](int segment) {
        const auto it = spans.find(segment);
        return it != spans.end() && it->second.second - it->second.first >= options_.min_unjoined_seconds;
    };
    int largest = -1;
    std::size_t most = 0;
    for (const auto& [segment, n] : sizes) {
        if (!abandoned.count(segment) && n > most) {
            most = n;
            largest = segment;
        }
    }
    segments_.abandoned = static_cast<int>(abandoned.size());
    segments_.largest = std::max(largest, 0);
    std::set<int> dropped;
    for (const auto& [segment, n] : sizes) {
        if (segment == largest)
            continue;
        if (abandoned.count(segment) == 0 && options_.keep_unjoined_segments && long_enough(segment)) {
            ++segments_.unjoined;
            continue;
        }
        if (!abandoned.count(segment))
            ++segments_.dropped;
        dropped.insert(segment);
        map_.erase_segment(segment);
    }
    for (FrameRecord& f : frames_) {
        if (f.state != TrackingState::ok || !dropped.count(f.segment))
            continue;
        const bool young = abandoned.count(f.segment) > 0;
        f.state = TrackingState::lost;
        f.note = young ? "its young map failed and was dropped"
                 : options_.keep_unjoined_segments && !long_enough(f.segment)
                     ? "its map segment was too short to keep"
                     : "its map segment was never joined to the route";
        f.sightings.clear();
        if (!young)
            ++segments_.frames_dropped;
    }
    segments_.started = tracker_.segments_started();
    segments_.merged = merges_.load();
}

void Recorder::finish() {
    if (!options_.sequential) {
        while (queued() > 0 || busy_.load())
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    {
        auto lock = map_.lock();
        settle_segments();
        mapper_.release_views();
        // One Ceres thread: on the 810-frame route's final map two threads took 6.0-6.1 s
        // against 4.9-5.0 s for one (2 runs each, same map).
        if (options_.final_global_bundle_adjustment) {
            // Each segment in its own coordinates; the largest one's choice is reported.
            std::set<int> segments;
            for (data::KeyframeId id : map_.keyframes_in_order())
                segments.insert(map_.keyframe(id)->segment());
            const bool several = segments.size() > 1;
            double seconds = 0;
            for (int segment : segments) {
                const FinalAdjustment done =
                    final_bundle_adjustment(ctx_, map_,
                                            {.candidate_sigma = options_.final_candidate_aligned_sigma,
                                             .default_margin = options_.final_candidate_margin,
                                             .segment = several ? segment : -1,
                                             .eye_height_sigma = options_.final_eye_height_sigma});
                seconds += done.seconds;
                if (segment == segments_.largest || !several)
                    final_adjustment_ = done;
            }
            final_adjustment_.seconds = seconds;
        }
        refine_frame_poses();
    }
}

void Recorder::refine_frame_poses() {
    // As many points as tracking needs, and half of those the frame was tracked on: a frame whose
    // points were mostly culled since keeps its tracked pose.
    const int min_inliers = TrackerOptions{}.min_inliers;
    for (FrameRecord& f : frames_) {
        std::vector<PointSighting> sightings;
        sightings.swap(f.sightings);  // dropped either way
        if (sightings.empty())        // not tracked, a keyframe's own, or refinement off (process())
            continue;
        const std::optional<Eigen::Isometry3d> reference = map_.keyframe_pose(f.reference);
        if (!reference)
            continue;
        const int needed = std::max(min_inliers, static_cast<int>(sightings.size() / 2));
        if (const auto pose =
                refine_frame_pose(ctx_, map_, sightings, f.camera_from_reference * *reference, needed)) {
            f.camera_from_reference = *pose * reference->inverse();
            f.refined = true;
        }
    }
}

const FrameRecord& Recorder::process(const cv::Mat& grey, Timestamp stamp) {
    if (options_.paced_by_mapping && !options_.sequential)
        wait_for_mapping_to_take_up();
    const auto start = std::chrono::steady_clock::now();
    slack_.started(start, stamp);
    Frame frame;
    frame.index = next_index_++;
    frame.stamp = stamp;
    feature::OrbExtractor& extractor =
        tracker_.state() == TrackingState::initializing ? init_extractor_ : extractor_;
    extractor.extract(grey, frame.features);
    if (aligning_) {
        // Headers only: the tracker copies the levels of the frames it keeps (keyframes).
        auto levels = std::make_shared<std::vector<cv::Mat>>();
        for (int l = 0; l < extractor.levels(); ++l)
            levels->push_back(extractor.level_image(l));
        frame.pyramid = std::move(levels);
    }
    index_features(ctx_, frame);
    const auto extracted = std::chrono::steady_clock::now();
    std::unique_lock tracking(tracking_mutex_);
    TrackResult r = tracker_.track(std::move(frame));
    FrameRecord rec;
    rec.index = next_index_ - 1;
    rec.stamp = stamp;
    rec.state = r.state;
    rec.reference = r.reference;
    rec.camera_from_reference = r.camera_from_reference;
    rec.inliers = r.inliers;
    rec.note = r.note;
    rec.keyframe = r.keyframe;
    rec.segment = tracker_.segment();
    if (!r.keyframe && options_.refine_frame_poses)
        rec.sightings = std::move(r.sightings);  // 24 bytes per matched point, until finish()
    if (r.state == TrackingState::ok) {
        auto lock = map_.lock();
        if (const data::Keyframe* ref = map_.keyframe(r.reference)) {
            rec.world_to_camera = r.camera_from_reference * ref->world_to_camera();
        }
    }
    rec.extract_ms = std::chrono::duration<double, std::milli>(extracted - start).count();
    rec.track_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    frames_.push_back(rec);
    // Under the tracking lock still: a merge (mapping thread) rescales the frames of a segment.
    for (const auto& b : r.backfilled) {
        for (FrameRecord& f : frames_) {
            if (f.index != b.index)
                continue;
            f.state = TrackingState::ok;
            f.reference = b.reference;
            f.camera_from_reference = b.camera_from_reference;
            f.note = "localized after initialization";
            f.backfilled = true;
            f.segment = rec.segment;
            if (options_.refine_frame_poses)
                f.sightings = b.sightings;
        }
    }
    tracking.unlock();
    for (data::KeyframeId id : pending_)
        map_keyframe(id);
    pending_.clear();
    slack_.finished(std::chrono::steady_clock::now());
    return frames_.back();
}

std::size_t Recorder::refined_frames() const {
    return static_cast<std::size_t>(
        std::count_if(frames_.begin(), frames_.end(), [](const FrameRecord& f) { return f.refined; }));
}

std::vector<std::pair<Timestamp, Eigen::Isometry3d>> Recorder::trajectory(int segment) const {
    auto lock = map_.lock();
    std::vector<std::pair<Timestamp, Eigen::Isometry3d>> out;
    for (const FrameRecord& f : frames_) {
        if (f.state != TrackingState::ok || (segment >= 0 && f.segment != segment))
            continue;
        // Through the reference's final pose, or its anchor's if it was culled (Map::retire_keyframe).
        const std::optional<Eigen::Isometry3d> ref = map_.keyframe_pose(f.reference);
        const Eigen::Isometry3d tcw = ref ? f.camera_from_reference * *ref : f.world_to_camera;
        out.emplace_back(f.stamp, tcw.inverse());
    }
    return out;
}

std::vector<std::pair<Timestamp, Eigen::Isometry3d>> Recorder::keyframe_trajectory() const {
    auto lock = map_.lock();
    std::vector<std::pair<Timestamp, Eigen::Isometry3d>> out;
    for (data::KeyframeId id : map_.keyframes_in_order()) {
        const data::Keyframe* kf = map_.keyframe(id);
        out.emplace_back(kf->stamp(), kf->camera_to_world());
    }
    return out;
}

}  // namespace blindnav::slam
