#pragma once
// Button edges to gestures: press, long press (held), double press. A single press is only known
// once the double-press window has passed without a second one, so it is reported late by that
// window; a long press is reported while still held, so the user feels it was taken.

#include <map>
#include <string>
#include <vector>

namespace blindnav::drivers {

enum class Gesture { press, long_press, double_press };
const char* to_string(Gesture g);
bool gesture_from_string(const std::string& s, Gesture* g);

struct ButtonGesture {
    std::string button;
    Gesture gesture = Gesture::press;
    double t = 0;
};

struct GestureOptions {
    double long_press_s = 0.8;
    double double_press_s = 0.35;
};

class GestureDetector {
  public:
    explicit GestureDetector(GestureOptions options = {}) : options_(options) {}

    void edge(const std::string& button, bool down, double t);
    // Gestures complete at time t (call often: every few tens of ms).
    std::vector<ButtonGesture> poll(double t);

  private:
    struct State {
        bool down = false, long_fired = false, second = false, pending = false;
        double down_t = 0, released_t = 0;
    };
    GestureOptions options_;
    std::map<std::string, State> states_;
    std::vector<ButtonGesture> ready_;
};

}  // namespace blindnav::drivers
