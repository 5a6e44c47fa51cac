#include "core/sim/walker.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <opencv2/core.hpp>

#include "core/geometry/ground_plane.hpp"

namespace blindnav::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double smoothstep(double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x * x * (3 - 2 * x);
}

// Ground position at arc length s along the centre path (before head sway).
Eigen::Vector2d ground_at(const WalkPlan& plan, double s) {
    const Eigen::Vector2d dir = plan.centre.direction_at(s);
    Eigen::Vector2d g = plan.centre.point_at(s) + lateral_offset(plan, s) * geometry::right_of(dir);
    // Along-track start offset fades with the sideways one.
    const double fade = 1.0 - smoothstep(s / 2.0);
    return g + fade * plan.start_offset.y() * dir;
}

// Arc length along the centre path reached at time t. A person keeps their pace over the ground:
// stepping aside slows their progress along the route instead of speeding them up. The table
// integrates dt = |dg/ds| ds / speed, with |dg/ds| taken over 5 cm because the offset point steps
// at each vertex of the rounded path. On the centre line itself progress is speed * t exactly.
class Progress {
  public:
    explicit Progress(const WalkPlan& plan) : speed_(plan.style.speed), length_(plan.centre.length()) {
        const bool on_centre = plan.excursions.empty() && plan.start_offset.isZero();
        if (on_centre)
            return;
        constexpr double kHalfSpan = 0.025;
        const int steps = static_cast<int>(std::ceil(length_ / kStep));
        times_.push_back(0);
        for (int k = 1; k <= steps; ++k) {
            const double from = (k - 1) * kStep, to = std::min(length_, k * kStep);
            const double mid = 0.5 * (from + to);
            const double a = std::max(0.0, mid - kHalfSpan), b = std::min(length_, mid + kHalfSpan);
            const double stretch = b > a ? (ground_at(plan, b) - ground_at(plan, a)).norm() / (b - a) : 1.0;
            times_.push_back(times_.back() + (to - from) * stretch / speed_);
        }
    }

    double duration() const { return times_.empty() ? length_ / speed_ : times_.back(); }

    double arc_length_at(double t) const {
        if (times_.empty())
            return std::clamp(speed_ * t, 0.0, length_);
        if (t <= 0)
            return 0;
        const auto it = std::upper_bound(times_.begin(), times_.end(), t);
        if (it == times_.end())
            return length_;
        const std::size_t k = static_cast<std::size_t>(it - times_.begin());
        const double u = (t - times_[k - 1]) / (times_[k] - times_[k - 1]);
        return std::min(length_, (static_cast<double>(k - 1) + u) * kStep);
    }

  private:
    static constexpr double kStep = 0.01;  // m of route per table entry
    double speed_, length_;
    std::vector<double> times_;  // time at arc length k * kStep
};

struct BodyState {
    Eigen::Vector2d ground;
    double s;
    double lateral;
};

BodyState body_at(const WalkPlan& plan, const Progress& progress, double t) {
    const double s = progress.arc_length_at(t);
    return {ground_at(plan, s), s, lateral_offset(plan, s)};
}

// Extra head yaw and pitch of the glances aside at time t (radians).
Eigen::Vector2d glance(const WalkPlan& plan, double t) {
    Eigen::Vector2d out = Eigen::Vector2d::Zero();
    for (const LookBurst& b : plan.looks) {
        const double u = (t - b.t) / b.duration;
        if (u <= 0 || u >= 1)
            continue;
        const double shape = std::pow(std::sin(std::numbers::pi * u), 2);
        out += shape * kDeg * Eigen::Vector2d(b.yaw_deg, b.pitch_deg);
    }
    return out;
}

Eigen::Isometry3d pose_at(const WalkPlan& plan, const Progress& progress, double t_total) {
    const HeadStyle& st = plan.style;
    // Standing first while turning on the spot, then walking (the walk's clock starts then).
    const double standing = plan.standing_s();
    const double t = t_total - standing;
    const BodyState b = body_at(plan, progress, t);
    // Heading: towards where the body will be 0.6 s later (smooth turns), plus sway.
    const BodyState ahead = body_at(plan, progress, t + 0.6);
    Eigen::Vector2d heading = ahead.ground - b.ground;
    if (heading.norm() < 1e-6)
        heading = plan.centre.direction_at(b.s);
    heading.normalize();
    if (t < 0) {
        // Still turning towards the route: from start_turn_deg off it, smoothly.
        const double off = plan.start_turn_deg * kDeg * (1.0 - smoothstep(t_total / standing));
        heading = std::cos(off) * heading + std::sin(off) * geometry::right_of(heading);
    }
    const Eigen::Vector2d looked = glance(plan, t_total);
    const double w = 2 * std::numbers::pi * st.step_rate;
    // The gait's bob and sway: none while standing, building up over the first half second.
    const double gait = standing > 0 ? smoothstep(t / 0.5) : 1.0;
    const double yaw = gait * st.yaw_sway_deg * kDeg * std::sin(0.5 * w * t + st.phase) + looked.x();
    const double pitch =
        st.pitch_deg * kDeg + gait * st.pitch_sway_deg * kDeg * std::sin(w * t + 0.7 + st.phase) + looked.y();
    const double roll = gait * st.roll_sway_deg * kDeg * std::sin(0.5 * w * t + 1.3 + st.phase);
    const Eigen::Vector2d side = geometry::right_of(heading);
    const Eigen::Vector2d g = b.ground + gait * st.sway * std::sin(0.5 * w * t + st.phase) * side;
    const double height = plan.eye_height + gait * st.bob * std::sin(w * t + st.phase);

    // Camera axes: look along the heading, then yaw (about world up), pitch and roll (camera axes).
    const Eigen::Matrix3d base = geometry::look_rotation(geometry::from_ground(heading, 0.0));
    const Eigen::Matrix3d r = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitY()).toRotationMatrix() * base *
                              Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                              Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = r;
    pose.translation() = geometry::from_ground(g, height);
    return pose;
}

}  // namespace

