#pragma once
// A person walking a route with a camera on their glasses: speed 1.0-1.3 m/s, head bob at the
// step rate, sway, a slightly lowered gaze and smooth turns. The record pass follows the centre
// line; the navigate pass starts a little off, steps aside now and then and comes back.

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/geometry/polyline.hpp"
#include "core/sim/scene_spec.hpp"

namespace blindnav::sim {

struct HeadStyle {
    double speed = 1.15;        // m/s
    double step_rate = 1.9;     // steps per second
    double bob = 0.02;          // m, vertical, at the step rate
    double sway = 0.015;        // m, sideways, at half the step rate
    double yaw_sway_deg = 2.0;  // at half the step rate
    double pitch_deg = -8.0;    // gaze below the horizon
    double pitch_sway_deg = 1.0;
    double roll_sway_deg = 1.0;
    double phase = 0;  // radians

    static HeadStyle random(std::uint64_t seed);
};

struct WalkSample {
    double t = 0;        // seconds from the start
    double s = 0;        // arc length travelled along the centre path
    double lateral = 0;  // commanded offset from the centre path (> 0 right)
    Eigen::Isometry3d camera_to_world = Eigen::Isometry3d::Identity();
    Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // camera frame, rad/s
};

// One glance aside: the head turns by yaw_deg (> 0 right) and pitch_deg and back, as
// sin^2 over `duration` seconds (peak rate pi * amplitude / duration).
struct LookBurst {
    double t = 0, duration = 1;
    double yaw_deg = 0, pitch_deg = 0;
};

// Bursts over a walk of `duration` seconds, drawn from `spec` (none when spec.every_s is 0).
std::vector<LookBurst> draw_look_bursts(const LookAroundSpec& spec, double duration, std::uint64_t seed);

struct WalkPlan {
    geometry::Polyline2d centre;  // the rounded centre path
    HeadStyle style;
    double eye_height = 1.6;
    double fps = 30;
    std::vector<Excursion> excursions;
    Eigen::Vector2d start_offset = Eigen::Vector2d::Zero();  // fades out over the first metres
    double start_turn_deg = 0;                               // turned on the spot first (WalkerSpec)
    std::vector<LookBurst> looks;
    // Seconds spent turning on the spot before walking off.
    double standing_s() const;
};

// Camera poses at 1/fps from the start until the end of the path, at the style's speed over the
// ground (so an excursion takes a little longer than the route length it spans / speed).
std::vector<WalkSample> walk(const WalkPlan& plan);

// An excursion steps out over this many metres of route per metre of offset, and back the same:
// the path then veers at most atan(1.5 / 2) = 37 degrees off the route (smoothstep's steepest
// slope is 1.5). People stepping round someone start a couple of metres ahead; a steeper veer
// (1 m aside over 0.9 m, as here before) also turns the camera onto walls the recording never saw.
inline constexpr double kRampPerOffset = 2.0;

// Metres of route over which an excursion of `offset` metres, spanning `length` metres of route,
// steps out (and back): kRampPerOffset per metre, at most 0.45 of the excursion.
double excursion_ramp(double offset, double length);

// Lateral offset commanded at arc length s (excursions plus the fading start offset).
double lateral_offset(const WalkPlan& plan, double s);

}  // namespace blindnav::sim
