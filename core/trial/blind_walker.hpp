#pragma once
// A behavioural model of a blind pedestrian for closed-loop trials: it walks, veers when nothing
// guides it, and acts on what it understands of each cue after a human reaction time, with a
// human's error. It never reads the map, the route or its own true pose; the trial moves it and
// renders what its camera sees.

#include <cstdint>
#include <deque>
#include <optional>
#include <random>

#include <Eigen/Geometry>

#include "core/sim/walker.hpp"
#include "core/trial/cue_understanding.hpp"

namespace blindnav::trial {

// Everything that makes one walker unlike another, drawn per trial from the ranges named.
struct WalkerTraits {
    double speed = 1.1;        // m/s when walking freely (0.8-1.3)
    double reaction_s = 1.0;   // from the end of a cue to acting on it (0.5-1.5)
    double turn_error = 0.15;  // a turn is taken this share too far or too short at most (uniform)
    // "Bear left" is taken as a turn of this many degrees (20-40 for each cue, uniform).
    double bear_min_deg = 20, bear_max_deg = 40;
    // Veering without guidance: a steady curve (degrees per metre walked, -0.5 to 0.5) and a random
    // walk of the heading (degrees per square root of a metre, 1-2). Published veering of blind
    // walkers is a few metres off over 20-30 m when trying to walk straight; these give a standard
    // deviation of about 1.5-3 m at 25 m.
    double veer_bias_deg_per_m = 0;
    double veer_deg_per_sqrt_m = 1.5;
    double turn_rate_deg_s = 90;    // how fast the body turns towards a new heading
    double side_step_deg = 45;      // "Off route, go left": walk this far to that side until back
    double obstacle_stop_m = 1.5;   // a warning nearer than this stops the walker
    double obstacle_wait_s = 2.0;   // then it waits this long before walking on (no side is said)
    double give_up_s = 10;          // lost this long without "Position found": gives up
    double search_rate_deg_s = 15;  // "Stop and turn slowly": turns on the spot this fast
    // "In 4 metres, turn right": the walker counts its steps and turns after this share of the
    // distance said (drawn per cue in 0.8-1.2), unless the turn is said again first.
    double ahead_error = 0.2;
    double start_wait_s = 1.0;  // stands this long at the start, listening, before walking off
    sim::HeadStyle head;        // bob, sway and gaze, as the simulator's walker

    static WalkerTraits random(std::uint64_t seed);
};

enum class WalkerState { waiting, walking, stopped, arrived, gave_up };
const char* to_string(WalkerState state);

class BlindWalker {
  public:
    // Standing at `start` (ground, metres) facing `heading` (a unit ground direction).
    BlindWalker(const WalkerTraits& traits, const Eigen::Vector2d& start, const Eigen::Vector2d& heading,
                double eye_height, std::uint64_t seed);

    // A cue heard at `heard_at` (when its speech ended); it is acted on after the reaction time.
    // A walker that ignores cues (the no-guidance baseline) is simply never told anything.
    void hear(const Instruction& instruction, double heard_at);

    // Moves the walker to time t (seconds; t grows).
    void advance_to(double t);
    // Puts the walker back at `ground` (a wall or an obstacle stopped it there).
    void push_to(const Eigen::Vector2d& ground) { position_ = ground; }

    Eigen::Isometry3d head_pose() const;  // camera to world, the simulator's world frame
    const Eigen::Vector2d& position() const { return position_; }
    Eigen::Vector2d heading() const { return {std::cos(heading_), std::sin(heading_)}; }
    WalkerState state() const { return state_; }
    double walked_m() const { return walked_m_; }
    const WalkerTraits& traits() const { return traits_; }

  private:
    void act(const Instruction& in, double t);
    void turn_by(const Instruction& turn);
    double turn_taken(double said_deg, bool slight);

    WalkerTraits traits_;
    std::mt19937_64 rng_;
    Eigen::Vector2d position_;
    double heading_ = 0;          // radians, atan2 of the ground direction (x, z)
    double target_heading_ = 0;   // where the body is turning to
    double aside_rad_ = 0;        // turned towards the route while off it
    double searching_rad_s_ = 0;  // turning on the spot while lost (0: standing still)
    // A turn said ahead: made once this far has been walked (walked_m_), unless said again first.
    std::optional<std::pair<double, Instruction>> ahead_;
    // The last turn made where "In N metres" said (its side and when): the turn said at the corner
    // soon after is that one, not another.
    int ahead_side_done_ = 0;
    double ahead_done_at_ = -1e9;
    double eye_height_ = 1.6;
    WalkerState state_ = WalkerState::waiting;
    double t_ = 0, stopped_at_ = 0, resume_at_ = -1;
    bool told_to_wait_ = false;
    double walked_m_ = 0, gait_s_ = 0;
    std::deque<std::pair<double, Instruction>> pending_;  // act at, what
};

}  // namespace blindnav::trial
