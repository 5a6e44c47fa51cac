// Localization in a stored route map against exact ground truth: the navigate pass of a synthetic
// route in the map its record pass built (through the map file), a 1 s blackout, a smeared half
// second, and a walk in a place that is not in the map.
#include <algorithm>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "core/eval/trajectory_error.hpp"
#include "core/guidance/guide.hpp"
#include "core/guidance/map_scale.hpp"
#include "core/mapfile/map_file.hpp"
#include "core/place/map_places.hpp"
#include "core/session/route_session.hpp"
#include "core/sim/route.hpp"
#include "core/sim/simulation.hpp"
#include "core/slam/localizer.hpp"
#include "tests/support/recorded_route.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav {
namespace {

sim::SceneSpec scene(const std::string& route, unsigned seed, bool outdoor = false) {
    sim::SceneSpec spec;
    spec.name = route;
    spec.route = sim::named_route(route);
    spec.seed = seed;
    spec.outdoor = outdoor;
    spec.ceiling = !outdoor;
    return spec;
}

cv::Mat grey_of(const cv::Mat& bgr) {
    cv::Mat g;
    cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
    return g;
}

// One recorded map shared by the tests (recording takes a while).
class Localize : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        photos_ = new sim::PhotoLibrary(sim::load_photos(test::shared_path("photos").string()));
        sim_ = new sim::Simulation(test::route_scene("straight"), {}, *photos_);
        settings_ = new camera::CameraSettings();
        settings_->camera = sim_->camera().pinhole();
        // The record pass's map (tests/support/recorded_route.hpp) and its own alignment, which maps
        // map coordinates to the ground truth.
        test::RecordedRoute recorded = test::recorded_route("straight", *sim_);
        map_to_world_ = new Sim3(recorded.map_to_world);
        bytes_ = new std::vector<std::uint8_t>(std::move(recorded.map_file));
    }
    static void TearDownTestSuite() {
        delete bytes_;
        delete map_to_world_;
        delete settings_;
        delete sim_;
        delete photos_;
    }

    // A localizer over the map as read back from its file.
    struct Loaded {
        mapfile::RouteMap route;
        std::unique_ptr<slam::Localizer> localizer;
    };
    static Loaded load() {
        Loaded l{mapfile::decode(bytes_->data(), bytes_->size(), "mem"), nullptr};
        place::Vocabulary v = place::Vocabulary::deserialize(
            l.route.extra_sections.at(mapfile::tag(place::kVocabularySection)), "mem");
        l.localizer = std::make_unique<slam::Localizer>(l.route.settings, *l.route.map, std::move(v));
        return l;
    }

    static sim::PhotoLibrary* photos_;
    static sim::Simulation* sim_;
    static camera::CameraSettings* settings_;
    static Sim3* map_to_world_;
    static std::vector<std::uint8_t>* bytes_;
};
sim::PhotoLibrary* Localize::photos_ = nullptr;
sim::Simulation* Localize::sim_ = nullptr;
camera::CameraSettings* Localize::settings_ = nullptr;
Sim3* Localize::map_to_world_ = nullptr;
std::vector<std::uint8_t>* Localize::bytes_ = nullptr;

