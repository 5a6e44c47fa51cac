// `blindnav eval` run as a user runs it, on the shared KITTI ground truth.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/common/sim3.hpp"
#include "core/io/trajectory_io.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav {
namespace {

const std::string kExe = BLINDNAV_EXE;

class CliEval : public ::testing::Test {
  protected:
    void SetUp() override {
        gt_ = test::shared_path("data/kitti07_first160/groundtruth_tum.txt");
        if (gt_.empty())
            GTEST_SKIP() << "shared/data/kitti07_first160 is absent: skipping";
    }
    std::filesystem::path gt_;
    test::TempDir dir_;
};

TEST_F(CliEval, AteOfATransformedCopyReportsTheSim3) {
    io::Trajectory est = io::read_trajectory(gt_.string());
    Sim3 s;
    s.scale = 0.125;
    s.rotation = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -1, 0.5).normalized()).toRotationMatrix();
    s.translation = Eigen::Vector3d(10, -3, 2);
    for (auto& p : est)
        p.camera_to_world = s.apply(p.camera_to_world);
    io::write_tum(dir_.file("est.txt"), est);

    const auto r = test::run_command(kExe + " eval ate --gt " + gt_.string() + " --est " +
                                     dir_.file("est.txt") + " --plot " + dir_.file("top.png"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const auto j = nlohmann::json::parse(test::last_line(r.out));
    EXPECT_LT(j.at("rmse").get<double>(), 1e-6);
    EXPECT_NEAR(j.at("scale").get<double>(), 8.0, 1e-6);  // est -> gt undoes the 1/8
    EXPECT_EQ(j.at("matched").get<int>(), 160);
    EXPECT_EQ(j.at("gt").get<int>(), 160);
    EXPECT_EQ(j.at("est").get<int>(), 160);
    for (const char* key : {"mean", "median", "max"})
        EXPECT_TRUE(j.contains(key)) << key;
    const cv::Mat png = cv::imread(dir_.file("top.png"));
    EXPECT_EQ(png.cols, 800);
    EXPECT_EQ(png.rows, 800);
}

TEST_F(CliEval, KittiFormatAgainstItselfIsZero) {
    const auto poses = gt_.parent_path() / "poses.txt";
    const auto r = test::run_command(kExe + " eval ate --gt " + gt_.string() + " --est " + poses.string());
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const auto j = nlohmann::json::parse(test::last_line(r.out));
    EXPECT_LT(j.at("rmse").get<double>(), 1e-5);  // the TUM copy was printed with 6-7 digits
    EXPECT_NEAR(j.at("scale").get<double>(), 1.0, 1e-6);
}

TEST_F(CliEval, RpeAgainstItselfIsZero) {
    const auto r = test::run_command(kExe + " eval rpe --gt " + gt_.string() + " --est " + gt_.string() +
                                     " --delta 10 --delta-unit m");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const auto j = nlohmann::json::parse(test::last_line(r.out));
    EXPECT_LT(j.at("rmse").get<double>(), 1e-9);
    EXPECT_GT(j.at("pairs").get<int>(), 100);
}

TEST_F(CliEval, BadInputGivesAClearErrorAndNonZeroExit) {
    const auto r =
        test::run_command(kExe + " eval ate --gt " + gt_.string() + " --est " + dir_.file("none.txt"), true);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.out.find("none.txt"), std::string::npos) << r.out;
}

