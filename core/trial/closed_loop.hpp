#pragma once
// One closed-loop walk: a simulated blind walker (blind_walker.hpp) stands at the start of a
// recorded route; each frame the scene is rendered from its head, the frame goes through the
// navigate session the daemon runs (localization, guidance, the cue policy), and the cues that come
// out, once said, are all the walker gets. The walk is judged against the simulator's truth: did it
// arrive, how far off the route it went, what it bumped into, which cues pointed the wrong way.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/session/navigation_session.hpp"
#include "core/sim/simulation.hpp"
#include "core/trial/blind_walker.hpp"

namespace blindnav::trial {

struct TrialOptions {
    bool guided = true;  // false: the walker hears nothing (the baseline that shows what guidance adds)
    sim::Pass world = sim::Pass::record;  // the world walked: record (no obstacles) or navigate
    double arrive_radius_m = 1.0;         // reached: "arrived" said and this near the route's end
    double body_radius_m = 0.25;          // passing nearer a wall or an obstacle is a collision
    // The walk ends at this many seconds; 0: the route's length at 0.5 m/s plus 20 s.
    double max_seconds = 0;
    double speech_seconds_per_char = 0.065;  // a cue is heard once said (the cue policy's pace)
};

struct TrialCue {
    double t = 0;  // when it was said
    std::string kind, text;
    Eigen::Vector2d where = Eigen::Vector2d::Zero();  // the walker's true ground position then
    // A turn or side cue that pointed more than 45 degrees away from the route, judged against the
    // truth when it was said: a side cue against the side the route lies on; a turn against the
    // way to the route 1.5 m ahead and the route's direction over the next 3 m (closed_loop.cpp).
    bool wrong = false;
    double pointed_error_deg = 0;
};

struct Collision {
    double t = 0;
    Eigen::Vector2d where = Eigen::Vector2d::Zero();
    int obstacle = -1;  // -1: a wall or other structure
};

struct TrialResult {
    bool reached = false;       // ended within arrive_radius_m of the end, told "arrived"
    bool arrived_said = false;  // the walker was told it had arrived
    std::string ended;          // "arrived", "gave_up" (lost for too long) or "timeout"
    double seconds = 0, path_m = 0;
    double lateral_median_m = 0, lateral_p95_m = 0, lateral_max_m = 0;
    double off_route_seconds = 0;  // truly more than 0.6 m off the recorded path
    double lost_seconds = 0;       // the session gave no trusted pose
    double end_distance_m = 0;     // from the route's end, where the walk ended
    std::vector<Collision> collisions;
    std::vector<TrialCue> cues;
    int wrong_cues = 0;
    std::vector<Eigen::Vector2d> path;  // the walker's true ground positions, one per frame
};

// Walks `simulation`'s route (the record pass's path is the route) guided by `session`, whose map
// was recorded in the same scene. `progress`, when given, is told the walk's time and its limit.
TrialResult run_trial(sim::Simulation& simulation, session::NavigationSession& session,
                      const WalkerTraits& traits, std::uint64_t seed, const TrialOptions& options = {},
                      const std::function<void(double, double)>& progress = {});

}  // namespace blindnav::trial
