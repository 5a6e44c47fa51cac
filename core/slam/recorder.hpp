#pragma once
// Record mode: runs feature extraction, tracking, local mapping and loop closing over a camera
// sequence and leaves the route map behind. Mapping and loop closing run in their own thread (one
// after the other on each keyframe: a loop correction must not race a local bundle adjustment), or,
// with `sequential`, in the calling thread right after each keyframe (repeatable results for tests).

#include <atomic>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "core/camera/camera_settings.hpp"
#include "core/data/map.hpp"
#include "core/feature/orb_extractor.hpp"
#include "core/slam/final_adjustment.hpp"
#include "core/slam/frame_refinement.hpp"
#include "core/slam/frame_slack.hpp"
#include "core/slam/local_mapper.hpp"
#include "core/slam/loop_closer.hpp"
#include "core/slam/map_merger.hpp"
#include "core/slam/slam_context.hpp"
#include "core/slam/tracker.hpp"

namespace blindnav::slam {

struct RecorderOptions {
    bool sequential = false;
    bool final_global_bundle_adjustment = true;  // once, when the recording ends
    // Closes a loop when the walk comes back to a mapped place with a view it had (a helper
    // recording a loop walks on past the start; see LoopCloser).
    bool loop_closing = true;
    // Aligns keyframe observations to earlier views of their points (ObservationAligner): on the
    // synthetic turning routes it halves the drift. Needs a camera without distortion (keypoints
    // and image pixels must be the same); ignored otherwise.
    bool align_observations = true;
    // Pixel sigma of an aligned observation in adjustments, relative to a detected corner's. At 1
    // (the default) both weigh the same. Issue 4's note of 2026-12-18: the two data sets pull
    // opposite ways. On the synthetic routes 0.2 brings every run under 0.15 % (the truth shows
    // aligned observations within 0.2 px); on KITTI 07 it costs 0.283 -> 0.38 m, while 2.5 gives
    // 0.21 m (and U, square and L seeds 1-3 0.17-0.55 %). Kept as a knob for that research. The
    // KITTI gain is not noise (five runs with nudged ORB settings: 0.28-0.31 m at 1, 0.19-0.22 at
    // 2.5). What misleads KITTI is the part of real tracks along their own image motion, in the
    // order they run (tracks come out shorter than the true motion, most in the turns; plain LK
    // tracks on the raw images show it too); the synthetic routes need that same part weighed
    // tightly (issue 4's third and fourth notes of 2026-12-18; see aligned_error_model.hpp).
    double aligned_observation_sigma = 1.0;
    // Observations of a point from directions within this many degrees of each other share one
    // observation's weight in adjustments (SlamContext::shared_view_deg; 0 = off). On since
    // 2026-12-22, at 2: KITTI 07 sequential 0.288 -> 0.240 m (ORB settings nudged to 1900 / 2100 /
    // 2200 features: 0.311 / 0.281 / 0.299 -> 0.252 / 0.301 / 0.219), threaded at its own pace
    // 0.285-0.300 -> 0.233-0.246 m (3 runs each; 0.233-0.250 over 6 with another run beside it);
    // the synthetic routes over seeds 1-6 (30 runs): 6 over the 0.15 % bar -> 3, route means
    // straight 0.033 -> 0.044 %, L 0.092 -> 0.098, U 0.165 -> 0.149, square 0.119 -> 0.115, zigzag
    // 0.041 -> 0.062; the square walked past its start closes 13 -> 16 mm apart (the bar
    // is 20). At 3 (issue 4's third note of 2026-12-18, and again here: U, square, L seeds 1-3
    // mean 0.121 -> 0.137 %, 4 of 9 over the bar) the synthetic routes and that loop get worse.
    double shared_view_deg = 2.0;
    // The final adjustment is also solved with aligned observations at this sigma, and the map
    // keeps whichever solution leaves the floor more level (final_adjustment.hpp; 0 = off). Over
    // U, square and L seeds 1-3 with grey jitters 0-2 (27 runs, 2026-12-21) the floor chose it 25
    // times; route medians U .231 -> .144 %, square .207 -> .105 %, L .111 -> .083 %. On KITTI 07
    // it keeps 1 (0.283 m, unchanged): forced, the tight solution gives 0.348 m. 0.05 since
    // 2026-12-22 (views shared, `eval routes` on all five routes, seeds 1-6): 30 of 30 runs under
    // the 0.15 % bar, against 27 at 0.2; U, square and L seeds 1-4 mean 0.126 % at 0.2, 0.101 at
    // 0.1, 0.085 at 0.05, 0.080 at 0.02, 0.151 at 0.35 (the floor chose the candidate in 12 of 12
    // at 0.05, 11 of 12 at 0.1).
    // KITTI 07 still keeps 1 (the floor is measured under one solution only).
    double final_candidate_aligned_sigma = 0.05;
    // The final adjustment keeps the default weight only when the candidate's floor drifts more
    // than this many times the default's. Why (2026-12-22): threaded at the camera's rate, square
    // seed 2 makes 54-58 keyframes in some runs instead of 68-73; then the floor drifted 0.64-0.88 %
    // under the default weight against 0.99-1.05 % under the candidate, the default was kept, and
    // the map was 0.27-0.32 % off the truth, where the candidate gives 0.14-0.16 % (forced, 6
    // runs). Sequential over the five routes, seeds 1-6: 30 of 30 under the bar as before, mean
    // 0.068 -> 0.067 %, worst 0.137 -> 0.126 % (the default is kept on straight seeds 4 and 5,
    // 0.40 / 0.72 % and 0.77 / 1.17 %). Where the tight weights were wrong (KITTI 07, 2026-12-21)
    // they doubled the floor's drift (0.76 -> 1.65 %); today its floor is measured under the
    // default only, which it keeps (0.2405 m, unchanged).
    double final_candidate_margin = 1.5;
    // The final adjustment holds each keyframe at one shared height over the floor beneath it, at
    // this sigma (a share of the height; slam/eye_height.hpp says why); 0 = off.
    double final_eye_height_sigma = 0.02;
    // Each local adjustment while recording holds its keyframes at the height the route had before
    // it, at this sigma (slam/local_eye_height.hpp says why); 0 = off. Off: at 0.02 (2026-12-25,
    // sequential) the realistic preset seeds 1-4 gain (mean 0.62 -> 0.52 %; square 2 3.06 -> 0.67)
    // but U 4 and zigzag 2 lose (0.36 -> 0.60, 2.99 -> 3.59), the clean preset's square 3 goes over
    // its bar (0.099 -> 0.265 %) and KITTI 07 0.2406 -> 0.2461 m (docs/measurements.md).
    double local_eye_height_sigma = 0.0;
    // When the recording ends, each tracked frame's pose is solved again against the final map
    // (frame_refinement.hpp) instead of riding on its reference keyframe as tracked.
    bool refine_frame_poses = true;
    // The frames come from a source without a clock (a replay handed over as fast as it is taken):
    // before each frame, tracking waits until mapping has taken up the last keyframe (its points
    // triangulated and fused; its local adjustment may still run), and a keyframe is taken whenever
    // mapping is idle or adjusting, as if the source always left the time (FrameSlack). Without it
    // such a replay outruns mapping by as much as the machine's load takes from mapping: the
    // daemon's replay of the clean L route seed 3 lost tracking at its corner in 2 of 7 runs (a gap
    // in the map), where the CLI's own replay, with one thread less beside it, kept it in 6 of 6.
    // Threaded only; a camera (and --real-time) leaves it off.
    bool paced_by_mapping = false;
    // Lost for good, the recording goes on in a new map segment, joined to the earlier ones when
    // their places are seen again (TrackerOptions::new_segment_after_frames, MapMerger).
    bool new_segments = true;
    bool merge_segments = true;
    // Segments that never joined the route are kept, each in its own coordinates, and the saved
    // map has a gap between them (session::route_plan); false keeps only the largest, as before
    // the map file could hold them (the frames of the others lose their pose).
    bool keep_unjoined_segments = true;
    // A segment kept apart must span at least this long of the walk (its first to its last tracked
    // frame): a shorter part (about a metre) is too short to guide along, and is what a map made
    // while the helper turned on the spot becomes (a rolling shutter's skew can pass for parallax;
    // lost within the turn after 0.4-0.6 s on the realistic preset's U seed 2 and square seed 1,
    // where the end of U seed 2, 1.8 s, is a part worth keeping). It is dropped with its frames' poses.
    double min_unjoined_seconds = 1.0;
};

// What became of the recording's map segments (valid after finish()).
struct SegmentReport {
    int started = 1;    // segments initialized (the first included)
    int merged = 0;     // joined to an earlier one
    int abandoned = 0;  // failed young: lost within their first keyframes
    // Never joined, kept apart in the map (RecorderOptions::keep_unjoined_segments): the route
    // has a gap before each.
    int unjoined = 0;
    // Never joined and dropped (keep_unjoined_segments off, or shorter than min_unjoined_seconds):
    // the frames of those lose their pose.
    int dropped = 0;
    std::size_t frames_dropped = 0;
    // The segment with the most keyframes (its coordinates are the map's, when it has several).
    int largest = 0;
};

struct FrameRecord {
    std::uint64_t index = 0;
    Timestamp stamp;
    TrackingState state = TrackingState::initializing;
    data::KeyframeId reference = data::kNone;
    Eigen::Isometry3d camera_from_reference = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d world_to_camera = Eigen::Isometry3d::Identity();  // at tracking time
    int inliers = 0;
    std::string note;  // why initializing or lost
    // Seen while initializing and tracked only once the first map existed (the first keyframe's
    // frame among them): the live result was `initializing`.
    bool backfilled = false;
    double extract_ms = 0;  // feature extraction
    double track_ms = 0;    // extraction + tracking (mapping excluded)
    bool keyframe = false;  // the frame became a keyframe (its pose is the keyframe's)
    bool refined = false;   // its pose was solved again against the final map (finish())
    int segment = 0;        // the map segment it was tracked in (Keyframe::segment)
    // Kept for the refinement until finish(), then dropped.
    std::vector<PointSighting> sightings;
};

class Recorder {
  public:
    Recorder(const camera::CameraSettings& settings, RecorderOptions options = {});
    ~Recorder();
    Recorder(const Recorder&) = delete;
    Recorder& operator=(const Recorder&) = delete;