TEST_F(Localize, TheNavigateWalkIsLocalizedAccuratelyAndTheMapIsNotTouched) {
    Loaded l = load();
    const std::vector<std::uint8_t> before =
        mapfile::encode(l.route.settings, *l.route.map, l.route.extra_sections);
    std::size_t frames = 0, localized = 0;
    double first_fix = -1;
    std::vector<double> errors;
    for (std::size_t i = 0; i < sim_->frame_count(sim::Pass::navigate); ++i) {
        const sim::RenderedFrame f = sim_->frame(sim::Pass::navigate, i);
        const slam::LocalizationResult r = l.localizer->process(grey_of(f.bgr), Timestamp::from_seconds(f.t));
        ++frames;
        if (r.state != slam::LocalizationState::localized)
            continue;
        ++localized;
        if (first_fix < 0)
            first_fix = f.t - sim_->samples(sim::Pass::navigate).front().t;
        const Eigen::Vector3d estimate =
            map_to_world_->apply(Eigen::Vector3d(r.world_to_camera.inverse().translation()));
        errors.push_back((estimate - f.camera_to_world.translation()).norm());
    }
    ASSERT_FALSE(errors.empty());
    std::cerr << "navigate: " << localized << "/" << frames << " localized, first fix " << first_fix
              << " s, error median " << eval::percentile(errors, 0.5) * 100 << " cm, p95 "
              << eval::percentile(errors, 0.95) * 100 << " cm\n";
    EXPECT_GE(static_cast<double>(localized), 0.98 * static_cast<double>(frames));
    EXPECT_LE(first_fix, 1.0);
    EXPECT_LE(eval::percentile(errors, 0.5), 0.03);
    EXPECT_LE(eval::percentile(errors, 0.95), 0.10);
    EXPECT_EQ(mapfile::encode(l.route.settings, *l.route.map, l.route.extra_sections), before)
        << "localization changed the map";
}

// The floor under the route fixes "up" and, with the eye height, the scale (the automatic way):
// checked against the scale the record pass's ground-truth alignment found.
TEST_F(Localize, TheFloorAndTheEyeHeightGiveTheMetricScale) {
    Loaded l = load();
    std::string why;
    const auto frame = guidance::ground_frame_from_eye_height(*l.route.map, 1.6, &why);
    ASSERT_TRUE(frame.has_value()) << why;
    std::cerr << "scale: " << frame->metres_per_unit() << " m/unit from the floor, " << map_to_world_->scale
              << " from ground truth\n";
    EXPECT_NEAR(frame->metres_per_unit() / map_to_world_->scale, 1.0, 0.02);
    // "Up" agrees with the world's y axis.
    const Eigen::Vector3d up_world = map_to_world_->rotation * frame->up();
    EXPECT_GT(up_world.y(), std::cos(2.0 * M_PI / 180.0));
}