// `eval routes` records a synthetic route per seed and reports each run and their median and worst:
// two seeds of the straight route, procedural textures (no shared data needed).
TEST(CliEvalRoutes, ReportsEachRunAndTheSummary) {
    const auto r = test::run_command(
        kExe + " eval routes --routes straight --seeds 4,5 --no-photos --truth-check --localize");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    std::vector<nlohmann::json> runs;
    nlohmann::json summary;
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);) {
        if (line.empty() || line.front() != '{')
            continue;  // progress lines share the stream here
        const auto j = nlohmann::json::parse(line);
        (j.at("type") == "run" ? runs.emplace_back(j) : summary) = j;
    }
    ASSERT_EQ(runs.size(), 2u) << r.out;
    std::vector<double> shares;
    for (const auto& j : runs) {
        EXPECT_EQ(j.at("route"), "straight");
        EXPECT_GE(j.at("tracked").get<double>(), 0.95 * j.at("frames").get<double>());
        EXPECT_NEAR(j.at("length_m").get<double>(), 11.0, 0.3);
        // The straight route's bar (issue 4): ATE at most 0.15 % of the route.
        EXPECT_LT(j.at("ate_percent").get<double>(), 0.15);
        EXPECT_NEAR(j.at("ate_percent").get<double>(),
                    100 * j.at("ate_mm").get<double>() / 1000 / j.at("length_m").get<double>(), 1e-9);
        // The automatic metric scale (eye height over the fitted floor) against the truth's: issue
        // 7's bar is 2 %.
        EXPECT_LT(std::abs(j.at("scale_error_percent").get<double>()), 2.0);
        // ... and against the truth's scale stretch by stretch, and the drift along a straight walk.
        EXPECT_LT(std::abs(j.at("local_scale_error_percent").get<double>()), 2.0);
        EXPECT_GT(j.at("scale_spread_percent").get<double>(), 0.0);
        EXPECT_LT(j.at("scale_spread_percent").get<double>(), 2.0);
        // The aligned observations against the map (core/slam/aligned_error_model.hpp): most of a
        // synthetic map's observations are aligned, well within a level sigma.
        const auto& ae = j.at("aligned_errors");
        EXPECT_GT(ae.at("observations").get<int>(), 1000);
        EXPECT_GT(ae.at("rms_level_sigmas").get<double>(), 0.0);
        EXPECT_LT(ae.at("rms_level_sigmas").get<double>(), 0.5);
        EXPECT_GT(ae.at("lag1_correlation").get<double>(), -1.0);
        EXPECT_LT(ae.at("lag1_correlation").get<double>(), 1.0);
        // The navigate pass localized in the run's map, against issue 5's bars.
        const auto& l = j.at("localization");
        EXPECT_GE(l.at("localized_share").get<double>(), 0.98);
        EXPECT_GE(l.at("first_fix_s").get<double>(), 0.0);
        EXPECT_LE(l.at("first_fix_s").get<double>(), 1.0);
        EXPECT_GT(l.at("median_cm").get<double>(), 0.0);
        EXPECT_LE(l.at("median_cm").get<double>(), 3.0);
        EXPECT_LE(l.at("p95_cm").get<double>(), 10.0);
        EXPECT_GE(l.at("p95_cm").get<double>(), l.at("median_cm").get<double>());
        shares.push_back(j.at("ate_percent").get<double>());
        // Against the scene's truth: observations aligned to earlier views agree to a few tenths of
        // a pixel on level 0 (about a pixel where the detector left them), more on the higher
        // levels. Poses or points off by one frame would put it at several pixels; a check that
        // compared the map with itself, at zero.
        const auto& t = j.at("truth_check");
        const auto levels = t.at("median_error_px").get<std::vector<double>>();
        ASSERT_EQ(levels.size(), 8u);
        EXPECT_GT(levels[0], 0.05);
        EXPECT_LT(levels[0], 1.0);
        EXPECT_GT(levels[7], levels[0]);
        EXPECT_GT(t.at("share_beyond_3_sigma").get<double>(), 0.0);
        EXPECT_LT(t.at("share_beyond_3_sigma").get<double>(), 0.2);
        EXPECT_GT(t.at("points").get<int>(), 1000);
        // A frame's mean error: at least what independent errors give (hundreds of observations:
        // a few hundredths of a pixel), and well under a pixel.
        EXPECT_GT(t.at("frame_mean_expected_px").get<double>(), 0.01);
        EXPECT_GT(t.at("frame_mean_error_px").get<double>(),
                  0.5 * t.at("frame_mean_expected_px").get<double>());
        EXPECT_LT(t.at("frame_mean_error_px").get<double>(), 1.0);
        // The recorded keyframes drift about as much as the frames; an adjustment started from the
        // truth moves off it (it ran) but stays within the bar on a straight walk.
        EXPECT_GT(t.at("keyframe_ate_mm").get<double>(), 0.3 * j.at("ate_mm").get<double>());
        EXPECT_LT(t.at("keyframe_ate_mm").get<double>(), 3.0 * j.at("ate_mm").get<double>());
        EXPECT_GT(t.at("truth_start_ate_mm").get<double>(), 0.0);
        EXPECT_LT(t.at("truth_start_ate_mm").get<double>() / 1000 / j.at("length_m").get<double>(), 0.0015);
    }
    EXPECT_EQ(runs[0].at("seed"), 4);
    EXPECT_EQ(runs[1].at("seed"), 5);
    ASSERT_TRUE(summary.contains("routes")) << r.out;
    EXPECT_EQ(summary.at("textures"), "procedural");
    EXPECT_NEAR(summary.at("routes").at("straight").at("max_ate_percent").get<double>(),
                std::max(shares[0], shares[1]), 1e-12);
    EXPECT_NEAR(summary.at("median_ate_percent").get<double>(), 0.5 * (shares[0] + shares[1]), 1e-12);
}

