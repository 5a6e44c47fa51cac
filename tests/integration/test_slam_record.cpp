// Record-mode SLAM against exact ground truth: the synthetic routes (rendered in memory), the real
// KITTI 07 sequence (skipped with a message when ../shared is absent), and hard inputs.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <optional>
#include <thread>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/eval/trajectory_error.hpp"
#include "core/io/image_sequence.hpp"
#include "core/io/trajectory_io.hpp"
#include "core/mapfile/map_file.hpp"
#include "core/sim/route.hpp"
#include "core/sim/simulation.hpp"
#include "core/slam/recorder.hpp"
#include "tests/support/recorded_route.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav {
namespace {

io::Trajectory to_trajectory(const std::vector<std::pair<Timestamp, Eigen::Isometry3d>>& poses) {
    io::Trajectory t;
    for (const auto& [stamp, pose] : poses)
        t.push_back({stamp.seconds(), pose});
    return t;
}

struct RecordRun {
    std::size_t frames = 0, tracked = 0;
    long first_ok = -1;  // the frame that initialized the map (frames before it are backfilled)
    std::size_t tracked_after_init = 0, frames_after_init = 0;
    double ate_rmse = 0;
    double length_m = 0;
    std::size_t keyframes = 0;
    camera::CameraSettings settings;
    Sim3 map_to_world;  // the ATE's alignment
};

RecordRun summarize(const slam::Recorder& rec, const io::Trajectory& gt) {
    RecordRun r;
    r.frames = rec.frames().size();
    for (const auto& f : rec.frames()) {
        const bool ok = f.state == slam::TrackingState::ok;
        if (ok && !f.backfilled && r.first_ok < 0)
            r.first_ok = static_cast<long>(f.index);
        if (ok)
            ++r.tracked;
        if (r.first_ok >= 0) {
            ++r.frames_after_init;
            if (ok)
                ++r.tracked_after_init;
        }
    }
    const auto ate = eval::absolute_trajectory_error(gt, to_trajectory(rec.trajectory()), {});
    r.ate_rmse = ate.stats.rmse;
    r.map_to_world = ate.alignment;
    r.keyframes = rec.map().keyframe_count();
    return r;
}

// For a run whose error is far over its bar: what a rare failure in CI needs to be told apart
// (a map broken as a whole, or frames placed wrongly on a good map; a loop closed or not).
void describe_broken_run(const slam::Recorder& rec, const io::Trajectory& gt) {
    const slam::FinalAdjustment& fa = rec.final_adjustment();
    const auto frames = eval::absolute_trajectory_error(gt, to_trajectory(rec.trajectory()), {});
    const auto keyframes = eval::absolute_trajectory_error(gt, to_trajectory(rec.keyframe_trajectory()), {});
    std::cerr << "  loops " << rec.loops() << ", final adjustment at sigma " << fa.aligned_sigma
              << ", keyframe ATE " << keyframes.stats.rmse << " m (frames " << frames.stats.rmse << " m)\n";
    std::vector<std::size_t> order(frames.errors.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return frames.errors[a] > frames.errors[b]; });
    std::vector<const slam::FrameRecord*> tracked;
    for (const slam::FrameRecord& f : rec.frames())
        if (f.state == slam::TrackingState::ok)
            tracked.push_back(&f);
    for (std::size_t k = 0; k < std::min<std::size_t>(8, order.size()); ++k) {
        const std::size_t i = order[k];
        const std::size_t est = frames.pairs[i].est;
        const slam::FrameRecord* f = est < tracked.size() ? tracked[est] : nullptr;
        std::cerr << "  error " << frames.errors[i] << " m at t " << gt[frames.pairs[i].gt].t;
        if (f != nullptr)
            std::cerr << ": frame " << f->index << ", reference keyframe " << f->reference
                      << (rec.map().keyframe(f->reference) != nullptr ? "" : " (culled)") << ", "
                      << f->inliers << " inliers";
        std::cerr << "\n";
    }
}

RecordRun record_spec(const sim::SceneSpec& spec, const slam::RecorderOptions& options,
                      std::unique_ptr<slam::Recorder>* keep = nullptr, io::Trajectory* truth = nullptr) {
    sim::Simulation simulation(spec, {}, sim::load_photos(test::shared_path("photos").string()));
    io::Trajectory gt;
    auto rec = test::record_pass(simulation, options, &gt);
    RecordRun r = summarize(*rec, gt);
    r.settings = test::camera_settings(simulation);
    r.length_m = simulation.recorded_path().length();
    if (keep != nullptr)
        *keep = std::move(rec);
    if (truth != nullptr)
        *truth = std::move(gt);
    return r;
}

