// The renderer is checked against geometry computed independently of it: an OpenCV chessboard
// detector finds rendered corners where the camera model projects them, and a brute-force ray
// caster agrees with its depth and surface buffers.

#include "core/sim/renderer.hpp"

#include <random>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/geometry/ground_plane.hpp"
#include "core/sim/route.hpp"
#include "core/sim/simulation.hpp"
#include "core/sim/world_builder.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav::sim {
namespace {

constexpr int kSquares = 9, kRows = 7, kSquareTexels = 64;
constexpr double kTexelsPerMetre = 400;  // 0.16 m squares

World chessboard_world(const Eigen::Isometry3d& board_pose) {
    cv::Mat tex(kRows * kSquareTexels, kSquares * kSquareTexels, CV_8UC1);
    for (int y = 0; y < tex.rows; ++y)
        for (int x = 0; x < tex.cols; ++x)
            tex.at<uchar>(y, x) = ((x / kSquareTexels + y / kSquareTexels) % 2) ? 230 : 25;
    cv::Mat framed(tex.rows + 2 * kSquareTexels, tex.cols + 2 * kSquareTexels, CV_8UC1, cv::Scalar(230));
    tex.copyTo(framed(cv::Rect(kSquareTexels, kSquareTexels, tex.cols, tex.rows)));
    World w;
    w.textures.emplace_back(framed);
    Surface s;
    s.origin = board_pose * Eigen::Vector3d(0, 0, 0);
    s.u_axis = board_pose.linear() * Eigen::Vector3d::UnitX();
    s.v_axis = board_pose.linear() * Eigen::Vector3d::UnitY();
    s.width = framed.cols / kTexelsPerMetre;
    s.height = framed.rows / kTexelsPerMetre;
    s.texels_per_metre = kTexelsPerMetre;
    w.surfaces.push_back(s);
    return w;
}

// Inner corners of the board in the world, row-major.
std::vector<Eigen::Vector3d> inner_corners(const World& w) {
    const Surface& s = w.surfaces[0];
    std::vector<Eigen::Vector3d> out;
    const double sq = kSquareTexels / kTexelsPerMetre;
    for (int r = 1; r < kRows; ++r)
        for (int c = 1; c < kSquares; ++c)
            out.push_back(s.origin + (c + 1) * sq * s.u_axis + (r + 1) * sq * s.v_axis);
    return out;
}

void check_chessboard(const camera::PinholeCamera& cam, double max_error_px, int supersampling = 1) {
    Eigen::Isometry3d board = Eigen::Isometry3d::Identity();
    board.linear() = Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                     Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
    board.translation() = Eigen::Vector3d(-0.9, -0.7, 2.2);
    const World world = chessboard_world(board);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Renderer renderer(world, cam, supersampling);
    cv::Mat grey;
    cv::cvtColor(renderer.render(pose), grey, cv::COLOR_BGR2GRAY);

    std::vector<cv::Point2f> found;
    ASSERT_TRUE(cv::findChessboardCorners(grey, cv::Size(kSquares - 1, kRows - 1), found));
    cv::cornerSubPix(grey, found, cv::Size(7, 7), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
    const auto corners = inner_corners(world);
    double worst = 0, sum = 0;
    for (const cv::Point2f& f : found) {
        double best = 1e9;
        for (const auto& c : corners) {
            const Eigen::Vector2d px = cam.project(pose.inverse() * c);
            best = std::min(best, (px - Eigen::Vector2d(f.x, f.y)).norm());
        }
        worst = std::max(worst, best);
        sum += best;
    }
    EXPECT_EQ(found.size(), corners.size());
    EXPECT_LT(worst, max_error_px);
    EXPECT_LT(sum / found.size(), max_error_px / 2);
}

TEST(Renderer, ChessboardCornersAreWhereTheCameraProjectsThem) {
    check_chessboard(camera::PinholeCamera(525, 525, 319.5, 239.5, 640, 480), 0.15);
}

// Supersampled colour must land on the same pixels: a wrong fine principal point (s * cx instead of
// s * cx + (s - 1) / 2) shifts every corner by a quarter pixel at 2x.
TEST(Renderer, SupersampledChessboardCornersAreWhereTheCameraProjectsThem) {
    check_chessboard(camera::PinholeCamera(525, 525, 319.5, 239.5, 640, 480), 0.15, 2);
    check_chessboard(camera::PinholeCamera(525, 525, 319.5, 239.5, 640, 480), 0.15, 3);
}

TEST(Renderer, ChessboardCornersWithRadialDistortion) {
    check_chessboard(camera::PinholeCamera(525, 525, 319.5, 239.5, 640, 480, {-0.25, 0.08, 0, 0, 0}), 0.25);
}

// Nearest surface along the ray through pixel (x, y), by testing every rectangle.
std::pair<int, double> ray_cast(const World& w, const camera::PinholeCamera& cam,
                                const Eigen::Isometry3d& pose, double x, double y) {
    const Eigen::Vector3d dir_cam((x - cam.cx()) / cam.fx(), (y - cam.cy()) / cam.fy(), 1.0);
    const Eigen::Vector3d d = pose.linear() * dir_cam, c = pose.translation();
    int best = -1;
    double best_depth = 1e18;
    for (std::size_t i = 0; i < w.surfaces.size(); ++i) {
        const Surface& s = w.surfaces[i];
        const double denom = s.normal().dot(d);
        if (std::abs(denom) < 1e-12)
            continue;
        const double lambda = s.normal().dot(s.origin - c) / denom;  // depth along z_cam (dir_cam.z = 1)
        if (lambda <= 0.02)
            continue;
        const Eigen::Vector3d hit = c + lambda * d;
        const double a = (hit - s.origin).dot(s.u_axis), b = (hit - s.origin).dot(s.v_axis);
        if (a < 0 || a > s.width || b < 0 || b > s.height)
            continue;
        if (lambda < best_depth) {
            best_depth = lambda;
            best = static_cast<int>(i);
        }
    }
    return {best, best_depth};
}

class RenderedScene : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        SceneSpec spec;
        spec.route = named_route("L");
        spec.seed = 11;
        sim_ = new Simulation(spec, {}, load_photos(test::shared_path("photos").string()));
    }
    static void TearDownTestSuite() { delete sim_; }
    static Simulation* sim_;
};
Simulation* RenderedScene::sim_ = nullptr;

