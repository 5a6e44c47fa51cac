#pragma once
// Frame-to-map tracking, ORB-SLAM's way: a constant-velocity prediction matched against the last
// frame, falling back to the reference keyframe, then refined against the local map with a robust
// pose-only optimization; decides when a frame becomes a keyframe; relocalizes when lost, and
// when that fails for a second starts a new map segment (TrackerOptions::new_segment_after_frames).
// tracker.cpp tracks; tracker_start.cpp makes the first map of a segment and localizes the frames
// seen before it.

#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>

#include "core/common/sim3.hpp"
#include "core/data/map.hpp"
#include "core/slam/frame.hpp"
#include "core/slam/frame_refinement.hpp"
#include "core/slam/readout_correction.hpp"
#include "core/slam/slam_context.hpp"

namespace blindnav::slam {

enum class TrackingState { initializing, ok, lost };
const char* to_string(TrackingState state);

struct TrackResult {
    TrackingState state = TrackingState::initializing;
    int inliers = 0;        // map points the pose rests on
    bool keyframe = false;  // the frame became a keyframe
    data::KeyframeId reference = data::kNone;
    Eigen::Isometry3d camera_from_reference = Eigen::Isometry3d::Identity();  // valid when ok
    std::string note;                      // why initializing/lost, for people
    std::vector<PointSighting> sightings;  // the points the pose rests on (when ok)
    // Frames seen while initializing (the first keyframe's own frame included), localized once the
    // first map exists (record mode only).
    struct Backfilled {
        std::uint64_t index;
        data::KeyframeId reference;
        Eigen::Isometry3d camera_from_reference;
        std::vector<PointSighting> sightings = {};  // the points its pose rests on (solved again at the end)
    };
    std::vector<Backfilled> backfilled;
};

struct TrackerOptions {
    int max_frames_between_keyframes = 30;  // one per second at 30 fps at least
    int min_frames_between_keyframes = 3;   // unless tracking is about to fail
    // The spacing above for a camera at `fps`: at most 1 s and at least 0.1 s between keyframes
    // (1 frame at least). Counting frames alone starved a 10 Hz camera of keyframes: on KITTI at
    // 3 frames apart the map had 50 keyframes and an ATE of 0.336 m, at 1 frame 125 and 0.283 m.
    static TrackerOptions for_frame_rate(double fps);
    int min_inliers = 30;
    int min_inliers_after_relocalization = 50;  // for the first max_frames_between_keyframes
    // The frames from a relocalization on (it included) are tracked but reported lost, with no
    // pose, until its pose has settled: 0.2 s (for_frame_rate).
    std::uint64_t confirm_relocalization_frames = 6;
    // A frame keeping less than this share of the last frame's map matches (and fewer than
    // sudden_drop_below) is lost, not tracked: a fast head turn leaves the motion model a few
    // dozen chance matches that agree with the old pose (measured: 59 against several hundred, 25 deg off).
    double sudden_drop_share = 0.25;
    int sudden_drop_below = 150;
    // Lost this many frames in a row (1 s at the camera's rate: for_frame_rate), a recording starts
    // a new map segment from a fresh initialization and keeps mapping the walk; MapMerger joins it
    // to the earlier ones when it sees their places. Relocalization in the map is tried on every
    // frame meanwhile, and while the new segment initializes. 0: never (stay lost).
    int new_segment_after_frames = 30;
    // A segment lost before it has this many keyframes failed young (a map initialized on a bad
    // pair, or a view that changed at once): it is abandoned and initialization starts again at
    // once, as ORB-SLAM3 resets a map lost with few keyframes.
    std::size_t young_segment_keyframes = 6;
};

class Tracker {
  public:
    // `on_keyframe` receives each new keyframe (local mapping); `mapping_accepts` says whether it can
    // take one now; `interrupt_mapping` asks it to finish soon, because a keyframe is wanted.
    Tracker(const SlamContext& context, data::Map& map, std::function<void(data::KeyframeId)> on_keyframe,
            std::function<bool()> mapping_accepts, std::function<void()> interrupt_mapping,
            TrackerOptions options = {});