RecordRun record_route(const std::string& route, bool sequential,
                       std::unique_ptr<slam::Recorder>* keep = nullptr) {
    return record_spec(test::route_scene(route), slam::RecorderOptions{.sequential = sequential}, keep);
}

struct RouteBar {
    const char* route;
    double max_ate_share;  // ATE RMSE / route length
};
class SyntheticRoute : public ::testing::TestWithParam<RouteBar> {};

// The bar is 0.15 % of the route length. Over seeds 1-6 (`blindnav eval routes`, supersampled
// scenes, observations aligned to earlier views, 2026-12-17) straight (median 0.039 %, worst 0.050 %)
// and zigzag (0.056 %, 0.094 %) meet it; L (0.156 %, 0.250 %), U (0.29 %, 0.50 %) and the square
// loop (0.147 %, 0.296 %) do not on every seed. Since the final adjustment lets the floor choose the
// weight of aligned observations (slam/final_adjustment.hpp, 2026-12-21; seeds 1-3 x grey jitters
// 0-2), the medians are U 0.144 %, square 0.105 %, L 0.083 %, with 6 of 27 runs still over the bar
// (U up to 0.235 %, square up to 0.273 %). Since alike views share their weight
// (RecorderOptions::shared_view_deg, 2026-12-22; seeds 1-6, all five routes): 3 of 30 runs over the
// bar (L 0.154 %, U 0.186 and 0.225 %), against 6 of 30 without; and since the final candidate is
// 0.05 (RecorderOptions::final_candidate_aligned_sigma), 0 of 30 (worst U 0.137 %, square 0.140 %).
// Seed 3, here, measures L 0.069 %, U 0.137 %, square 0.091 %: all held at the 0.15 %.
// The square cannot be closed as rendered: its walk ends where it began but facing 90 degrees
// away, so no view of the end shares anything with the start (measured: 60-70 descriptor pairs,
// none geometrically consistent).
INSTANTIATE_TEST_SUITE_P(Routes, SyntheticRoute,
                         ::testing::Values(RouteBar{"straight", 0.0015}, RouteBar{"L", 0.0015},
                                           RouteBar{"zigzag", 0.0015}, RouteBar{"U", 0.0015},
                                           RouteBar{"square", 0.0015}),
                         [](const auto& info) { return std::string(info.param.route); });

// Under ctest this test also stores each map for the programs that walk the routes' navigate passes
// (tests/support/recorded_route.hpp).
TEST_P(SyntheticRoute, RecordsAnAccurateMap) {
    test::forget_recorded_route(GetParam().route);
    std::unique_ptr<slam::Recorder> rec;
    const RecordRun r = record_route(GetParam().route, true, &rec);
    std::cerr << GetParam().route << ": " << r.tracked << "/" << r.frames << " tracked, first ok at frame "
              << r.first_ok << ", ATE " << r.ate_rmse * 1000 << " mm = " << 100 * r.ate_rmse / r.length_m
              << " % of " << r.length_m << " m, " << r.keyframes << " keyframes, " << rec->loops()
              << " loops\n";
    // None of these walks revisits a place with a view it had: a loop found here would be false.
    EXPECT_EQ(rec->loops(), 0);
    ASSERT_GE(r.first_ok, 0);
    EXPECT_LE(r.first_ok, 30) << "initialized later than 1 s into the walk";
    EXPECT_GE(static_cast<double>(r.tracked_after_init), 0.98 * static_cast<double>(r.frames_after_init));
    EXPECT_LE(r.ate_rmse / r.length_m, GetParam().max_ate_share);

    // The recorded map survives its file exactly, after the end-of-recording compaction.
    rec->map().drop_unmatched_features();
    camera::CameraSettings cs;
    cs.camera = camera::PinholeCamera(525, 525, 319.5, 239.5, 640, 480);
    const auto bytes = mapfile::encode(cs, rec->map());
    const mapfile::RouteMap loaded = mapfile::decode(bytes.data(), bytes.size(), "mem");
    EXPECT_EQ(mapfile::encode(loaded.settings, *loaded.map), bytes);
    EXPECT_EQ(loaded.map->keyframes_in_order(), rec->map().keyframes_in_order());
    // Map size bar: 20 MB for an 800-frame route, scaled to this one's frames.
    EXPECT_LT(static_cast<double>(bytes.size()), 20e6 * static_cast<double>(r.frames) / 800.0);

    test::store_recorded_route(GetParam().route,
                               test::encode_recorded_route(r.settings, rec->map(), r.map_to_world));
}

