#include "core/trial/closed_loop.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/eval/trajectory_error.hpp"
#include "core/geometry/ground_plane.hpp"
#include "core/trial/footprints.hpp"

namespace blindnav::trial {
namespace {

double wrap_deg(double a) {
    return std::remainder(a, 360.0);
}

// How far a cue's direction is from where the route goes, degrees; nothing for cues that give none.
// A turn is judged against the way to the route 1.5 m ahead and against the route's own direction
// over the next `kTurnReachM` metres (a corner's turn is said just before the corner, when the route
// 1.5 m ahead is still straight on): it points away only when it is far from all of them.
constexpr double kTurnReachM = 3.0;
std::optional<double> pointing_error(const Instruction& in, const sim::FrameLabel& truth,
                                     const geometry::Polyline2d& route, const Eigen::Vector2d& heading) {
    if (in.action == Instruction::Action::turn) {
        double best = std::abs(wrap_deg(in.angle_deg - truth.angle_to_route_deg));
        for (double d = 0; d <= kTurnReachM; d += 0.25) {
            const double along =
                geometry::signed_angle_right(heading, route.direction_at(truth.route_s + d)) * 180 / M_PI;
            best = std::min(best, std::abs(wrap_deg(in.angle_deg - along)));
        }
        return best;
    }
    if (in.action == Instruction::Action::go_side) {
        // The route lies to the left of a walker right of it.
        const double to_route = truth.signed_lateral_m > 0 ? -90.0 : 90.0;
        return std::abs(wrap_deg(in.side * 90.0 - to_route));
    }
    return std::nullopt;
}

}  // namespace

TrialResult run_trial(sim::Simulation& simulation, session::NavigationSession& session,
                      const WalkerTraits& traits, std::uint64_t seed, const TrialOptions& o,
                      const std::function<void(double, double)>& progress) {
    const geometry::Polyline2d& route = simulation.recorded_path();
    const double fps = simulation.camera().fps;
    const double limit = o.max_seconds > 0 ? o.max_seconds : route.length() / 0.5 + 20;
    const std::vector<Footprint> walls = footprints(simulation.world(o.world));
    BlindWalker walker(traits, route.point_at(0), route.direction_at(0), simulation.spec().eye_height, seed);

    TrialResult r;
    std::vector<double> laterals;
    double route_s = 0;
    bool touching = false;
    cv::Mat grey;
    for (std::size_t frame = 0;; ++frame) {
        const double t = static_cast<double>(frame) / fps;
        walker.advance_to(t);
        // The body is a disc: a wall or an obstacle stops it where it touches.
        if (const NearestFootprint near = nearest_footprint(walls, walker.position());
            near.footprint != nullptr && near.distance < o.body_radius_m) {
            if (!touching)
                r.collisions.push_back({t, walker.position(), near.footprint->obstacle});
            touching = true;
            const Eigen::Vector2d away = walker.position() - near.closest;
            if (away.norm() > 1e-9)
                walker.push_to(near.closest + o.body_radius_m * away.normalized());
        } else {
            touching = false;
        }
        const Eigen::Isometry3d head = walker.head_pose();
        const sim::FrameLabel truth = simulation.label(head, route_s, nullptr);
        route_s = truth.route_s;
        laterals.push_back(truth.lateral_m);
        r.path.push_back(walker.position());
        r.off_route_seconds += truth.off_route ? 1 / fps : 0;

        const cv::Mat image = simulation.render(o.world, head);
        if (image.channels() == 3)
            cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
        else
            grey = image;
        const session::NavigationStep step = session.step(grey, t);
        r.lost_seconds += step.quality == guidance::PoseQuality::trusted ? 0 : 1 / fps;
        if (step.cue) {
            const Instruction in = understand(*step.cue);
            TrialCue c{t, guidance::to_string(step.cue->kind), step.cue->text, walker.position(), false, 0};
            if (const auto error = pointing_error(in, truth, route, walker.heading())) {
                c.pointed_error_deg = *error;
                c.wrong = *error > 45;
                r.wrong_cues += c.wrong;
            }
            r.arrived_said = r.arrived_said || in.action == Instruction::Action::arrived;
            r.cues.push_back(c);
            if (o.guided) {
                const double said = o.speech_seconds_per_char * static_cast<double>(step.cue->text.size());
                walker.hear(in, t + said);
            }
        }
        if (progress)
            progress(t, limit);
        const WalkerState state = walker.state();
        if (state == WalkerState::arrived || state == WalkerState::gave_up || t >= limit) {
            r.ended = state == WalkerState::arrived   ? "arrived"
                      : state == WalkerState::gave_up ? "gave_up"
                                                      : "timeout";
            r.seconds = t;
            break;
        }
    }
    r.path_m = walker.walked_m();
    r.end_distance_m = (walker.position() - route.point_at(route.length())).norm();
    r.reached = r.arrived_said && r.end_distance_m <= o.arrive_radius_m;
    r.lateral_median_m = eval::percentile(laterals, 0.5);  // a frame per walk at least
    r.lateral_p95_m = eval::percentile(laterals, 0.95);
    r.lateral_max_m = laterals.empty() ? 0 : *std::max_element(laterals.begin(), laterals.end());
    return r;
}

}  // namespace blindnav::trial