// The other two ways to give the map its scale (issue 7): check points, as in the paper (two places of
// the recording and the tape-measured distance between them), and a value given outright. Both are
// stored in the map file and used instead of the eye height.
TEST_F(Localize, CheckPointsGiveTheMetricScaleAndTravelWithTheMap) {
    Loaded l = load();
    const data::Map& map = *l.route.map;
    const auto order = map.keyframes_in_order();
    const data::Keyframe* a = map.keyframe(order[2]);
    const data::Keyframe* b = map.keyframe(order[order.size() - 3]);
    // The tape measure: the true distance between where the camera was at those two times.
    auto true_position = [&](double t) {
        for (const sim::WalkSample& s : sim_->samples(sim::Pass::record)) {
            if (std::abs(Timestamp::from_seconds(s.t).seconds() - t) < 1e-6)
                return Eigen::Vector3d(s.camera_to_world.translation());
        }
        ADD_FAILURE() << "no record frame at " << t;
        return Eigen::Vector3d(Eigen::Vector3d::Zero());
    };
    const double ta = a->stamp().seconds(), tb = b->stamp().seconds();
    const double measured = (true_position(ta) - true_position(tb)).norm();
    const guidance::StoredScale scale = guidance::scale_from_check_points(map, ta, tb, measured);
    std::cerr << "scale: " << scale.metres_per_unit << " m/unit from check points " << measured
              << " m apart, " << map_to_world_->scale << " from ground truth\n";
    EXPECT_NEAR(scale.metres_per_unit / map_to_world_->scale, 1.0, 0.01);

    // Through the map file and back: the same scale, and the route geometry uses it.
    auto sections = l.route.extra_sections;
    sections[mapfile::tag(guidance::kScaleSection)] = guidance::encode_scale(scale);
    test::TempDir dir;
    mapfile::save(dir.file("scaled.map"), *settings_, map, sections);
    const auto loaded = session::load_map(dir.file("scaled.map"), *settings_);
    ASSERT_TRUE(loaded->scale.has_value());
    EXPECT_EQ(loaded->scale->metres_per_unit, scale.metres_per_unit);
    EXPECT_EQ(loaded->scale->t1, ta);
    const session::RouteGeometry geometry =
        session::route_geometry(*loaded->file.map, 1.6, false, "scaled.map", loaded->scale);
    EXPECT_EQ(geometry.frame.metres_per_unit(), scale.metres_per_unit);
    EXPECT_NE(geometry.scale_source.find("check points"), std::string::npos) << geometry.scale_source;
    // Without a stored scale, the eye height's (and it says so).
    const session::RouteGeometry automatic = session::route_geometry(map, 1.6, false, "map");
    EXPECT_NE(automatic.scale_source.find("eye height"), std::string::npos) << automatic.scale_source;
    // A value given outright is used as it is.
    EXPECT_EQ(guidance::explicit_scale(3.25).metres_per_unit, 3.25);

    // Mistakes are refused with a reason: a time outside the recording, one place twice, a tiny or
    // absurd distance or value, a damaged section.
    EXPECT_THROW(guidance::scale_from_check_points(map, ta, 1e4, 5.0), Error);
    EXPECT_THROW(guidance::scale_from_check_points(map, ta, ta + 0.001, 5.0), Error);
    EXPECT_THROW(guidance::scale_from_check_points(map, ta, tb, 0.2), Error);
    EXPECT_THROW(guidance::explicit_scale(-1.0), Error);
    EXPECT_THROW(guidance::explicit_scale(std::nan("")), Error);
    for (const std::string bad :
         {"", "[]", "{\"source\":\"explicit\"}", "{\"source\":\"explicit\",\"metres_per_unit\":-2}",
          "{\"source\":\"guess\",\"metres_per_unit\":2}",
          "{\"source\":\"check_points\",\"metres_per_unit\":2}"}) {
        sections[mapfile::tag(guidance::kScaleSection)] = std::vector<std::uint8_t>(bad.begin(), bad.end());
        mapfile::save(dir.file("bad.map"), *settings_, map, sections);
        try {
            session::load_map(dir.file("bad.map"), *settings_);
            ADD_FAILURE() << "accepted a scale section of " << bad;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("bad.map"), std::string::npos) << e.what();
        }
    }
}

// Guidance on the real pipeline (localization in the map, the map's own ground frame and scale),
// against the simulator's labels: the same bars as on ground-truth poses.
TEST_F(Localize, GuidanceOnThePipelineMatchesTheLabels) {
    Loaded l = load();
    const auto frame = guidance::ground_frame_from_eye_height(*l.route.map, 1.6);
    ASSERT_TRUE(frame.has_value());
    std::vector<Eigen::Vector2d> ground;
    for (data::KeyframeId id : l.route.map->keyframes_in_order())
        ground.push_back(frame->to_ground(l.route.map->keyframe(id)->centre()));
    guidance::Guide guide(guidance::Route(ground), *frame);
    int clear = 0, correct = 0, off_agree = 0, guided = 0;
    std::vector<double> lateral_errors;
    double hint = 0;
    for (std::size_t i = 0; i < sim_->frame_count(sim::Pass::navigate); ++i) {
        const sim::RenderedFrame f = sim_->frame(sim::Pass::navigate, i);
        const sim::FrameLabel label = sim_->label(f.camera_to_world, hint, nullptr);
        hint = label.route_s;
        const slam::LocalizationResult r = l.localizer->process(grey_of(f.bgr), Timestamp::from_seconds(f.t));
        const auto q = r.state == slam::LocalizationState::localized ? guidance::PoseQuality::trusted
                                                                     : guidance::PoseQuality::low_confidence;
        const guidance::Guidance g = guide.update(r.world_to_camera.inverse(), q);
        if (!g.valid)
            continue;
        ++guided;
        lateral_errors.push_back(std::abs(g.lateral_m - label.lateral_m));
        off_agree += g.off_route == label.off_route;
        const double a = label.angle_to_route_deg;
        if (label.route_s < sim_->recorded_path().length() - 2.0 &&
            (std::abs(a) <= 10 || std::abs(a) >= 35)) {
            ++clear;
            const auto want = std::abs(a) <= 10
                                  ? guidance::NextStep::straight
                                  : (a > 0 ? guidance::NextStep::right : guidance::NextStep::left);
            correct += g.next_step == want;
        }
    }
    std::sort(lateral_errors.begin(), lateral_errors.end());
    std::cerr << "pipeline guidance: next step " << 100.0 * correct / clear << " % of " << clear
              << " clear frames, lateral error median " << 100 * lateral_errors[lateral_errors.size() / 2]
              << " cm, off-route state agrees on " << 100.0 * off_agree / guided << " %\n";
    EXPECT_GE(static_cast<double>(correct) / clear, 0.98);
    EXPECT_LE(lateral_errors[lateral_errors.size() / 2], 0.10);
    EXPECT_GE(static_cast<double>(off_agree) / guided, 0.95);
}