// How far apart the estimate puts two frames, against the truth: after Sim(3) alignment, in metres.
double relative_error(const slam::Recorder& rec, const io::Trajectory& gt, std::size_t a, std::size_t b) {
    const io::Trajectory est = to_trajectory(rec.trajectory());
    const auto ate = eval::absolute_trajectory_error(gt, est, {});
    const auto find = [&](double t) -> std::optional<Eigen::Vector3d> {
        for (const auto& p : est) {
            if (std::abs(p.t - t) < 1e-6)
                return ate.alignment.apply(Eigen::Vector3d(p.camera_to_world.translation()));
        }
        return std::nullopt;
    };
    const auto ea = find(gt[a].t), eb = find(gt[b].t);
    if (!ea || !eb)
        return 1e9;
    const Eigen::Vector3d truth = gt[b].camera_to_world.translation() - gt[a].camera_to_world.translation();
    return ((*eb - *ea) - truth).norm();
}

sim::SceneSpec square_past_its_start() {
    sim::SceneSpec spec;
    spec.name = "square";
    spec.route = sim::named_route("square");
    spec.seed = 3;
    spec.walker.past_start_m = 3;
    return spec;
}

// The square as a helper records a loop: walking on past the start so that the end sees what the
// start saw. Loop closing must find it, and the start and the revisit must then agree.
TEST(SlamRecord, ASquareWalkedPastItsStartIsClosed) {
    const sim::SceneSpec spec = square_past_its_start();
    std::unique_ptr<slam::Recorder> closed, open;
    io::Trajectory gt;
    const RecordRun with = record_spec(spec, {.sequential = true, .loop_closing = true}, &closed, &gt);
    const RecordRun without = record_spec(spec, {.sequential = true, .loop_closing = false}, &open);
    // The revisit: the frame of the second pass nearest to where the walk began (truth).
    std::size_t revisit = gt.size() / 2;
    for (std::size_t i = gt.size() / 2; i < gt.size(); ++i) {
        if ((gt[i].camera_to_world.translation() - gt[0].camera_to_world.translation()).norm() <
            (gt[revisit].camera_to_world.translation() - gt[0].camera_to_world.translation()).norm())
            revisit = i;
    }
    // A little after the start, once tracking is established, to the same place on the second pass.
    std::size_t start = 15, again = revisit;
    for (std::size_t i = revisit; i < gt.size(); ++i) {
        if ((gt[i].camera_to_world.translation() - gt[start].camera_to_world.translation()).norm() <
            (gt[again].camera_to_world.translation() - gt[start].camera_to_world.translation()).norm())
            again = i;
    }
    const double closed_gap = relative_error(*closed, gt, start, again);
    const double open_gap = relative_error(*open, gt, start, again);
    std::cerr << "square past the start: loops " << closed->loops() << ", ATE " << with.ate_rmse * 1000
              << " mm (" << 100 * with.ate_rmse / with.length_m << " % of " << with.length_m << " m) vs "
              << without.ate_rmse * 1000 << " mm without loop closing; start/revisit gap "
              << closed_gap * 1000 << " mm vs " << open_gap * 1000 << " mm\n";
    EXPECT_GE(closed->loops(), 1);
    EXPECT_EQ(open->loops(), 0);
    EXPECT_GE(static_cast<double>(with.tracked_after_init),
              0.98 * static_cast<double>(with.frames_after_init));
    // Measured 0.09 % closed (0.30 % open); 0.16 % before observations were aligned.
    EXPECT_LE(with.ate_rmse / with.length_m, 0.0015);
    EXPECT_LT(with.ate_rmse, without.ate_rmse);
    EXPECT_LE(closed_gap, 0.02);
}

