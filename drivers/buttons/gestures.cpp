#include "drivers/buttons/gestures.hpp"

namespace blindnav::drivers {

const char* to_string(Gesture g) {
    switch (g) {
        case Gesture::press:
            return "press";
        case Gesture::long_press:
            return "long";
        case Gesture::double_press:
            return "double";
    }
    return "?";
}

bool gesture_from_string(const std::string& s, Gesture* g) {
    for (Gesture x : {Gesture::press, Gesture::long_press, Gesture::double_press}) {
        if (s == to_string(x)) {
            *g = x;
            return true;
        }
    }
    return false;
}

void GestureDetector::edge(const std::string& button, bool down, double t) {
    State& s = states_[button];
    if (down == s.down)
        return;  // a repeated report of the same state
    s.down = down;
    if (down) {
        s.second = s.pending && t - s.released_t <= options_.double_press_s;
        s.pending = false;
        s.down_t = t;
        s.long_fired = false;
        return;
    }
    if (s.long_fired)
        return;
    if (s.second) {
        ready_.push_back({button, Gesture::double_press, t});
        s.second = false;
        return;
    }
    s.pending = true;
    s.released_t = t;
}

std::vector<ButtonGesture> GestureDetector::poll(double t) {
    for (auto& [button, s] : states_) {
        if (s.down && !s.long_fired && t - s.down_t >= options_.long_press_s) {
            ready_.push_back({button, Gesture::long_press, t});
            s.long_fired = true;
            s.second = false;
        }
        if (s.pending && !s.down && t - s.released_t > options_.double_press_s) {
            ready_.push_back({button, Gesture::press, t});
            s.pending = false;
        }
    }
    std::vector<ButtonGesture> out;
    out.swap(ready_);
    return out;
}

}  // namespace blindnav::drivers