// One run's JSON line and the summary line of `eval routes`.
std::pair<nlohmann::json, nlohmann::json> single_run(const std::string& args) {
    const auto r = test::run_command(kExe + " eval routes " + args);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    nlohmann::json run, summary;
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);) {
        if (line.empty() || line.front() != '{')
            continue;
        const auto j = nlohmann::json::parse(line);
        (j.at("type") == "run" ? run : summary) = j;
    }
    return {run, summary};
}

// Threaded at the camera's rate (the product's case): the walk is rendered first, so the recording
// takes at least the walk's own time and the renderer takes no CPU from mapping meanwhile.
TEST(CliEvalRoutes, RealTimeGivesTheFramesAtTheCameraRate) {
    const auto refused =
        test::run_command(kExe + " eval routes --routes straight --seeds 4 --real-time", true);
    EXPECT_NE(refused.exit_code, 0);
    EXPECT_NE(refused.out.find("requires --threaded"), std::string::npos) << refused.out;

    const test::TempDir dir;
    const auto [run, summary] = single_run(
        "--routes straight --seeds 4 --no-photos --threaded --real-time --traj-dir " + dir.path().string());
    ASSERT_TRUE(run.is_object() && summary.is_object());
    EXPECT_TRUE(summary.at("real_time").get<bool>());
    const double frames = run.at("frames").get<double>();
    EXPECT_GT(frames, 200);
    EXPECT_GE(run.at("seconds").get<double>(), (frames - 1) / 30.0);
    EXPECT_GE(run.at("tracked").get<double>(), 0.98 * frames);
    EXPECT_LT(run.at("ate_percent").get<double>(), 0.15);
    // The keyframes written beside the estimate: one per keyframe of the map, each at the time of
    // a tracked frame and where the estimate has that frame.
    const io::Trajectory est = io::read_trajectory(dir.file("straight_seed4_est.txt"));
    const io::Trajectory kf = io::read_trajectory(dir.file("straight_seed4_kf.txt"));
    EXPECT_EQ(est.size(), run.at("tracked").get<std::size_t>());
    ASSERT_EQ(kf.size(), run.at("keyframes").get<std::size_t>());
    for (const io::StampedPose& k : kf) {
        const auto at = std::find_if(est.begin(), est.end(),
                                     [&](const io::StampedPose& e) { return std::abs(e.t - k.t) < 1e-6; });
        ASSERT_NE(at, est.end()) << "keyframe at " << k.t;
        EXPECT_LT((at->camera_to_world.translation() - k.camera_to_world.translation()).norm(), 1e-6);
    }
}

// What aligning keyframe observations to earlier views (slam::ObservationAligner) does, against
// the scene's truth: the same walk recorded with and without it.
TEST(CliEvalRoutes, AlignedObservationsAgreeBetterWithTheTruth) {
    const std::string walk = "--routes straight --seeds 4 --no-photos --truth-check";
    const auto [aligned, aligned_summary] = single_run(walk);
    const auto [plain, plain_summary] = single_run(walk + " --no-align");
    ASSERT_TRUE(aligned.contains("truth_check"));
    EXPECT_FALSE(aligned.contains("localization"));  // only asked for with --localize
    ASSERT_TRUE(plain.contains("truth_check"));
    EXPECT_EQ(aligned_summary.at("aligned_observations"), true);
    EXPECT_EQ(plain_summary.at("aligned_observations"), false);
    const auto with = aligned.at("truth_check").at("median_error_px").get<std::vector<double>>();
    const auto without = plain.at("truth_check").at("median_error_px").get<std::vector<double>>();
    ASSERT_EQ(with.size(), 8u);
    ASSERT_EQ(without.size(), 8u);
    std::cerr << "level 0 / 3 / 7 median error, aligned: " << with[0] << " / " << with[3] << " / " << with[7]
              << " px; as detected: " << without[0] << " / " << without[3] << " / " << without[7] << " px\n";
    // Measured: 0.20 / 0.57 / 2.08 px against 0.81 / 1.24 / 2.89 px (procedural textures).
    EXPECT_LT(with[0], 0.6 * without[0]);
    EXPECT_LT(with[3], 0.6 * without[3]);
    EXPECT_LT(with[7], without[7]);
    EXPECT_LE(aligned.at("truth_check").at("share_beyond_3_sigma").get<double>(),
              plain.at("truth_check").at("share_beyond_3_sigma").get<double>());
}