// The same with mapping and loop closing in their thread: the correction is made between two
// tracked frames.
TEST(SlamRecord, ThreadedLoopClosingStaysWithinTheSameBars) {
    const sim::SceneSpec spec = square_past_its_start();
    std::unique_ptr<slam::Recorder> rec;
    const RecordRun r = record_spec(spec, {.sequential = false, .loop_closing = true}, &rec);
    std::cerr << "square past the start, threaded: loops " << rec->loops() << ", " << r.tracked << "/"
              << r.frames << " tracked, ATE " << r.ate_rmse * 1000 << " mm (" << 100 * r.ate_rmse / r.length_m
              << " %)\n";
    EXPECT_GE(rec->loops(), 1);
    EXPECT_GE(static_cast<double>(r.tracked_after_init), 0.98 * static_cast<double>(r.frames_after_init));
    // Measured 18.7-36.5 mm (0.10-0.21 %) with mapping beside tracking, once 45 mm (0.26 %): when the
    // loop is found depends on how far mapping lags. Held at 0.45 % (without loop closing: 0.69 %).
    EXPECT_LE(r.ate_rmse / r.length_m, 0.0045);
}

// The frames seen while the map initializes, the first keyframe's own frame among them, are in the
// recording's trajectory: the first frame of a walk was once left out of it (159 of KITTI's 160).
TEST(SlamRecord, TheFramesSeenWhileInitializingAreTracked) {
    sim::Simulation simulation(test::route_scene("straight"), {},
                               sim::load_photos(test::shared_path("photos").string()));
    io::Trajectory gt;
    const std::unique_ptr<slam::Recorder> recorder =
        test::record_pass(simulation, {.sequential = true}, &gt, 45);
    const slam::Recorder& rec = *recorder;
    const auto order = rec.map().keyframes_in_order();
    ASSERT_GE(order.size(), 2u);
    const data::Keyframe& first = *rec.map().keyframe(order[0]);
    const data::Keyframe& second = *rec.map().keyframe(order[1]);
    ASSERT_LT(first.frame_index(), second.frame_index());
    std::cerr << "initialized from frame " << first.frame_index() << " at frame " << second.frame_index()
              << "\n";
    for (const slam::FrameRecord& f : rec.frames()) {
        if (f.index >= first.frame_index()) {
            EXPECT_EQ(f.state, slam::TrackingState::ok) << "frame " << f.index;
        }
        EXPECT_EQ(f.backfilled, f.index >= first.frame_index() && f.index < second.frame_index())
            << "frame " << f.index;
    }
    // The first keyframe's frame sits at the first keyframe, and it moved from there as the truth did.
    const auto trajectory = rec.trajectory();
    const auto at_first = std::find_if(trajectory.begin(), trajectory.end(),
                                       [&](const auto& p) { return p.first == first.stamp(); });
    ASSERT_NE(at_first, trajectory.end());
    EXPECT_LT((at_first->second.matrix() - first.camera_to_world().matrix()).norm(), 1e-9);
    const double walked = (gt[second.frame_index()].camera_to_world.translation() -
                           gt[first.frame_index()].camera_to_world.translation())
                              .norm();
    EXPECT_LT(relative_error(rec, gt, first.frame_index(), second.frame_index()), 0.05 * walked);
}

TEST(SlamRecord, ThreadedMappingStaysWithinTheSameBars) {
    std::unique_ptr<slam::Recorder> rec;
    const RecordRun r = record_route("L", false, &rec);
    // Points are provisional only while their keyframe is being mapped: a finished map has none
    // (they are not saved, and localization would never match them).
    std::size_t provisional = 0;
    for (data::PointId id : rec->map().point_ids())
        provisional += rec->map().point(id)->provisional() ? 1 : 0;
    EXPECT_EQ(provisional, 0u);
    std::cerr << "L threaded: " << r.tracked << "/" << r.frames << " tracked, " << r.keyframes
              << " keyframes, ATE " << r.ate_rmse * 1000 << " mm\n";
    ASSERT_GE(r.first_ok, 0);
    EXPECT_LE(r.first_ok, 30);
    EXPECT_GE(static_cast<double>(r.tracked_after_init), 0.98 * static_cast<double>(r.frames_after_init));
    // Mapping now runs beside tracking (the local adjustment's solve releases the map, and is cut
    // short when the tracker wants a keyframe), so that recording keeps up with 30 fps. Threaded,
    // keyframes came only when mapping was idle (43-48 here against 49-57 sequential); since mapping
    // also takes them during its adjustment when tracking has time to spare, 49. L measured
    // 15-38 mm (0.14-0.36 %) before observations were aligned, 12 mm (0.11 %) since; over seeds 1-3
    // the first version of the alignment gave threaded L a median of 0.12 % (worst 0.29 %). Held at
    // 0.5 % (the bar is 0.15 %, not met on every seed).
    EXPECT_LE(r.ate_rmse / r.length_m, 0.005);
}

