#pragma once
// The navigate events, one JSON object per line (the format the guidance issue fixes): a "frame"
// object per camera frame and a "cue" object per cue. Shared by `blindnav navigate` and the daemon,
// so a replayed walk and a live one can be compared line by line.

#include <nlohmann/json.hpp>

#include "core/guidance/cue_policy.hpp"
#include "core/session/navigation_session.hpp"

namespace blindnav::session {

nlohmann::ordered_json frame_event(const NavigationStep& step, double metres_per_unit);
nlohmann::ordered_json cue_event(const guidance::Cue& cue);

}  // namespace blindnav::session