    TrackResult track(Frame frame);
    TrackingState state() const { return state_; }
    // The segment new keyframes go to, and the segments given up as failed young (their keyframes
    // stay in the map until the recording ends, unused).
    int segment() const { return segment_; }
    const std::set<int>& abandoned_segments() const { return abandoned_; }
    int segments_started() const { return next_segment_; }  // numbered from 0
    // Segment `from` was carried into segment `into` by `s` (MapMerger): what the tracker holds in
    // the old coordinates follows. Call with tracking paused.
    void segment_merged(int from, int into, const Sim3& s);
    // Keyframes moved (loop closing); `old_poses` are their world-to-camera poses before. The last
    // frame's pose is carried along with its reference keyframe.
    void map_corrected(const std::map<data::KeyframeId, Eigen::Isometry3d>& old_poses);

  private:
    TrackResult initialize(Frame& frame);
    void start_over(bool abandon_current);  // a new segment from a fresh initialization
    bool has_live_map() const;
    void backfill(TrackResult& result, data::KeyframeId first, data::KeyframeId second,
                  std::uint64_t second_index);
    // Whether the initialization's reference was read turning fast and this frame turns far slower.
    bool turned_slower_than_reference(const Frame& frame) const;
    // Keeps the initialization's reference and the frames after it among the frames before the
    // reference (before_reference_), as a new reference replaces it.
    void retire_reference();
    // A rolling shutter's frame corrected for the rate of turn since the last frame seen while
    // initializing (no map to track against yet).
    void correct_while_initializing(Frame& frame);
    void backtrack(TrackResult& result, data::KeyframeId first, data::KeyframeId second);
    // Matches the points of the first two keyframes into `frame` from its pose (within `radius`
    // pixels at level 0) and refines the pose; returns the inliers.
    int localize_in_first_map(Frame& frame, const data::Keyframe& k1, const data::Keyframe& k2,
                              double radius);
    // Appends a frame kept for later (its shallow pyramid dropped), the oldest dropped beyond
    // kMaxHeldFrames.
    static void hold(std::deque<Frame>& frames, Frame frame);
    bool track_with_motion_model(Frame& frame);
    bool track_reference_keyframe(Frame& frame);
    bool relocalize(Frame& frame);
    int track_local_map(Frame& frame);
    int optimize_and_prune(Frame& frame);
    void keep_as_last(Frame&& frame);
    bool need_keyframe(const Frame& frame, int inliers) const;
    data::KeyframeId create_keyframe(const Frame& frame);

    // Frames held without a pose for later (backfill, backtrack): the older ones are left without
    // a pose rather than held without bound (about 0.1 MB each; a helper standing still keeps the
    // initialization's reference).
    static constexpr std::size_t kMaxHeldFrames = 300;

    const SlamContext& ctx_;
    data::Map& map_;
    std::function<void(data::KeyframeId)> on_keyframe_;
    std::function<bool()> mapping_accepts_;
    std::function<void()> interrupt_mapping_;
    TrackerOptions options_;

    TrackingState state_ = TrackingState::initializing;
    std::optional<Frame> init_reference_;
    std::vector<Eigen::Vector2d> init_search_centres_;  // where each reference feature was last matched
    std::deque<Frame> init_frames_;                     // frames after the reference, for backfilling
    std::deque<Frame> before_reference_;  // earlier frames of the initialization, newest last (backtrack)
    std::deque<Frame> young_frames_;      // the frames tracked while the segment is young, newest last
    std::deque<Frame> lost_frames_;       // the frames lost since the last tracked one, newest last
    std::optional<Frame> init_previous_;  // the last frame seen while initializing (rolling shutter)
    std::deque<Eigen::Vector3d> init_rates_;
    Frame last_;
    // A rolling shutter's correction; its last pose as read (last_'s for a global shutter) is
    // what the motion model predicts from.
    ReadoutCorrection readout_;
    std::optional<Eigen::Isometry3d> velocity_;  // last-to-current motion (world-to-camera)
    data::KeyframeId reference_kf_ = data::kNone;
    std::uint64_t last_keyframe_frame_ = 0;
    int last_inliers_ = 0;  // of the last tracked frame
    int frames_lost_ = 0;
    std::optional<std::uint64_t> last_relocalized_;  // frame index
    int segment_ = 0, next_segment_ = 1;
    std::set<int> abandoned_;
};

}  // namespace blindnav::slam