// The final adjustment solves the map with aligned observations at their default weight and tight
// (slam/final_adjustment.hpp), and keeps the solution under which the camera's height over the floor
// drifts less. On L seed 3 (measured 2026-12-21, candidate 0.2, views not shared) the floor chose
// the tight weights (spread 1.17 -> 0.62 %) and the error against the truth fell with it (0.164 ->
// 0.072 %). With views shared and the candidate at 0.05 (2026-12-22) the default weight alone is
// better (0.084 %) and the choice still takes it to 0.069 % (spread 0.78 -> 0.59 %). Since the
// initialization matches over every pyramid level (issue 31, 2026-12-24) L seed 3 records another
// map, on which the floor keeps the candidate by the margin rule (spread 0.77 % at 1, 0.87 % at
// 0.05) though the default alone is nearer the truth (0.078 against 0.108 %, both under the 0.15 %
// bar); on U seed 3 the choice takes 0.312 % to 0.064 % (spread 1.28 -> 0.75 %), on square seed 3
// 0.352 % to 0.106 % (1.49 -> 0.79 %), so U is the case held here. With the eye height in both
// solves (slam/eye_height.hpp, 2026-12-24) the default's floor is the more level (0.70 against
// 0.74 %: the height terms level the more pliable solve more) and the margin rule keeps the
// candidate: 0.065 % against 0.268 % with the default weight alone. The choice is judged on the
// truth, which the recorder never sees: it must keep the solution that is also nearer the truth,
// and leave the map as an adjustment at that weight alone would.
TEST(SlamRecord, TheFinalAdjustmentKeepsTheWeightUnderWhichTheFloorStaysLevel) {
    const sim::SceneSpec spec = test::route_scene("U");
    const double candidate = slam::RecorderOptions{}.final_candidate_aligned_sigma;
    std::unique_ptr<slam::Recorder> chosen, plain;
    const RecordRun with = record_spec(spec, {.sequential = true}, &chosen);
    const RecordRun without =
        record_spec(spec, {.sequential = true, .final_candidate_aligned_sigma = 0}, &plain);
    const slam::FinalAdjustment& fa = chosen->final_adjustment();
    std::cerr << "U final adjustment: sigma " << fa.aligned_sigma << ", floor spread "
              << 100 * fa.spread_default.value_or(-1) << " % at 1, " << 100 * fa.spread_candidate.value_or(-1)
              << " % at " << candidate << "; ATE " << 100 * with.ate_rmse / with.length_m << " % against "
              << 100 * without.ate_rmse / without.length_m << " % with the default weight only\n";
    ASSERT_TRUE(fa.spread_default && fa.spread_candidate) << "the floor was not measured";
    EXPECT_EQ(fa.aligned_sigma, candidate);
    EXPECT_TRUE(slam::prefers_candidate(fa, slam::RecorderOptions{}.final_candidate_margin));
    EXPECT_LT(with.ate_rmse, 0.9 * without.ate_rmse);
    // Without a candidate nothing is compared, and the map keeps the default weight.
    EXPECT_EQ(plain->final_adjustment().aligned_sigma, 1.0);
    EXPECT_FALSE(plain->final_adjustment().spread_candidate.has_value());
    // Everything before the final adjustment is the same recording: the same keyframes and frames.
    EXPECT_EQ(chosen->map().keyframes_in_order(), plain->map().keyframes_in_order());
    EXPECT_EQ(with.tracked, without.tracked);
}

// When the recording ends, each frame's pose is solved again against the final map
// (slam/frame_refinement.hpp) instead of riding on its reference keyframe as tracked. Sequential,
// over all five routes and seeds 1-6 (2026-12-22) no run got worse, mean 0.075 -> 0.068 %
// (zigzag seed 6 0.121 -> 0.076 %); U seed 3, here, 0.137 -> 0.120 %. The map itself is not touched.
TEST(SlamRecord, FramesAreSolvedAgainstTheFinalMap) {
    const sim::SceneSpec spec = test::route_scene("U");
    std::unique_ptr<slam::Recorder> refined, as_tracked;
    const RecordRun with = record_spec(spec, {.sequential = true}, &refined);
    const RecordRun without =
        record_spec(spec, {.sequential = true, .refine_frame_poses = false}, &as_tracked);
    std::size_t candidates = 0;
    for (const slam::FrameRecord& f : refined->frames())
        candidates += f.state == slam::TrackingState::ok && !f.keyframe && !f.backfilled ? 1 : 0;
    std::cerr << "U: ATE " << 100 * with.ate_rmse / with.length_m << " % with frames solved again ("
              << refined->refined_frames() << " of " << candidates << "), "
              << 100 * without.ate_rmse / without.length_m << " % as tracked\n";
    EXPECT_GT(static_cast<double>(refined->refined_frames()), 0.9 * static_cast<double>(candidates));
    EXPECT_EQ(as_tracked->refined_frames(), 0u);
    EXPECT_LT(with.ate_rmse, 0.95 * without.ate_rmse);
    // The same map: the keyframes, where they are.
    const auto a = refined->keyframe_trajectory(), b = as_tracked->keyframe_trajectory();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
        EXPECT_TRUE(a[i].second.isApprox(b[i].second, 1e-12)) << "keyframe " << i;
    EXPECT_EQ(with.tracked, without.tracked);
}