HeadStyle HeadStyle::random(std::uint64_t seed) {
    cv::RNG rng(seed * 2654435761ULL + 11);
    HeadStyle h;
    h.speed = rng.uniform(1.0, 1.3);
    h.step_rate = rng.uniform(1.7, 2.1);
    h.bob = rng.uniform(0.015, 0.025);
    h.sway = rng.uniform(0.01, 0.02);
    h.yaw_sway_deg = rng.uniform(1.0, 3.0);
    h.pitch_deg = rng.uniform(-12.0, -5.0);
    h.pitch_sway_deg = rng.uniform(0.5, 1.5);
    h.roll_sway_deg = rng.uniform(0.5, 1.5);
    h.phase = rng.uniform(0.0, 2 * std::numbers::pi);
    return h;
}

double excursion_ramp(double offset, double length) {
    return std::min(0.45 * length, kRampPerOffset * std::abs(offset));
}

double lateral_offset(const WalkPlan& plan, double s) {
    double lat = (1.0 - smoothstep(s / 2.0)) * plan.start_offset.x();
    for (const Excursion& e : plan.excursions) {
        const double length = e.duration * plan.style.speed;
        const double ramp = excursion_ramp(e.offset, length);
        const double u = s - e.start_s;
        if (u <= 0 || u >= length)
            continue;
        lat += e.offset * smoothstep(u / ramp) * smoothstep((length - u) / ramp);
    }
    return lat;
}

double WalkPlan::standing_s() const {
    return std::abs(start_turn_deg) / 60.0;  // 60 deg/s on average; smoothstep peaks at 1.5x that
}

std::vector<LookBurst> draw_look_bursts(const LookAroundSpec& spec, double duration, std::uint64_t seed) {
    std::vector<LookBurst> out;
    if (!(spec.every_s > 0))
        return out;
    cv::RNG rng(seed * 0x9E3779B97F4A7C15ULL + 17);
    for (double t = rng.uniform(0.5, 1.5) * spec.every_s; t < duration - 1.0;
         t += rng.uniform(0.5, 1.5) * spec.every_s) {
        LookBurst b;
        b.t = t;
        b.yaw_deg = rng.uniform(25.0, std::max(25.0, spec.max_yaw_deg)) * (rng.uniform(0, 2) == 0 ? -1 : 1);
        b.pitch_deg = rng.uniform(-spec.max_pitch_deg, spec.max_pitch_deg);
        const double rate = rng.uniform(0.5 * spec.max_rate_deg_s, spec.max_rate_deg_s);
        b.duration = std::max(0.5, std::numbers::pi * std::abs(b.yaw_deg) / rate);
        out.push_back(b);
        t += b.duration;
    }
    return out;
}

std::vector<WalkSample> walk(const WalkPlan& plan) {
    std::vector<WalkSample> out;
    const Progress progress(plan);
    const double duration = progress.duration() + plan.standing_s();
    const double dt = 1.0 / plan.fps;
    for (int i = 0;; ++i) {
        const double t = i * dt;
        if (t > duration + 1e-9)
            break;
        WalkSample w;
        w.t = t;
        const BodyState b = body_at(plan, progress, t - plan.standing_s());
        w.s = b.s;
        w.lateral = b.lateral;
        w.camera_to_world = pose_at(plan, progress, t);
        // Angular velocity from a central difference of the rotation (for motion blur).
        const double h = 0.004;
        const Eigen::Matrix3d r0 = pose_at(plan, progress, t - h).linear();
        const Eigen::Matrix3d r1 = pose_at(plan, progress, t + h).linear();
        const Eigen::AngleAxisd delta(r0.transpose() * r1);
        w.angular_velocity = delta.axis() * delta.angle() / (2 * h);
        out.push_back(w);
    }
    return out;
}

}  // namespace blindnav::sim