    // Processes one grey image (the camera's size). Returns the frame's tracking result.
    const FrameRecord& process(const cv::Mat& grey, Timestamp stamp);
    // Waits for mapping to finish the queued keyframes, then refines the whole map once.
    void finish();

    const data::Map& map() const { return map_; }
    data::Map& map() { return map_; }
    const std::vector<FrameRecord>& frames() const { return frames_; }
    const LocalMapperStats& mapping_stats() const { return mapper_.stats(); }
    // Frames whose pose was solved again against the final map (valid after finish()).
    std::size_t refined_frames() const;
    int loops() const { return loops_.load(); }
    int merges() const { return merges_.load(); }
    const SegmentReport& segments() const { return segments_; }
    // What the final adjustment chose (valid after finish()).
    const FinalAdjustment& final_adjustment() const { return final_adjustment_; }
    const SlamContext& context() const { return ctx_; }
    // Camera-to-world pose of every tracked frame, through its reference keyframe's final pose;
    // of the frames of one map segment only when `segment` is not -1 (segments that never met
    // have coordinates of their own: SegmentReport).
    std::vector<std::pair<Timestamp, Eigen::Isometry3d>> trajectory(int segment = -1) const;
    std::vector<std::pair<Timestamp, Eigen::Isometry3d>> keyframe_trajectory() const;