TEST(SlamRecord, Kitti07First160) {
    const auto dir = test::shared_path("data/kitti07_first160");
    if (dir.empty())
        GTEST_SKIP() << "../shared/data/kitti07_first160 is absent: real-sequence check skipped";
    const camera::CameraSettings cs = camera::load_camera_settings((dir / "camera.yaml").string());
    slam::Recorder rec(cs, {.sequential = true});
    auto seq = io::open_image_sequence(dir.string());
    while (auto img = seq->next())
        rec.process(img->grey, Timestamp::from_seconds(img->t));
    rec.finish();
    const RecordRun r = summarize(rec, io::read_trajectory((dir / "groundtruth_tum.txt").string()));
    std::cerr << "KITTI 07: " << r.tracked << "/" << r.frames << " tracked, ATE " << r.ate_rmse << " m\n";
    EXPECT_GE(static_cast<double>(r.tracked), 0.98 * static_cast<double>(r.frames));
    // The bar is 0.28 m (ORB-SLAM3 here). Measured 0.336 m with keyframes at least 3 frames
    // apart (0.3 s at 10 Hz, 50 keyframes); 0.283 m since the spacing is counted in time (0.1 s,
    // 125 keyframes); 0.288 m with the first frame reported too; 0.240 m since alike views share
    // their weight (RecorderOptions::shared_view_deg; 0.22-0.30 m with the ORB settings nudged).
    EXPECT_LE(r.ate_rmse, 0.28);
    // The floor keeps KITTI's default weight for aligned observations (the road's height drifts
    // 0.76 % under it, 1.65 % under the tight one, which gave 0.348 m when forced).
    EXPECT_EQ(rec.final_adjustment().aligned_sigma, 1.0);
}

// The same sequence with mapping in its thread and the frames given at their own 10 Hz, as the
// camera gave them: mapping takes longer than a frame here, so this is what the map gets when
// mapping cannot keep up with a keyframe per frame.
TEST(SlamRecord, ThreadedKitti07AtItsOwnPace) {
    const auto dir = test::shared_path("data/kitti07_first160");
    if (dir.empty())
        GTEST_SKIP() << "../shared/data/kitti07_first160 is absent: real-sequence check skipped";
    const camera::CameraSettings cs = camera::load_camera_settings((dir / "camera.yaml").string());
    std::vector<io::SequenceImage> images;
    auto seq = io::open_image_sequence(dir.string());
    while (auto img = seq->next())
        images.push_back(std::move(*img));
    ASSERT_FALSE(images.empty());
    slam::Recorder rec(cs, {.sequential = false});
    const auto start = std::chrono::steady_clock::now();
    for (const io::SequenceImage& img : images) {
        std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                  std::chrono::duration<double>(img.t - images.front().t)));
        rec.process(img.grey, Timestamp::from_seconds(img.t));
    }
    rec.finish();
    const io::Trajectory gt = io::read_trajectory((dir / "groundtruth_tum.txt").string());
    const RecordRun r = summarize(rec, gt);
    std::cerr << "KITTI 07 threaded at 10 Hz: " << r.tracked << "/" << r.frames << " tracked, " << r.keyframes
              << " keyframes, ATE " << r.ate_rmse << " m\n";
    if (r.ate_rmse > 0.4)
        describe_broken_run(rec, gt);
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
    // Under a sanitizer tracking runs several times slower than the camera's 10 Hz (TSan: 54
    // keyframes, 0.395 m): the run is kept for the race and memory checks, the bars are for a
    // release build.
    GTEST_SKIP() << "sanitizer build: the real-time bars are checked in release builds only";
