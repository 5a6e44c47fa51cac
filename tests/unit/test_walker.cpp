// Walker motion and frame labels, checked against geometry computed here independently.

#include "core/sim/walker.hpp"

#include <algorithm>
#include <numbers>

#include <gtest/gtest.h>

#include "core/geometry/ground_plane.hpp"
#include "core/sim/route.hpp"
#include "core/sim/simulation.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav::sim {
namespace {

class Walks : public ::testing::TestWithParam<std::string> {
  protected:
    static Simulation make(const std::string& route, std::uint64_t seed) {
        SceneSpec spec;
        spec.route = named_route(route);
        spec.seed = seed;
        return Simulation(spec, {}, load_photos(test::shared_path("photos").string()));
    }
};

// Brute-force distance from p to the polyline through `pts` (dense sampling, 1 mm).
double brute_distance(const std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& p, std::size_t from,
                      std::size_t to) {
    double best = 1e18;
    for (std::size_t i = from; i + 1 < std::min(to, pts.size()); ++i) {
        const Eigen::Vector2d a = pts[i], b = pts[i + 1];
        const int n = std::max(1, static_cast<int>((b - a).norm() / 0.001));
        for (int k = 0; k <= n; ++k)
            best = std::min(best, (a + (b - a) * (double(k) / n) - p).norm());
    }
    return best;
}

TEST_P(Walks, WalkerMovesLikeAPerson) {
    Simulation sim = make(GetParam(), 3);
    for (Pass pass : {Pass::record, Pass::navigate}) {
        const auto& samples = sim.samples(pass);
        ASSERT_GT(samples.size(), 200u);
        const double dt = samples[1].t - samples[0].t;
        EXPECT_NEAR(dt, 1.0 / 30, 1e-12);
        double min_h = 1e9, max_h = -1e9;
        for (std::size_t i = 0; i < samples.size(); ++i) {
            const Eigen::Matrix3d r = samples[i].camera_to_world.linear();
            ASSERT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-9);
            ASSERT_NEAR(r.determinant(), 1.0, 1e-9);
            EXPECT_LT(r.col(2).y(), 0.0);  // gaze slightly down
            EXPECT_GT(r.col(2).y(), -0.3);
            const double h = samples[i].camera_to_world.translation().y();
            min_h = std::min(min_h, h), max_h = std::max(max_h, h);
        }
        // Head bob: about 2 cm each way around the eye height.
        EXPECT_NEAR(0.5 * (max_h + min_h), 1.6, 0.005);
        EXPECT_GT(max_h - min_h, 0.025);
        EXPECT_LT(max_h - min_h, 0.055);
        const double speed = sim.plan(pass).style.speed;
        EXPECT_GE(speed, 1.0);
        EXPECT_LE(speed, 1.3);
    }
    // The navigate walk starts within 0.3 m of the recorded start.
    const Eigen::Vector3d a = sim.samples(Pass::record)[0].camera_to_world.translation();
    const Eigen::Vector3d b = sim.samples(Pass::navigate)[0].camera_to_world.translation();
    EXPECT_LT(Eigen::Vector2d(a.x() - b.x(), a.z() - b.z()).norm(), 0.3 + 0.03);
}

TEST_P(Walks, ExcursionsLeaveTheRouteAndComeBack) {
    Simulation sim = make(GetParam(), 3);
    const WalkPlan& plan = sim.plan(Pass::navigate);
    ASSERT_FALSE(plan.excursions.empty());
    for (const Excursion& e : plan.excursions) {
        EXPECT_GE(std::abs(e.offset), 0.8);
        EXPECT_LE(std::abs(e.offset), 1.2);
        const double end = e.start_s + e.duration * plan.style.speed;
        EXPECT_LT(std::abs(lateral_offset(plan, end + 0.01)), 0.05);
        EXPECT_NEAR(std::abs(lateral_offset(plan, 0.5 * (e.start_s + end))), std::abs(e.offset), 1e-6);
    }
}