  private:
    void on_keyframe(data::KeyframeId id);
    void mapping_loop();
    void map_keyframe(data::KeyframeId id);  // local mapping, then loop closing
    std::size_t queued() const;
    void wait_for_mapping_to_take_up() const;  // paced_by_mapping, before a frame
    bool accepts_keyframe() const;             // whether mapping can take a keyframe now
    void refine_frame_poses();                 // finish(), with the map lock held
    void merge_segments(data::KeyframeId id);  // mapping, after the keyframe is mapped
    void settle_segments();                    // finish(): young failed segments (and maybe unjoined) dropped

    SlamContext ctx_;
    RecorderOptions options_;
    bool aligning_;  // options_.align_observations
    data::Map map_;
    feature::OrbExtractor extractor_;
    feature::OrbExtractor init_extractor_;  // twice the features, until the map exists (as ORB-SLAM)
    LocalMapper mapper_;
    LoopCloser loop_closer_;
    MapMerger merger_;
    Tracker tracker_;
    // Held while a frame is tracked; a loop correction takes it, so that keyframes move between two
    // frames and the tracker is re-anchored before the next.
    std::mutex tracking_mutex_;
    std::atomic<int> loops_{0};
    std::atomic<int> merges_{0};
    SegmentReport segments_;
    std::vector<FrameRecord> frames_;
    std::vector<data::KeyframeId> pending_;  // sequential mode: mapped after the frame is timed
    std::uint64_t next_index_ = 0;
    FrameSlack slack_;  // whether the caller leaves tracking time between frames
    FinalAdjustment final_adjustment_;

    // Keyframe ids waiting for mapping (a few at most: see accepts_keyframe; only the timeout in
    // Tracker::need_keyframe makes one while another waits). A mutex-guarded queue rather than a
    // ring: pushing must never wait, since the mapping thread may itself be waiting for the tracker
    // to finish its frame.
    mutable std::mutex queue_mutex_;
    std::deque<data::KeyframeId> queue_;
    std::atomic<bool> busy_{false}, stop_{false};
    std::thread thread_;
};

}  // namespace blindnav::slam
