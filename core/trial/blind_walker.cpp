#include "core/trial/blind_walker.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/geometry/ground_plane.hpp"

namespace blindnav::trial {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// A turn said this soon after the walker turned where it was announced is taken as that turn.
constexpr double kSameTurnS = 4.0;

double wrap(double a) {
    return std::remainder(a, 2 * std::numbers::pi);
}

double uniform(std::mt19937_64& rng, double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
}

}  // namespace

WalkerTraits WalkerTraits::random(std::uint64_t seed) {
    std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + 3);
    WalkerTraits w;
    w.speed = uniform(rng, 0.8, 1.3);
    w.reaction_s = uniform(rng, 0.5, 1.5);
    w.veer_bias_deg_per_m = uniform(rng, -0.5, 0.5);
    w.veer_deg_per_sqrt_m = uniform(rng, 1.0, 2.0);
    w.head = sim::HeadStyle::random(seed);
    w.head.speed = w.speed;
    return w;
}

const char* to_string(WalkerState s) {
    switch (s) {
        case WalkerState::waiting:
            return "waiting";
        case WalkerState::walking:
            return "walking";
        case WalkerState::stopped:
            return "stopped";
        case WalkerState::arrived:
            return "arrived";
        case WalkerState::gave_up:
            return "gave_up";
    }
    return "waiting";
}

BlindWalker::BlindWalker(const WalkerTraits& traits, const Eigen::Vector2d& start,
                         const Eigen::Vector2d& heading, double eye_height, std::uint64_t seed)
    : traits_(traits),
      rng_(seed * 0xD1B54A32D192ED03ULL + 17),
      position_(start),
      heading_(std::atan2(heading.y(), heading.x())),
      target_heading_(heading_),
      eye_height_(eye_height) {}

void BlindWalker::hear(const Instruction& instruction, double heard_at) {
    if (instruction.action == Instruction::Action::none)
        return;
    if (instruction.action == Instruction::Action::turn_ahead) {
        // "In 4 metres": counted from where it is said (the walker's steps from then on), so acted
        // on now rather than after the reaction time.
        act(instruction, t_);
        return;
    }
    pending_.emplace_back(heard_at + traits_.reaction_s, instruction);
}

double BlindWalker::turn_taken(double said_deg, bool slight) {
    double deg = said_deg;
    // The words "bear left" say no angle: a person takes 20-40 degrees.
    if (slight && std::abs(said_deg) == 30.0)
        deg = (said_deg > 0 ? 1 : -1) * uniform(rng_, traits_.bear_min_deg, traits_.bear_max_deg);
    return deg * (1 + uniform(rng_, -traits_.turn_error, traits_.turn_error)) * kDeg;
}

void BlindWalker::turn_by(const Instruction& in) {
    target_heading_ = heading_ + turn_taken(in.angle_deg, in.slight);
    aside_rad_ = 0;  // a new direction replaces going aside
}

void BlindWalker::act(const Instruction& in, double t) {
    if (state_ == WalkerState::arrived || state_ == WalkerState::gave_up)
        return;
    using Action = Instruction::Action;
    switch (in.action) {
        case Action::turn: {
            // "In 4 metres, turn right" ... "Turn right": one turn. Made early when still pending,
            // not again when just made.
            const int side = in.angle_deg > 0 ? 1 : -1;
            if (ahead_ && (ahead_->second.angle_deg > 0 ? 1 : -1) == side) {
                turn_by(ahead_->second);  // the announced angle, as the walker understood it
                ahead_.reset();
                ahead_side_done_ = side;
                ahead_done_at_ = t;
                break;
            }
            if (side == ahead_side_done_ && t - ahead_done_at_ < kSameTurnS) {
                ahead_side_done_ = 0;
                break;
            }
            turn_by(in);
            break;
        }
        case Action::turn_ahead: {
            const double error = 1 + uniform(rng_, -traits_.ahead_error, traits_.ahead_error);
            Instruction now = in;
            now.action = Action::turn;
            ahead_.emplace(walked_m_ + error * in.distance_m, now);
            break;
        }
        case Action::go_side:
            if (aside_rad_ == 0) {
                aside_rad_ = in.side * traits_.side_step_deg * kDeg;
                target_heading_ = heading_ + aside_rad_;
            }
            break;
        case Action::back_on_route:
            target_heading_ -= aside_rad_;
            aside_rad_ = 0;
            break;
        case Action::stop:
            if (state_ != WalkerState::stopped) {
                state_ = WalkerState::stopped;
                stopped_at_ = t;
            }
            told_to_wait_ = true;
            resume_at_ = -1;
            // "Stop and turn slowly": on the spot, to the side said (right when none is).
            searching_rad_s_ = in.turn_slowly ? (in.side < 0 ? -1 : 1) * traits_.search_rate_deg_s * kDeg : 0;
            target_heading_ = heading_;
            break;
        case Action::resume:
            told_to_wait_ = false;
            searching_rad_s_ = 0;
            target_heading_ = heading_;
            if (state_ == WalkerState::stopped || state_ == WalkerState::waiting)
                state_ = WalkerState::walking;
            break;
        case Action::obstacle:
            if (in.distance_m < traits_.obstacle_stop_m && state_ == WalkerState::walking) {
                state_ = WalkerState::stopped;
                stopped_at_ = t;
                resume_at_ = t + traits_.obstacle_wait_s;
            }
            break;
        case Action::arrived:
            state_ = WalkerState::arrived;
            break;
        case Action::none:
            break;
    }
}

