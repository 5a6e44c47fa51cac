#include "core/trial/cue_understanding.hpp"

#include <algorithm>
#include <cctype>
#include <regex>

namespace blindnav::trial {
namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

int side_of(const guidance::Cue& cue) {
    return cue.pan > 0 ? 1 : cue.pan < 0 ? -1 : 0;
}

// A turn phrase: "turn left", "bear right", "turn around", "turn to 9 o'clock", "bear left 30 degrees".
std::optional<Instruction> turn_phrase(const std::string& words, int fallback_side) {
    static const std::regex clock(R"((turn|bear) to (\d+) o'clock)");
    static const std::regex degrees(R"((turn|bear) (left|right) (\d+) degrees)");
    static const std::regex plain(R"((turn|bear) (left|right))");
    std::smatch m;
    Instruction in;
    in.action = Instruction::Action::turn;
    if (words.find("turn around") != std::string::npos) {
        in.side = fallback_side;
        in.angle_deg = fallback_side < 0 ? -180 : 180;
        return in;
    }
    if (std::regex_search(words, m, clock)) {
        const int hour = std::stoi(m[2].str());
        if (hour < 1 || hour > 12)
            return std::nullopt;
        // 12 straight ahead, 3 right, 6 behind, 9 left.
        in.angle_deg = hour <= 6 ? 30.0 * hour : 30.0 * (hour - 12);
        in.slight = m[1].str() == "bear";
        in.side = in.angle_deg > 0 ? 1 : in.angle_deg < 0 ? -1 : 0;
        return in;
    }
    if (std::regex_search(words, m, degrees)) {
        in.side = m[2].str() == "right" ? 1 : -1;
        in.angle_deg = in.side * std::stod(m[3].str());
        in.slight = m[1].str() == "bear";
        return in;
    }
    if (std::regex_search(words, m, plain)) {
        in.slight = m[1].str() == "bear";
        in.side = m[2].str() == "right" ? 1 : -1;
        in.angle_deg = in.side * (in.slight ? 30.0 : 90.0);
        return in;
    }
    return std::nullopt;
}

}  // namespace

const char* to_string(Instruction::Action a) {
    switch (a) {
        case Instruction::Action::none:
            return "none";
        case Instruction::Action::turn:
            return "turn";
        case Instruction::Action::turn_ahead:
            return "turn_ahead";
        case Instruction::Action::go_side:
            return "go_side";
        case Instruction::Action::back_on_route:
            return "back_on_route";
        case Instruction::Action::stop:
            return "stop";
        case Instruction::Action::resume:
            return "resume";
        case Instruction::Action::obstacle:
            return "obstacle";
        case Instruction::Action::arrived:
            return "arrived";
    }
    return "none";
}

Instruction understand(const guidance::Cue& cue) {
    const std::string words = lower(cue.text);
    const int side = side_of(cue);
    static const std::regex ahead(R"(^in (\d+) metres?, (.*)$)");
    static const std::regex obstacle(R"(ahead, (\d+) metres?)");
    std::smatch m;
    Instruction in;
    if (std::regex_search(words, m, ahead)) {
        if (auto turn = turn_phrase(m[2].str(), side)) {
            in = *turn;
            in.action = Instruction::Action::turn_ahead;
            in.distance_m = std::stod(m[1].str());
        }
        return in;
    }
    if (words.rfind("off route, go ", 0) == 0) {
        in.action = Instruction::Action::go_side;
        in.side = words.find("left") != std::string::npos ? -1 : 1;
        return in;
    }
    if (words.rfind("back on route", 0) == 0) {
        in.action = Instruction::Action::back_on_route;
        return in;
    }
    if (words.find("arrived") != std::string::npos) {
        in.action = Instruction::Action::arrived;
        return in;
    }
    if (words.find("position found") != std::string::npos ||
        words.find("next part of the route found") != std::string::npos) {
        in.action = Instruction::Action::resume;
        return in;
    }
    // A gap of the route ("Guidance pauses") is walked on with help, or straight on: no action.
    if (words.find("wait") != std::string::npos || words.find("stop") != std::string::npos ||
        words.find("lost") != std::string::npos) {
        in.action = Instruction::Action::stop;
        in.turn_slowly = words.find("turn slowly") != std::string::npos;
        in.side = side;
        return in;
    }
    if (std::regex_search(words, m, obstacle)) {
        in.action = Instruction::Action::obstacle;
        in.distance_m = std::stod(m[1].str());
        in.side = side;
        return in;
    }
    if (auto turn = turn_phrase(words, side))
        return *turn;
    return in;
}

}  // namespace blindnav::trial