// Stepping round something, people veer gently (here at most 37 degrees) rather than sidestep: the
// walked path's direction over 0.2 s against the centre path's where it is nearest (parallel
// curves share their tangent there, so corners need no exception). The margin is the head's sway,
// which turns the camera's path by up to 4.5 degrees.
TEST_P(Walks, ExcursionsVeerGently) {
    for (std::uint64_t seed : {3u, 6u}) {
        Simulation sim = make(GetParam(), seed);
        const geometry::Polyline2d& centre = sim.plan(Pass::navigate).centre;
        const auto& nav = sim.samples(Pass::navigate);
        double worst = 0;
        for (std::size_t i = 3; i + 3 < nav.size(); ++i) {
            const Eigen::Vector2d a = geometry::to_ground(nav[i - 3].camera_to_world.translation());
            const Eigen::Vector2d b = geometry::to_ground(nav[i + 3].camera_to_world.translation());
            const Eigen::Vector2d along = centre.direction_at(nav[i].s);
            const double cosine = (b - a).normalized().dot(along);
            worst = std::max(worst, std::acos(std::clamp(cosine, -1.0, 1.0)) * 180 / std::numbers::pi);
        }
        EXPECT_GT(worst, 15.0) << "seed " << seed << ": no excursion seen";
        EXPECT_LT(worst, 42.0) << "seed " << seed;
    }
}

// A walker keeps their pace over the ground, also while stepping aside (they do not hurry).
TEST_P(Walks, WalkersKeepTheirPaceOverTheGround) {
    for (std::uint64_t seed : {3u, 6u}) {
        Simulation sim = make(GetParam(), seed);
        for (Pass pass : {Pass::record, Pass::navigate}) {
            const auto& w = sim.samples(pass);
            const double speed = sim.plan(pass).style.speed;
            for (std::size_t i = 0; i + 15 < w.size(); i += 5) {
                const Eigen::Vector2d a = geometry::to_ground(w[i].camera_to_world.translation());
                const Eigen::Vector2d b = geometry::to_ground(w[i + 15].camera_to_world.translation());
                const double pace = (b - a).norm() / (w[i + 15].t - w[i].t);
                EXPECT_GT(pace, 0.9 * speed) << "seed " << seed << " frame " << i;
                EXPECT_LT(pace, 1.08 * speed) << "seed " << seed << " frame " << i;
            }
        }
    }
}

TEST_P(Walks, LabelsAgreeWithIndependentGeometry) {
    Simulation sim = make(GetParam(), 3);
    const auto& rec = sim.samples(Pass::record);
    std::vector<Eigen::Vector2d> track;
    for (const auto& w : rec)
        track.emplace_back(w.camera_to_world.translation().x(), w.camera_to_world.translation().z());
    const auto& nav = sim.samples(Pass::navigate);
    int off = 0, aligned = 0;
    for (std::size_t i = 0; i < nav.size(); ++i) {
        RenderedFrame f;
        f.camera_to_world = nav[i].camera_to_world;
        f.label = sim.label(nav[i].camera_to_world, nav[i].s, nullptr);
        const Eigen::Vector3d c = f.camera_to_world.translation();
        const Eigen::Vector2d g(c.x(), c.z());
        // Search the recorded track near the same progress (loops pass their start again).
        const double progress = nav[i].s;
        std::size_t from = 0, to = track.size();
        for (std::size_t k = 0; k < rec.size(); ++k) {
            if (rec[k].s < progress - 3.0)
                from = k;
            if (rec[k].s > progress + 3.0 && to == track.size())
                to = k + 1;
        }
        const double truth = brute_distance(track, g, from, to);
        EXPECT_NEAR(f.label.lateral_m, truth, 0.002) << "frame " << i;
        EXPECT_EQ(f.label.off_route, f.label.lateral_m > 0.60);
        off += f.label.off_route;
        // The commanded offset and the measured one differ by the head's sway and the
        // recorded walk's own sway only. In the first 2 m the start offset's along-track part can
        // put the walker behind the recorded start, whose distance is then to the start point.
        if (nav[i].s > 2.0) {
            EXPECT_NEAR(f.label.lateral_m, std::abs(nav[i].lateral), 0.08) << "frame " << i;
        }
        // Angle to the route 1.5 m ahead: positive when the route lies to the right. Where the
        // walker faces along the route while off to one side, the route is ahead on the other
        // side, at about atan(lateral / 1.5) on straight stretches.
        // The route's own direction there (the designed polyline, away from corners).
        const geometry::Polyline2d designed(named_route(GetParam()));
        const Eigen::Vector2d along = designed.direction_at(designed.project(g).arc_length);
        const Eigen::Vector3d z = f.camera_to_world.linear().col(2);
        const Eigen::Vector2d heading = Eigen::Vector2d(z.x(), z.z()).normalized();
        const double misalign = std::acos(std::clamp(heading.dot(along), -1.0, 1.0)) * 180 / std::numbers::pi;
        if (f.label.lateral_m > 0.3 && misalign < 5) {
            EXPECT_EQ(f.label.angle_to_route_deg > 0, f.label.signed_lateral_m < 0)
                << "frame " << i << " angle " << f.label.angle_to_route_deg << " signed "
                << f.label.signed_lateral_m;
            if (GetParam() == "straight") {
                const double expected = std::atan2(f.label.lateral_m, 1.5) * 180 / std::numbers::pi;
                // The recorded walk's sway turns its path up to 4.5 degrees at the point nearest the
                // walker, which moves that point along the route by lateral * sin(4.5) (1.3 degrees at
                // 0.8 m aside).
                EXPECT_NEAR(std::abs(f.label.angle_to_route_deg), expected, misalign + 2.0) << "frame " << i;
            }
            ++aligned;
        }
    }
    EXPECT_GT(off, 5);
    EXPECT_GE(aligned, 2);
}