void BlindWalker::advance_to(double t) {
    while (t_ < t) {
        const double dt = std::min(1.0 / 120.0, t - t_);
        const double now = t_ + dt;
        while (!pending_.empty() && pending_.front().first <= now) {
            act(pending_.front().second, pending_.front().first);
            pending_.pop_front();
        }
        if (ahead_ && walked_m_ >= ahead_->first) {
            turn_by(ahead_->second);
            ahead_side_done_ = ahead_->second.angle_deg > 0 ? 1 : -1;
            ahead_done_at_ = now;
            ahead_.reset();
        }
        if (state_ == WalkerState::stopped && searching_rad_s_ != 0) {
            heading_ += searching_rad_s_ * dt;
            target_heading_ = heading_;
        }
        if (state_ == WalkerState::waiting && !told_to_wait_ && now >= traits_.start_wait_s)
            state_ = WalkerState::walking;
        if (state_ == WalkerState::stopped) {
            if (resume_at_ >= 0 && now >= resume_at_ && !told_to_wait_)
                state_ = WalkerState::walking;
            else if (told_to_wait_ && now - stopped_at_ > traits_.give_up_s)
                state_ = WalkerState::gave_up;
        }
        // The body turns towards its target at a bounded rate, walking on while it turns (slower
        // the more is left to turn: a turn around is made nearly on the spot).
        const double left = wrap(target_heading_ - heading_);
        const double step =
            std::clamp(left, -traits_.turn_rate_deg_s * kDeg * dt, traits_.turn_rate_deg_s * kDeg * dt);
        heading_ += step;
        target_heading_ = heading_ + wrap(target_heading_ - heading_);
        if (state_ == WalkerState::walking) {
            const double speed =
                traits_.speed * std::clamp(1.0 - std::abs(left) / std::numbers::pi, 0.2, 1.0);
            const double ds = speed * dt;
            // Veering: a steady curve and a random walk of the heading, per metre walked.
            const double veer =
                traits_.veer_bias_deg_per_m * kDeg * ds + traits_.veer_deg_per_sqrt_m * kDeg * std::sqrt(ds) *
                                                              std::normal_distribution<double>(0, 1)(rng_);
            heading_ += veer;
            target_heading_ += veer;
            position_ += ds * heading();
            walked_m_ += ds;
            gait_s_ += dt;
        }
        t_ = now;
    }
}

Eigen::Isometry3d BlindWalker::head_pose() const {
    const sim::HeadStyle& st = traits_.head;
    const double w = 2 * std::numbers::pi * st.step_rate;
    const double gait = state_ == WalkerState::walking ? 1.0 : 0.0;
    const double t = gait_s_;
    const double yaw = gait * st.yaw_sway_deg * kDeg * std::sin(0.5 * w * t + st.phase);
    const double pitch =
        st.pitch_deg * kDeg + gait * st.pitch_sway_deg * kDeg * std::sin(w * t + 0.7 + st.phase);
    const double roll = gait * st.roll_sway_deg * kDeg * std::sin(0.5 * w * t + 1.3 + st.phase);
    const double height = eye_height_ + gait * st.bob * std::sin(w * t + st.phase);
    const Eigen::Matrix3d base = geometry::look_rotation(geometry::from_ground(heading(), 0.0));
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitY()).toRotationMatrix() * base *
                    Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                    Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    pose.translation() = geometry::from_ground(position_, height);
    return pose;
}

}  // namespace blindnav::trial