// The final adjustment must run until its stiff candidate has converged (FinalAdjustmentOptions::
// iterations): on this walk, sequential and so repeatable, its last iterations take the drift
// out of U's turn. Measured 0.226 % at 20 iterations, 0.109 at 25, 0.057 at 30 and 0.056 at 50.
TEST(CliEvalRoutes, TheFinalAdjustmentConvergesOnAHardWalk) {
    const std::filesystem::path photos = test::shared_path("photos");
    if (photos.empty())
        GTEST_SKIP() << "shared/photos is absent: skipping";
    const auto [run, summary] =
        single_run("--routes U --seeds 1 --grey-jitter 8 --textures " + photos.string());
    ASSERT_TRUE(run.is_object() && summary.is_object());
    EXPECT_EQ(summary.at("textures"), "photos");
    EXPECT_EQ(run.at("final_aligned_sigma").get<double>(), 0.05);
    EXPECT_LT(run.at("ate_percent").get<double>(), 0.15);
}

// `eval sequences` on a rendered walk (a TUM folder with ground truth, as the foreign walks are),
// with a 1 s blackout: the black frames are counted apart and none is posed, the rest is, the
// length is the truth's, and the ATE share is the ATE over that length.
TEST(CliEvalSequences, ReportsARecordedSequenceWithABlackout) {
    test::TempDir dir;
    const auto sim =
        test::run_command(kExe + " sim --route straight --seed 2 --no-photos --pass record --out " +
                          dir.path().string() + " 2>&1");
    ASSERT_EQ(sim.exit_code, 0) << sim.out;
    const std::string walk = (dir.path() / "record").string();
    const auto r = test::run_command(kExe + " eval sequences " + walk +
                                     " --sequential --blackout 1 --blackout-at 0.5 --runs 2 2>/dev/null");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    std::vector<nlohmann::json> runs;
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);) {
        if (!line.empty() && line.front() == '{')
            runs.push_back(nlohmann::json::parse(line));
    }
    ASSERT_EQ(runs.size(), 2u) << r.out;
    const io::Trajectory truth = io::read_trajectory(walk + "/groundtruth.txt");
    double length = 0;
    for (std::size_t i = 1; i < truth.size(); ++i)
        length +=
            (truth[i].camera_to_world.translation() - truth[i - 1].camera_to_world.translation()).norm();
    for (const auto& j : runs) {
        EXPECT_EQ(j.at("sequence"), "record");
        EXPECT_NEAR(j.at("blackout").at("frames").get<double>(), 30, 1);  // 1 s at 30 fps
        EXPECT_EQ(j.at("blackout").at("posed").get<int>(), 0);
        EXPECT_EQ(j.at("frames").get<std::size_t>() + j.at("blackout").at("frames").get<std::size_t>(),
                  truth.size());
        EXPECT_GE(j.at("posed").get<double>(), 0.9 * j.at("frames").get<double>());
        EXPECT_NEAR(j.at("length_m").get<double>(), length, 1e-6);
        EXPECT_NEAR(j.at("ate_percent").get<double>(), 100 * j.at("ate_m").get<double>() / length, 1e-9);
        EXPECT_LT(j.at("ate_percent").get<double>(), 0.3);
        EXPECT_EQ(j.at("segments").at("dropped").get<int>(), 0);
    }
    // Sequential runs repeat exactly.
    EXPECT_EQ(runs[0].at("ate_m"), runs[1].at("ate_m"));
}

TEST(CliEvalRoutes, AnUnknownRouteIsRefusedByName) {
    const auto r = test::run_command(kExe + " eval routes --routes straight,spiral --seeds 1", true);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.out.find("spiral"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace blindnav
