#pragma once
// What the user hears and feels, and when. The most urgent cue wins (obstacle > lost or a gap in the
// route > off-route > turn > progress); cues never pile up (at most one per frame, the rest are dropped, not
// queued); a kind is not repeated faster than its interval; a cue never cuts off a more urgent one that is
// still playing; "repeat last" is always available.

#include <deque>
#include <optional>
#include <string>
#include <utility>

#include <Eigen/Core>

#include "core/guidance/guide.hpp"

namespace blindnav::guidance {

enum class CueKind { obstacle, lost, gap, relocalized, off_route, back_on_route, turn, arrived, progress };
const char* to_string(CueKind kind);

struct Cue {
    CueKind kind = CueKind::progress;
    double t = 0;        // seconds
    std::string text;    // short speech
    int priority = 0;    // 0 most urgent
    std::string earcon;  // sound id for the audio driver
    std::string haptic;  // vibration pattern id for the haptic driver
    double pan = 0;      // where the sound comes from: -1 left, 0 centre, +1 right (the way to go)
};

struct ObstacleWarning {
    std::string what;  // "person", "bicycle", ...
    double distance_m = 0;
    Eigen::Vector2d where = Eigen::Vector2d::Zero();  // ground metres: tells one obstacle from another
};

// How a direction is said: "turn left", "turn to 9 o'clock" or "turn left 90 degrees" (route
// apps for blind users offer all three; some users think in clock faces).
enum class DirectionWords { words, clock, degrees };
const char* to_string(DirectionWords words);
std::optional<DirectionWords> direction_words_from(const std::string& name);

// The spoken words for a change of direction (degrees, > 0 right) in the chosen style, starting with
// a verb in lower case: "turn left", "bear to 11 o'clock", "turn right 90 degrees", "turn around".
std::string say_turn(double angle_deg, DirectionWords words, bool slight);

struct CuePolicyOptions {
    double repeat_interval_s = 4.0;  // the same kind again at most this often
    double progress_every_m = 10.0;
    int turn_confirm_frames = 6;  // a turn is said once it holds this many frames (0.2 s)
    double speech_seconds_per_char = 0.065;
    DirectionWords directions = DirectionWords::words;
    // At a gap of the route (Guidance::at_gap) guidance is paused: said once, then reminded this
    // often (the user walks it with help; "position lost" would tell them to stop for nothing).
    double gap_reminder_s = 15.0;
    // A turn of the route is announced once when it is this far ahead ("In 4 metres, turn left"),
    // unless it is already nearer than turn_ahead_min_m (the turn itself is then said).
    double turn_ahead_m = 4.0;
    double turn_ahead_min_m = 2.0;
    // Another obstacle (this far from the last one warned of) is said at once, not after the
    // repeat interval; so is the same one when it has come to half the distance it was said at.
    double other_obstacle_m = 1.0;
    // Near a corner announced ahead (nearer than this, metres, along the route) the turn cues of
    // the heading are held while they point the corner's way: the user turns at the corner as
    // announced. Said anyway, "Bear right" at 1 m before it was heard on top of the announced turn,
    // and walkers in closed-loop trials turned twice (trial/closed_loop.hpp, 2026-12-24).
    double corner_hold_m = 2.0;
    double corner_pass_m = 1.0;  // and this far past it
    // The announced corner's turn is said before the user reaches it, at their pace along the
    // route, by the time it takes to say it and this long more (to hear it, react, about a second,
    // and be halfway round), and at corner_now_min_m at the latest.
    double corner_lead_s = 1.5;
    double corner_now_min_m = 0.5;
    // "You have arrived" is said this long before the end at the user's pace along the route (and
    // at GuideOptions::arrive_m at the latest): the time to say it and to stop. Said at 0.75 m,
    // walkers stopped 1.1-1.4 m past the end in closed-loop trials.
    double arrive_lead_s = 2.0;
    // Lost for longer than repeat_interval_s, the reminder asks the user to turn slowly on the
    // spot toward where the route went from the last place known (its corner, when one was this
    // near ahead or just behind, or the route's side when the heading was this far off it): the
    // camera then sweeps views the map has. Standing still, a closed-loop walker lost facing a
    // wall after a late turn stayed lost until it gave up (U seed 3: 2 of 4 walkers, 2026-12-24).
    double search_corner_m = 3.0;
    double search_heading_deg = 20.0;
    // That reminder comes this long after the last lost cue rather than the repeat interval: the
    // walker has stopped by then (it reacts in 0.5-1.5 s), and gives up after 10 s lost, so at 4 s
    // it had 5 s left to turn at 15 deg/s (square and zigzag seed 3: one walker each gave up).
    double search_after_s = 2.0;
};

class CuePolicy {
  public:
    explicit CuePolicy(CuePolicyOptions options = {}) : options_(options) {}

    // One frame's situation; returns the cue to play now, if any.
    std::optional<Cue> update(double t, PoseQuality quality, const Guidance& g,
                              const std::optional<ObstacleWarning>& obstacle);
    std::optional<Cue> repeat_last() const { return last_; }

  private:
    std::optional<Cue> choose(double t, std::optional<Cue> candidate);
    // The side (-1 left, +1 right, 0 none) the route goes on to from a trusted frame's place.
    int route_side(const Guidance& g) const;
    bool due(CueKind kind, double t) const;

    CuePolicyOptions options_;
    std::optional<Cue> last_;
    double playing_until_ = -1;
    int playing_priority_ = 99;
    CueKind playing_kind_ = CueKind::progress;
    double last_time_[9] = {-1e9, -1e9, -1e9, -1e9, -1e9, -1e9, -1e9, -1e9, -1e9};
    PoseQuality last_quality_ = PoseQuality::trusted;
    bool ever_trusted_ = false, announced_lost_ = false, off_route_ = false, arrived_ = false;
    bool announced_gap_ = false;  // the user was told guidance pauses at a gap
    NextStep pending_step_ = NextStep::unknown, said_step_ = NextStep::straight;
    int pending_frames_ = 0;
    double next_progress_s_ = -1;
    double announced_turn_s_ = -1;                    // the turn announced ahead (its place along the route)
    double announced_turn_angle_ = 0;                 // and its angle (> 0 right)
    double corner_said_s_ = -1;                       // the corner whose turn was said at it
    int search_side_ = 0;                             // route_side() of the last trusted frame
    bool search_said_ = false;                        // "turn slowly" said since the position was lost
    std::optional<ObstacleWarning> warned_;           // the obstacle last warned of
    std::deque<std::pair<double, double>> progress_;  // (t, route_s) of the last second, trusted frames
};

}  // namespace blindnav::guidance
