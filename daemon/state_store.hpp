#pragma once
// What the daemon remembers across restarts: the chosen map, the last mode, the direction. Written
// atomically on every change; an unreadable file is reported and replaced by defaults (the user
// then hears the daemon start idle, not guide on a half-read state).

#include <string>

namespace blindnav::daemon {

struct PersistentState {
    std::string map;            // empty: none chosen
    std::string mode = "idle";  // idle | verify | navigate (record is never resumed)
    bool reverse = false;
};

// `warning` (if given) is set when the file existed but could not be used.
PersistentState load_state(const std::string& path, std::string* warning = nullptr);
void save_state(const std::string& path, const PersistentState& state);

}  // namespace blindnav::daemon