#endif
    EXPECT_GE(static_cast<double>(r.tracked), 0.98 * static_cast<double>(r.frames));
    // Mapping takes a keyframe during its local adjustment when tracking has time to spare
    // (slam::Recorder::accepts_keyframe); the adjustment runs two iterations first
    // (slam/local_mapper.cpp, kLocalMinIterations). Measured with the CLI (2026-12-21): on a quiet
    // machine 115-126 keyframes and 0.267-0.310 m (median 0.280, 8 runs); with another such run at
    // the same time 71-99 keyframes and 0.269-0.358 m (32 runs); with two others 50-67 keyframes
    // and 0.380 m at most (30 runs). Before that minimum, 2-6 % of the loaded runs had the map's scale
    // jump in the second turn, ATE 0.7-3.8 m (one of them a CI run of this test, 3.77 m with 121
    // keyframes). Waiting for mapping to be idle instead gave a keyframe every other frame at most
    // (69-73 quiet, 2026-12-20) and 0.34-0.36 m; the keyframe count no longer tells that apart from
    // a loaded machine (two other runs at the same time: 50-67), so it is held at 40, which
    // catches a mapping thread that stalls. Those ATEs are from before alike views shared their
    // weight (RecorderOptions::shared_view_deg, 2026-12-22): since, 0.233-0.246 m quiet (3 runs,
    // 128-132 keyframes) and 0.233-0.250 m with another run beside it (6 runs, 111-127 keyframes),
    // under the 0.28 m. The ATE is held at 0.45 m, which fails a map broken as those were
    // and leaves room for a loaded CI machine.
    EXPECT_GE(r.keyframes, 40u);
    EXPECT_LE(r.ate_rmse, 0.45);
}

// ---- hard inputs: no crash, and a state that says what is happening -----------------------------

camera::CameraSettings plain_settings() {
    camera::CameraSettings cs;
    cs.camera = camera::PinholeCamera(525, 525, 319.5, 239.5, 640, 480);
    return cs;
}

// The straight route's walk, interrupted by the hard inputs below.
sim::SceneSpec straight_walk() {
    sim::SceneSpec spec;
    spec.route = sim::named_route("straight");
    spec.seed = 3;
    return spec;
}

TEST(SlamRecordHardInputs, BlackFramesNeverInitialize) {
    slam::Recorder rec(plain_settings(), {.sequential = true});
    const cv::Mat black(480, 640, CV_8U, cv::Scalar(0));
    for (int i = 0; i < 20; ++i) {
        const auto& f = rec.process(black, Timestamp::from_seconds(i / 30.0));
        EXPECT_EQ(f.state, slam::TrackingState::initializing);
        EXPECT_FALSE(f.note.empty());
    }
    rec.finish();
    EXPECT_EQ(rec.map().keyframe_count(), 0u);
}

TEST(SlamRecordHardInputs, AFrozenCameraWaitsInsteadOfInitializing) {
    sim::SceneSpec spec;
    spec.route = sim::named_route("straight");
    sim::Simulation simulation(spec, {}, sim::PhotoLibrary{});
    cv::Mat grey;
    cv::cvtColor(simulation.frame(sim::Pass::record, 10).bgr, grey, cv::COLOR_BGR2GRAY);
    slam::Recorder rec(plain_settings(), {.sequential = true});
    for (int i = 0; i < 30; ++i) {
        EXPECT_EQ(rec.process(grey, Timestamp::from_seconds(i / 30.0)).state,
                  slam::TrackingState::initializing);
    }
    rec.finish();
    EXPECT_EQ(rec.map().keyframe_count(), 0u);
}

TEST(SlamRecordHardInputs, BlackoutMidWalkIsLostThenRecovers) {
    sim::Simulation simulation(straight_walk(), {}, sim::PhotoLibrary{});
    slam::Recorder rec(plain_settings(), {.sequential = true});
    cv::Mat grey;
    const cv::Mat black(480, 640, CV_8U, cv::Scalar(0));
    bool lost_seen = false, ok_after = false;
    for (std::size_t i = 0; i < 150; ++i) {
        cv::cvtColor(simulation.frame(sim::Pass::record, i).bgr, grey, cv::COLOR_BGR2GRAY);
        const bool blackout = i >= 80 && i < 95;
        const auto& f = rec.process(blackout ? black : grey, Timestamp::from_seconds(i / 30.0));
        if (blackout && f.state == slam::TrackingState::lost)
            lost_seen = true;
        if (blackout) {
            EXPECT_NE(f.state, slam::TrackingState::ok) << "frame " << i << " is black";
        }
        if (i >= 95 && f.state == slam::TrackingState::ok)
            ok_after = true;
    }
    rec.finish();
    EXPECT_TRUE(lost_seen);
    EXPECT_TRUE(ok_after) << "never relocalized after the blackout";
}

