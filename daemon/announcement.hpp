#pragma once
// One thing for the user to hear and feel: a guidance cue, or the daemon's own word (mode changes,
// map saved, camera disconnected). Lower priority numbers are more urgent; the guidance cues keep
// the cue policy's numbers (obstacle 0, lost 1, ...), the daemon's messages sit beside them.

#include <chrono>
#include <string>

#include "core/guidance/cue_policy.hpp"

namespace blindnav::daemon {

struct Announcement {
    std::string kind;  // a cue kind (off_route, turn, ...) or: mode, status, map, camera, error
    std::string text;
    std::string earcon, haptic;
    int priority = 5;
    double pan = 0;
    double t = 0;                                      // the frame's time, when it comes from one
    std::chrono::steady_clock::time_point captured{};  // when its frame was captured (latency)
};

// System messages: urgent ones (camera gone, errors) rank with "lost"; the rest with turns.
constexpr int kUrgentPriority = 1;
constexpr int kInfoPriority = 4;

inline Announcement from_cue(const guidance::Cue& c) {
    return {guidance::to_string(c.kind), c.text, c.earcon, c.haptic, c.priority, c.pan, c.t, {}};
}

inline Announcement say(std::string kind, std::string text, int priority = kInfoPriority,
                        std::string earcon = "mode", std::string haptic = "short") {
    return {std::move(kind), std::move(text), std::move(earcon), std::move(haptic), priority, 0, 0, {}};
}

}  // namespace blindnav::daemon
