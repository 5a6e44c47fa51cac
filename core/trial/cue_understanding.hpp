#pragma once
// What a walker who hears a cue understands from it: the spoken words in each direction style of the
// cue policy (words, clock face, degrees), with the cue's side (its pan and vibration) where the
// words give none. A closed-loop trial's walker acts only on this: it never reads the map, the
// route or its own true pose.

#include <optional>
#include <string>

#include "core/guidance/cue_policy.hpp"

namespace blindnav::trial {

struct Instruction {
    enum class Action {
        none,           // nothing to do (progress, a gap of the route, a cue not understood)
        turn,           // change heading by angle_deg now (> 0 right)
        turn_ahead,     // a turn comes in distance_m: nothing to do yet
        go_side,        // off the route: go towards `side` until told "Back on route"
        back_on_route,  // stop going aside
        stop,           // stop ("Position lost", "Finding position"), and turn slowly when told
        resume,         // walk on ("Position found", "Next part of the route found")
        obstacle,       // something ahead at distance_m
        arrived,        // the end of the route
    };
    Action action = Action::none;
    double angle_deg = 0;      // turn: as said (clock, degrees) or as a person takes the words
    bool slight = false;       // "bear": a small change, 20-40 degrees for the words style
    bool turn_slowly = false;  // stop: "... and turn slowly" on the spot (else stand still)
    int side = 0;              // -1 left, +1 right, 0 none said
    double distance_m = 0;
};

const char* to_string(Instruction::Action action);

// The instruction in `cue`. "Turn left" is taken as -90 degrees, "bear left" as -30 and "turn
// around" as 180 towards the cue's side (a walker's own error is added by the walker).
Instruction understand(const guidance::Cue& cue);

}  // namespace blindnav::trial