// A fast head turn while navigating (25 degrees a frame for half a second): a frame is never called
// localized with a wrong pose (the guidance would then point the wrong way); once the walk goes on,
// localized again within half a second.
TEST_F(Localize, AFastHeadTurnIsNeverLocalizedWrongly) {
    Loaded l = load();
    const auto& walk = sim_->samples(sim::Pass::navigate);
    const std::size_t spin_from = 90, spin_frames = 15;
    const Eigen::Isometry3d start = walk[spin_from].camera_to_world;
    int wrong = 0, right = 0, untrusted = 0;
    double back_after_s = -1;
    for (std::size_t k = 0; k < 200; ++k) {
        const bool spinning = k > spin_from && k <= spin_from + spin_frames;
        const std::size_t w = k <= spin_from ? k : std::max(spin_from, k - spin_frames);
        Eigen::Isometry3d truth = walk[w].camera_to_world;
        cv::Mat bgr;
        if (spinning) {
            truth = start;
            truth.linear() = Eigen::AngleAxisd(25.0 * M_PI / 180.0 * static_cast<double>(k - spin_from),
                                               Eigen::Vector3d::UnitY()) *
                             start.linear();
            bgr = sim_->render(sim::Pass::navigate, truth);
        } else {
            bgr = sim_->frame(sim::Pass::navigate, w).bgr;
        }
        const double t = static_cast<double>(k) / 30.0;
        const slam::LocalizationResult r = l.localizer->process(grey_of(bgr), Timestamp::from_seconds(t));
        if (r.state != slam::LocalizationState::localized) {
            untrusted += spinning;
            continue;
        }
        const Eigen::Isometry3d est = r.world_to_camera.inverse();
        const double angle =
            Eigen::AngleAxisd(map_to_world_->rotation * est.linear() * truth.linear().transpose()).angle() *
            180 / M_PI;
        const double metres =
            (map_to_world_->apply(Eigen::Vector3d(est.translation())) - truth.translation()).norm();
        const bool ok = angle < 5.0 && metres < 0.3;
        if (spinning)
            (ok ? right : wrong) += 1;
        else
            wrong += !ok;
        if (k > spin_from + spin_frames && back_after_s < 0)
            back_after_s = t - static_cast<double>(spin_from + spin_frames) / 30.0;
    }
    std::cerr << "fast head turn while navigating: " << right << " frames localized right, " << untrusted
              << " not trusted, " << wrong << " wrong; localized again " << back_after_s << " s after\n";
    EXPECT_EQ(wrong, 0);
    EXPECT_GE(back_after_s, 0);
    EXPECT_LE(back_after_s, 0.5);
}