TEST_F(RenderedScene, DepthAndSurfaceBuffersMatchABruteForceRayCaster) {
    const World& world = sim_->world(Pass::navigate);
    const camera::PinholeCamera cam = sim_->camera().pinhole();
    const Renderer renderer(world, cam);
    RenderTarget target;
    std::mt19937 rng(2);
    int agree = 0, total = 0;
    for (std::size_t f = 0; f < sim_->frame_count(Pass::navigate); f += 37) {
        const Eigen::Isometry3d pose = sim_->samples(Pass::navigate)[f].camera_to_world;
        renderer.render(pose, target);
        for (int k = 0; k < 300; ++k) {
            const int x = static_cast<int>(rng() % 640), y = static_cast<int>(rng() % 480);
            const auto [id, depth] = ray_cast(world, cam, pose, x, y);
            const int rendered_id = target.surface_ids.at<std::uint16_t>(y, x) - 1;
            ++total;
            if (rendered_id == id) {
                ++agree;
                if (id >= 0) {
                    EXPECT_NEAR(1.0 / target.inverse_depth.at<float>(y, x), depth, 1e-4 * depth);
                }
            }
        }
    }
    // Disagreement only where a pixel centre falls within rounding of an edge between surfaces.
    EXPECT_GT(static_cast<double>(agree) / total, 0.995) << agree << "/" << total;
}

TEST_F(RenderedScene, SameSeedSameBytesOtherSeedOtherImages) {
    SceneSpec spec = sim_->spec();
    Simulation again(spec, {}, load_photos(test::shared_path("photos").string()));
    const RenderedFrame a = sim_->frame(Pass::navigate, 40), b = again.frame(Pass::navigate, 40);
    EXPECT_EQ(cv::norm(a.bgr, b.bgr, cv::NORM_INF), 0.0);
    spec.seed = 12;
    Simulation other(spec, {}, load_photos(test::shared_path("photos").string()));
    EXPECT_GT(cv::norm(a.bgr, other.frame(Pass::navigate, 40).bgr, cv::NORM_L1), 1e6);
}

// Frames must carry many corners, spread over the image, for ORB-SLAM-style tracking.
void expect_corners_everywhere(Simulation& sim, int min_corners, double min_cell_share) {
    for (std::size_t f = 0; f < sim.frame_count(Pass::record); f += 50) {
        cv::Mat grey;
        cv::cvtColor(sim.frame(Pass::record, f).bgr, grey, cv::COLOR_BGR2GRAY);
        // ORB-SLAM's extractor: FAST at iniThFAST 20, cells without corners retried at 7.
        std::vector<cv::KeyPoint> kps, weak;
        cv::FAST(grey, kps, 20, true);
        cv::FAST(grey, weak, 7, true);
        bool cells[6][8] = {};
        for (const auto& k : weak)
            cells[static_cast<int>(k.pt.y) * 6 / 480][static_cast<int>(k.pt.x) * 8 / 640] = true;
        int covered = 0;
        for (auto& row : cells)
            for (bool c : row)
                covered += c;
        EXPECT_GE(static_cast<int>(kps.size()), min_corners) << "frame " << f;
        EXPECT_GE(covered / 48.0, min_cell_share) << "frame " << f;
    }
}

TEST_F(RenderedScene, EveryFrameHasCornersAllOverWithPhotos) {
    if (test::shared_path("photos").empty())
        GTEST_SKIP() << "../shared/photos is absent: the photo-textured corner count is not checked";
    expect_corners_everywhere(*sim_, 400, 0.8);
}

TEST(RendererTextures, ProceduralOnlyFallbackHasCornersToo) {
    SceneSpec spec;
    spec.route = named_route("straight");
    spec.seed = 4;
    Simulation sim(spec, {}, PhotoLibrary{});
    expect_corners_everywhere(sim, 400, 0.8);
}

TEST(RendererTextures, TexturePoorSceneIsTexturePoor) {
    SceneSpec spec;
    spec.route = named_route("straight");
    spec.texture_poor = true;
    Simulation sim(spec, {}, PhotoLibrary{});
    cv::Mat grey;
    cv::cvtColor(sim.frame(Pass::record, 60).bgr, grey, cv::COLOR_BGR2GRAY);
    std::vector<cv::KeyPoint> kps;
    cv::FAST(grey, kps, 20, true);
    EXPECT_LT(kps.size(), 60u);
}

TEST(RendererTextures, OutdoorSceneRendersSkyAndStructure) {
    SceneSpec spec;
    spec.route = named_route("L");
    spec.outdoor = true;
    spec.ceiling = false;
    Simulation sim(spec, {}, PhotoLibrary{});
    const Renderer renderer(sim.world(Pass::record), sim.camera().pinhole());
    RenderTarget t;
    renderer.render(sim.samples(Pass::record)[30].camera_to_world, t);
    const int background = cv::countNonZero(t.surface_ids == 0);
    EXPECT_GT(background, 1000);           // sky above the horizon
    EXPECT_LT(background, 640 * 480 / 2);  // ground and structure below
}

}  // namespace
}  // namespace blindnav::sim