TEST_P(Walks, ObstacleDistanceAndBoxMatchTheBoard) {
    Simulation sim = make(GetParam(), 3);
    ASSERT_FALSE(sim.obstacles().empty());
    int checked = 0;
    for (std::size_t i = 0; i < sim.frame_count(Pass::navigate); i += 2) {
        const RenderedFrame f = sim.frame(Pass::navigate, i);
        for (const ObstacleInView& v : f.label.obstacles) {
            const Obstacle& o = sim.obstacles()[static_cast<std::size_t>(v.obstacle)];
            const Eigen::Vector2d along(o.facing.y(), -o.facing.x());
            const Eigen::Vector3d c = f.camera_to_world.translation();
            double best = 1e9;
            for (int k = 0; k <= 1000; ++k) {
                const Eigen::Vector2d p = o.centre + (k / 1000.0 - 0.5) * o.width * along;
                best = std::min(best, (p - Eigen::Vector2d(c.x(), c.z())).norm());
            }
            EXPECT_NEAR(v.distance_m, best, 0.002);
            // The visible box lies inside the projection of the board's corners.
            const camera::PinholeCamera cam = sim.camera().pinhole();
            double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
            bool all_in_front = true;
            for (int k = 0; k < 4; ++k) {
                const Eigen::Vector2d g = o.centre + ((k & 1) ? 0.5 : -0.5) * o.width * along;
                const Eigen::Vector3d p(g.x(), (k & 2) ? o.height : 0.0, g.y());
                const Eigen::Vector3d pc = f.camera_to_world.inverse() * p;
                all_in_front = all_in_front && pc.z() > 0.1;
                const Eigen::Vector2d px = cam.project(pc);
                x0 = std::min(x0, px.x()), y0 = std::min(y0, px.y()), x1 = std::max(x1, px.x()),
                y1 = std::max(y1, px.y());
            }
            if (!all_in_front)
                continue;
            EXPECT_GE(v.box.x, std::floor(x0) - 1);
            EXPECT_GE(v.box.y, std::floor(y0) - 1);
            EXPECT_LE(v.box.x + v.box.width - 1, std::ceil(x1) + 1);
            EXPECT_LE(v.box.y + v.box.height - 1, std::ceil(y1) + 1);
            ++checked;
        }
    }
    EXPECT_GT(checked, 10);
}

INSTANTIATE_TEST_SUITE_P(Routes, Walks, ::testing::Values("straight", "L", "U", "square", "zigzag"));

TEST(RoundedPath, StaysNearTheRouteAndIsEvenlySampled) {
    const auto route = named_route("L");
    const auto path = rounded_path(route, 0.7, 0.02);
    const geometry::Polyline2d line(route);
    for (std::size_t i = 1; i < path.size(); ++i) {
        EXPECT_LE((path[i] - path[i - 1]).norm(), 0.0201);
        EXPECT_LT(line.project(path[i]).distance, 0.7 * (std::sqrt(2.0) - 1) + 1e-3);
    }
    EXPECT_TRUE(path.front().isApprox(route.front()));
    EXPECT_TRUE(path.back().isApprox(route.back()));
}

}  // namespace
}  // namespace blindnav::sim