// A fast head turn (25 degrees a frame, 750 deg/s, for half a second) mid-walk: each frame is either
// tracked with the right rotation or lost with a reason, and once the walk goes on the tracker is back.
TEST(SlamRecordHardInputs, AFastHeadTurnIsTrackedOrLostThenRecovers) {
    sim::Simulation simulation(straight_walk(), {}, sim::PhotoLibrary{});
    slam::Recorder rec(plain_settings(), {.sequential = true});
    cv::Mat grey;
    const std::size_t spin_from = 70, spin_frames = 15;
    const Eigen::Isometry3d before_spin = simulation.samples(sim::Pass::record)[spin_from].camera_to_world;
    int lost_with_reason = 0, tracked_right = 0, tracked_wrong = 0;
    bool ok_after = false;
    std::optional<Eigen::Isometry3d> estimated_before_spin;
    for (std::size_t k = 0; k < 170; ++k) {
        const bool spinning = k > spin_from && k <= spin_from + spin_frames;
        // Before and after the turn, the walk (resumed where it was); during it, the head turns in place.
        const std::size_t walk_index = k <= spin_from ? k : std::max(spin_from, k - spin_frames);
        Eigen::Isometry3d truth = simulation.samples(sim::Pass::record)[walk_index].camera_to_world;
        if (spinning) {
            const double yaw = 25.0 * M_PI / 180.0 * static_cast<double>(k - spin_from);
            truth = before_spin;
            truth.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) * before_spin.linear();
            cv::cvtColor(simulation.render(sim::Pass::record, truth), grey, cv::COLOR_BGR2GRAY);
        } else {
            cv::cvtColor(simulation.frame(sim::Pass::record, walk_index).bgr, grey, cv::COLOR_BGR2GRAY);
        }
        const slam::FrameRecord& f =
            rec.process(grey, Timestamp::from_seconds(static_cast<double>(k) / 30.0));
        if (k == spin_from && f.state == slam::TrackingState::ok)
            estimated_before_spin = f.world_to_camera;
        if (spinning) {
            if (f.state == slam::TrackingState::ok) {
                ASSERT_TRUE(estimated_before_spin.has_value());
                // The rotation since the turn began, estimated against the truth.
                const Eigen::Matrix3d est = (f.world_to_camera * estimated_before_spin->inverse()).linear();
                const Eigen::Matrix3d tru = (truth.inverse() * before_spin).linear();
                const double err = Eigen::AngleAxisd(est * tru.transpose()).angle() * 180 / M_PI;
                (err < 5.0 ? tracked_right : tracked_wrong) += 1;
                std::cerr << "spin frame " << k << ": ok, rotation error " << err << " deg, inliers "
                          << f.inliers << "\n";
            } else {
                lost_with_reason += !f.note.empty();
            }
        }
        if (k > spin_from + spin_frames + 30 && f.state == slam::TrackingState::ok)
            ok_after = true;
    }
    rec.finish();
    std::cerr << "fast head turn: " << tracked_right << " frames tracked right, " << tracked_wrong
              << " wrong, " << lost_with_reason << " lost with a reason\n";
    EXPECT_EQ(tracked_wrong, 0);
    EXPECT_EQ(tracked_right + lost_with_reason, static_cast<int>(spin_frames));
    EXPECT_TRUE(ok_after) << "not tracking again a second after the turn";
}

TEST(SlamRecordHardInputs, ASequenceTooShortToInitializeEndsCleanly) {
    sim::SceneSpec spec;
    spec.route = sim::named_route("straight");
    sim::Simulation simulation(spec, {}, sim::PhotoLibrary{});
    slam::Recorder rec(plain_settings(), {});  // threaded: finish() must join cleanly too
    cv::Mat grey;
    for (std::size_t i = 0; i < 2; ++i) {
        cv::cvtColor(simulation.frame(sim::Pass::record, i).bgr, grey, cv::COLOR_BGR2GRAY);
        EXPECT_NE(rec.process(grey, Timestamp::from_seconds(i / 30.0)).state, slam::TrackingState::ok);
    }
    rec.finish();
    EXPECT_TRUE(rec.trajectory().empty());
}

}  // namespace
}  // namespace blindnav