TEST_F(Localize, ABlackoutIsReportedAtOnceAndRecoveredFrom) {
    Loaded l = load();
    const cv::Mat black(480, 640, CV_8U, cv::Scalar(0));
    const std::size_t blackout_start = 120, blackout_end = 150;  // 1 s at 30 fps
    long recovered_at = -1;
    for (std::size_t i = 0; i < 200; ++i) {
        const sim::RenderedFrame f = sim_->frame(sim::Pass::navigate, i);
        const bool dark = i >= blackout_start && i < blackout_end;
        const slam::LocalizationResult r =
            l.localizer->process(dark ? black : grey_of(f.bgr), Timestamp::from_seconds(f.t));
        if (dark) {
            EXPECT_EQ(r.state, slam::LocalizationState::lost) << "frame " << i;
            EXPECT_NE(r.reason.find("dark"), std::string::npos) << r.reason;
        }
        if (i >= blackout_end && recovered_at < 0 && r.state == slam::LocalizationState::localized)
            recovered_at = static_cast<long>(i);
    }
    ASSERT_GE(recovered_at, 0) << "never localized again after the blackout";
    EXPECT_LE(static_cast<double>(recovered_at - static_cast<long>(blackout_end)) / 30.0, 0.5);
}

// A smeared half second (a fast head turn's motion blur, 41 px): no wrong pose, the person is told
// the image is blurred (not that the place is unknown), and the walk is localized again at once.
TEST_F(Localize, ABlurredMomentIsSaidToBeBlurred) {
    Loaded l = load();
    const std::size_t smear_start = 120, smear_end = 135;
    int untrusted = 0, said_blurred = 0, wrong = 0;
    long recovered_at = -1;
    for (std::size_t i = 0; i < 200; ++i) {
        const sim::RenderedFrame f = sim_->frame(sim::Pass::navigate, i);
        const bool smeared = i >= smear_start && i < smear_end;
        cv::Mat grey = grey_of(f.bgr);
        if (smeared)
            cv::blur(grey, grey, cv::Size(41, 1));
        const slam::LocalizationResult r = l.localizer->process(grey, Timestamp::from_seconds(f.t));
        const bool says_blurred = r.reason.find("blurred") != std::string::npos;
        if (!smeared) {
            EXPECT_FALSE(says_blurred) << "frame " << i << ": " << r.reason;
        } else if (r.state != slam::LocalizationState::localized) {
            ++untrusted;
            said_blurred += says_blurred;
            EXPECT_TRUE(says_blurred || r.reason.find("confirming") != std::string::npos)
                << "frame " << i << ": " << to_string(r.state) << ": " << r.reason;
        }
        if (r.state == slam::LocalizationState::localized) {
            const Eigen::Vector3d est =
                map_to_world_->apply(Eigen::Vector3d(r.world_to_camera.inverse().translation()));
            wrong += (est - f.camera_to_world.translation()).norm() > 0.3;
        }
        if (i >= smear_end && recovered_at < 0 && r.state == slam::LocalizationState::localized)
            recovered_at = static_cast<long>(i);
    }
    std::cerr << "smeared frames: " << untrusted << " of " << smear_end - smear_start << " not localized, "
              << said_blurred << " said blurred; " << wrong << " wrong poses\n";
    EXPECT_EQ(wrong, 0);
    EXPECT_GT(said_blurred, 0);
    ASSERT_GE(recovered_at, 0) << "never localized again after the smear";
    EXPECT_LE(static_cast<double>(recovered_at - static_cast<long>(smear_end)) / 30.0, 0.5);
}

TEST_F(Localize, APlaceThatIsNotInTheMapIsNeverReportedLocalized) {
    Loaded l = load();
    sim::Simulation elsewhere(scene("zigzag", 11, true), {}, *photos_);
    std::size_t localized = 0, lost = 0;
    for (std::size_t i = 0; i < elsewhere.frame_count(sim::Pass::record); i += 2) {
        const sim::RenderedFrame f = elsewhere.frame(sim::Pass::record, i);
        const slam::LocalizationResult r = l.localizer->process(grey_of(f.bgr), Timestamp::from_seconds(f.t));
        if (r.state == slam::LocalizationState::localized)
            ++localized;
        if (r.state == slam::LocalizationState::lost)
            ++lost;
    }
    EXPECT_EQ(localized, 0u);
    EXPECT_GT(lost, 0u);
}

}  // namespace
}  // namespace blindnav
