#include "core/guidance/cue_policy.hpp"

#include <algorithm>
#include <cmath>

namespace blindnav::guidance {
namespace {

int priority_of(CueKind k) {
    switch (k) {
        case CueKind::obstacle:
            return 0;
        case CueKind::lost:
            return 1;
        case CueKind::gap:
            return 1;
        case CueKind::off_route:
            return 2;
        case CueKind::relocalized:
            return 3;
        case CueKind::back_on_route:
            return 3;
        case CueKind::turn:
            return 4;
        case CueKind::arrived:
            return 4;
        case CueKind::progress:
            return 5;
    }
    return 5;
}

Cue make(CueKind kind, double t, std::string text, std::string earcon, std::string haptic) {
    // The side a cue points to is the side its vibration is on.
    const double pan = haptic.rfind("left", 0) == 0 ? -1.0 : haptic.rfind("right", 0) == 0 ? 1.0 : 0.0;
    return Cue{kind, t, std::move(text), priority_of(kind), std::move(earcon), std::move(haptic), pan};
}

std::string metres(double m) {
    return std::to_string(static_cast<int>(std::lround(m))) + (std::lround(m) == 1 ? " metre" : " metres");
}

std::string capitalized(std::string s) {
    if (!s.empty() && s[0] >= 'a' && s[0] <= 'z')
        s[0] = static_cast<char>(s[0] - 'a' + 'A');
    return s;
}

std::optional<Cue> turn_cue(NextStep s, double angle_deg, DirectionWords words, double t) {
    // The words follow the classification (what the user must do); clock and degrees give the angle.
    auto said = [&](double fallback_deg, bool slight) {
        const double a = (angle_deg > 0) == (fallback_deg > 0) ? angle_deg : fallback_deg;
        return capitalized(say_turn(words == DirectionWords::words ? fallback_deg : a, words, slight));
    };
    switch (s) {
        case NextStep::left:
            return make(CueKind::turn, t, said(-90, false), "turn_left", "left_double");
        case NextStep::right:
            return make(CueKind::turn, t, said(90, false), "turn_right", "right_double");
        case NextStep::slight_left:
            return make(CueKind::turn, t, said(-30, true), "bear_left", "left_single");
        case NextStep::slight_right:
            return make(CueKind::turn, t, said(30, true), "bear_right", "right_single");
        case NextStep::turn_around:
            return make(CueKind::turn, t, said(angle_deg >= 0 ? 180 : -180, false), "turn_around",
                        "both_long");
        default:
            return std::nullopt;
    }
}

}  // namespace

const char* to_string(DirectionWords w) {
    switch (w) {
        case DirectionWords::words:
            return "words";
        case DirectionWords::clock:
            return "clock";
        case DirectionWords::degrees:
            return "degrees";
    }
    return "words";
}

std::optional<DirectionWords> direction_words_from(const std::string& name) {
    for (DirectionWords w : {DirectionWords::words, DirectionWords::clock, DirectionWords::degrees}) {
        if (name == to_string(w))
            return w;
    }
    return std::nullopt;
}

std::string say_turn(double angle_deg, DirectionWords words, bool slight) {
    const char* verb = slight ? "bear" : "turn";
    const double m = std::abs(angle_deg);
    switch (words) {
        case DirectionWords::clock: {
            // Straight ahead is 12 o'clock, right 3, behind 6, left 9.
            int hour = static_cast<int>(std::lround(angle_deg / 30.0)) % 12;
            if (hour <= 0)
                hour += 12;
            return std::string(verb) + " to " + std::to_string(hour) + " o'clock";
        }
        case DirectionWords::degrees: {
            if (m >= 165)
                return "turn around";
            const long rounded = std::lround(m / 10.0) * 10;  // a walker cannot turn finer than that
            return std::string(verb) + (angle_deg > 0 ? " right " : " left ") + std::to_string(rounded) +
                   " degrees";
        }
        case DirectionWords::words:
            break;
    }
    if (m >= 150)
        return "turn around";
    return std::string(verb) + (angle_deg > 0 ? " right" : " left");
}

const char* to_string(CueKind k) {
    switch (k) {
        case CueKind::obstacle:
            return "obstacle";
        case CueKind::lost:
            return "lost";
        case CueKind::gap:
            return "gap";
        case CueKind::relocalized:
            return "relocalized";
        case CueKind::off_route:
            return "off_route";
        case CueKind::back_on_route:
            return "back_on_route";
        case CueKind::turn:
            return "turn";
        case CueKind::arrived:
            return "arrived";
        case CueKind::progress:
            return "progress";
    }
    return "?";
}

bool CuePolicy::due(CueKind kind, double t) const {
    return t - last_time_[static_cast<int>(kind)] >= options_.repeat_interval_s;
}

std::optional<Cue> CuePolicy::choose(double t, std::optional<Cue> c) {
    if (!c)
        return std::nullopt;
    // A more urgent cue still playing is never cut off; this one is dropped, not queued. Nor is a
    // turn cut off by another: "Bear left" and 0.1 s later "Turn right" (a corner said as the
    // heading drifted) left a closed-loop walker acting on both; the second is said once the
    // first has ended, if it still holds.
    if (t < playing_until_ &&
        (playing_priority_ < c->priority || (c->kind == CueKind::turn && playing_kind_ == CueKind::turn)))
        return std::nullopt;
    playing_until_ = t + options_.speech_seconds_per_char * static_cast<double>(c->text.size()) + 0.3;
    playing_priority_ = c->priority;
    playing_kind_ = c->kind;
    last_time_[static_cast<int>(c->kind)] = t;
    last_ = c;
    return c;
}

int CuePolicy::route_side(const Guidance& g) const {
    auto side = [](double angle_deg) { return angle_deg > 0 ? 1 : -1; };
    if (g.turn_ahead && g.turn_ahead->distance_m < options_.search_corner_m)
        return side(g.turn_ahead->angle_deg);
    if (announced_turn_s_ >= 0 && g.route_s >= announced_turn_s_ &&
        g.route_s < announced_turn_s_ + options_.search_corner_m)
        return side(announced_turn_angle_);
    if (std::abs(g.heading_error_deg) >= options_.search_heading_deg)
        return side(g.heading_error_deg);
    return 0;
}

std::optional<Cue> CuePolicy::update(double t, PoseQuality quality, const Guidance& g,
                                     const std::optional<ObstacleWarning>& obstacle) {
    // Candidates in order of urgency; the first one that is due wins this frame.
    std::optional<Cue> pick;
    std::optional<double> turn_ahead_picked;  // the turn whose "In N metres" cue is this frame's pick
    std::optional<double> corner_picked;      // the announced corner whose turn is this frame's pick
    bool search_picked = false;               // the pick asks the lost user to turn slowly
    auto offer = [&](std::optional<Cue> c) {
        if (!pick && c)
            pick = std::move(c);
    };
    const bool new_obstacle =
        obstacle && (!warned_ || (obstacle->where - warned_->where).norm() > options_.other_obstacle_m ||
                     obstacle->distance_m < 0.5 * warned_->distance_m);
    if (obstacle && (due(CueKind::obstacle, t) || new_obstacle)) {
        offer(make(CueKind::obstacle, t, obstacle->what + " ahead, " + metres(obstacle->distance_m),
                   "obstacle", "both_fast"));
    }
    const bool trusted = quality == PoseQuality::trusted;
    if (g.at_gap) {
        // Guidance pauses: neither "lost" (the place is not mapped, and the user knows) nor any
        // route cue until the next part is found.
        if (!announced_gap_ || t - last_time_[static_cast<int>(CueKind::gap)] >= options_.gap_reminder_s) {
            offer(make(CueKind::gap, t,
                       announced_gap_ ? "Gap in the route. Guidance paused."
                                      : "The route has a gap here. Guidance pauses until the next part.",
                       "lost", "long"));
        }
        last_quality_ = quality;
        std::optional<Cue> played = choose(t, pick);
        if (played && played->kind == CueKind::gap)
            announced_gap_ = true;
        if (played && played->kind == CueKind::obstacle)
            warned_ = obstacle;
        return played;
    }
    if (announced_gap_ && trusted) {
        offer(make(CueKind::relocalized, t, "Next part of the route found", "found", "short"));
    }
    if (!trusted) {
        // Said at once when the position is lost, then reminded; low confidence counts as lost for
        // guidance (nothing is guessed), but is only announced after the first trusted fix.
        // The reminder of a position lost after a fix asks for a slow turn toward the route, the
        // first one as soon as the user has stopped.
        const bool searching = ever_trusted_ && search_side_ != 0;
        const double since_lost_cue = t - last_time_[static_cast<int>(CueKind::lost)];
        if (!announced_lost_ && (ever_trusted_ || quality == PoseQuality::lost)) {
            offer(make(CueKind::lost, t,
                       ever_trusted_ ? "Position lost. Stop and wait." : "Finding position. Wait.", "lost",
                       "long"));
        } else if (announced_lost_ && searching &&
                   (due(CueKind::lost, t) || (!search_said_ && since_lost_cue >= options_.search_after_s))) {
            const bool right = search_side_ > 0;
            if (!pick)
                search_picked = true;
            offer(make(CueKind::lost, t, std::string("Still lost. Turn slowly ") + (right ? "right" : "left"),
                       "lost", right ? "right_long" : "left_long"));
        } else if (announced_lost_ && due(CueKind::lost, t)) {
            offer(make(CueKind::lost, t,
                       ever_trusted_ ? "Position lost. Stop and wait." : "Finding position. Wait.", "lost",
                       "long"));
        }
    } else {
        if (announced_lost_)
            offer(make(CueKind::relocalized, t, "Position found", "found", "short"));
        ever_trusted_ = true;
    }
    last_quality_ = quality;
    if (trusted && g.valid)
        search_side_ = route_side(g);

    if (trusted && g.valid) {
        if (g.off_route && (!off_route_ || due(CueKind::off_route, t))) {
            offer(make(CueKind::off_route, t,
                       std::string("Off route, go ") + (g.signed_lateral_m > 0 ? "left" : "right"),
                       "off_route", g.signed_lateral_m > 0 ? "left_long" : "right_long"));
        }
        if (!g.off_route && off_route_)
            offer(make(CueKind::back_on_route, t, "Back on route", "on_route", "short"));
        // The pace along the route over the last second says when to say "arrived".
        progress_.emplace_back(t, g.route_s);
        while (progress_.size() > 2 && t - progress_.front().first > 1.0)
            progress_.pop_front();
        const double span = progress_.back().first - progress_.front().first;
        const double pace =
            span > 0.5 ? std::clamp((progress_.back().second - progress_.front().second) / span, 0.0, 2.0)
                       : 0.0;
        const bool arriving = g.arrived || (g.last_part && g.turn_ahead == std::nullopt &&
                                            g.route_left < pace * options_.arrive_lead_s);
        if (arriving && !arrived_)
            offer(make(CueKind::arrived, t, "You have arrived", "arrived", "triple"));
        // A turn is said once it has held a few frames and differs from the last one said.
        if (g.next_step == pending_step_) {
            ++pending_frames_;
        } else {
            pending_step_ = g.next_step;
            pending_frames_ = 1;
        }
        // Before a corner that was announced, a turn of the heading its way is the corner itself.
        const bool right = pending_step_ == NextStep::right || pending_step_ == NextStep::slight_right;
        const bool left = pending_step_ == NextStep::left || pending_step_ == NextStep::slight_left;
        // So is one just past it (the user turns there, and a moment later).
        const bool before_corner =
            g.turn_ahead && g.turn_ahead->s == announced_turn_s_ &&
            g.turn_ahead->distance_m < options_.corner_hold_m &&
            ((right && g.turn_ahead->angle_deg > 0) || (left && g.turn_ahead->angle_deg < 0));
        const bool past_corner =
            announced_turn_s_ >= 0 && g.route_s >= announced_turn_s_ &&
            g.route_s < announced_turn_s_ + options_.corner_pass_m &&
            ((right && announced_turn_angle_ > 0) || (left && announced_turn_angle_ < 0));
        const bool at_announced_corner = before_corner || past_corner;
        if (!g.off_route && !at_announced_corner && pending_frames_ >= options_.turn_confirm_frames &&
            pending_step_ != said_step_ && (pending_step_ == NextStep::straight || due(CueKind::turn, t))) {
            if (pending_step_ == NextStep::straight) {
                said_step_ = NextStep::straight;  // silence is "keep going"
            } else if (auto c = turn_cue(pending_step_, g.heading_error_deg, options_.directions, t)) {
                offer(c);
            }
        }
        // The announced corner itself, once, as the user comes to it: timed by the user's pace, so
        // that the turn, said and acted on, is made at the corner rather than metres past it.
        if (!g.off_route && g.turn_ahead && g.turn_ahead->s == announced_turn_s_ &&
            g.turn_ahead->s != corner_said_s_) {
            const double a = g.turn_ahead->angle_deg;
            const NextStep step = std::abs(a) >= 150 ? NextStep::turn_around
                                  : std::abs(a) < 45
                                      ? (a > 0 ? NextStep::slight_right : NextStep::slight_left)
                                      : (a > 0 ? NextStep::right : NextStep::left);
            std::optional<Cue> c = turn_cue(step, a, options_.directions, t);
            // Its lead: the time to say it, then corner_lead_s to hear, react and be halfway round.
            const double lead = c ? options_.speech_seconds_per_char * static_cast<double>(c->text.size()) +
                                        options_.corner_lead_s
                                  : 0;
            if (c && g.turn_ahead->distance_m < std::max(options_.corner_now_min_m, pace * lead)) {
                if (!pick)
                    corner_picked = g.turn_ahead->s;
                offer(c);
            }
        }
        // The route's next turn, once, a few metres ahead: time to slow down and find the corner.
        if (!g.off_route && g.turn_ahead && g.turn_ahead->s != announced_turn_s_ &&
            g.turn_ahead->distance_m <= options_.turn_ahead_m &&
            g.turn_ahead->distance_m >= options_.turn_ahead_min_m) {
            const TurnAhead& ahead = *g.turn_ahead;
            const bool slight = std::abs(ahead.angle_deg) < 45;
            Cue c = make(CueKind::turn, t,
                         "In " + metres(ahead.distance_m) + ", " +
                             say_turn(ahead.angle_deg, options_.directions, slight),
                         "turn_ahead", "none");
            c.pan = ahead.angle_deg > 0 ? 0.5 : -0.5;  // a hint of the side, softer than the turn itself
            if (!pick)
                turn_ahead_picked = ahead.s;
            offer(c);
        }
        if (next_progress_s_ < 0)
            next_progress_s_ = g.route_s + options_.progress_every_m;
        if (g.route_s >= next_progress_s_ && g.route_left > options_.progress_every_m / 2) {
            offer(make(CueKind::progress, t, metres(g.route_left) + " to go", "progress", "none"));
        }
    }
    std::optional<Cue> played = choose(t, pick);
    if (played) {
        // What was said is now known to the user.
        if (played->kind == CueKind::obstacle)
            warned_ = obstacle;
        if (played->kind == CueKind::lost)
            announced_lost_ = true;
        if (search_picked)
            search_said_ = true;
        if (played->kind == CueKind::relocalized) {
            announced_lost_ = false;
            search_said_ = false;
            announced_gap_ = false;
        }
        if (played->kind == CueKind::off_route)
            off_route_ = true;
        if (played->kind == CueKind::back_on_route)
            off_route_ = false;
        if (played->kind == CueKind::arrived)
            arrived_ = true;
        if (corner_picked) {
            corner_said_s_ = *corner_picked;
            said_step_ = pending_step_;
        } else if (turn_ahead_picked) {
            announced_turn_s_ = *turn_ahead_picked;
            announced_turn_angle_ = g.turn_ahead ? g.turn_ahead->angle_deg : 0;
            last_time_[static_cast<int>(CueKind::turn)] = -1e9;  // the turn itself may follow soon
        } else if (played->kind == CueKind::turn) {
            said_step_ = pending_step_;
        }
        if (played->kind == CueKind::progress)
            next_progress_s_ = g.route_s + options_.progress_every_m;
    }
    return played;
}

}  // namespace blindnav::guidance
