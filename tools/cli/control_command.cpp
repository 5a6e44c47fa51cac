// `blindnav control`: talks to a running blindnavd through its control socket, for the field
// technician and for scripted runs (the demo, benchmarks). Each argument is one step:
//   status | action NAME [ARG] | replay PATH | button NAME down|up | sync | quit   (sent as they are)
//   press NAME [long|double]   a button gesture, as fingers do it (down, hold, up)
//   wait                       until the replayed sequence has been taken in full
//   sleep SECONDS

#include <chrono>
#include <iostream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/common/error.hpp"
#include "drivers/buttons/control_socket.hpp"
#include "tools/cli/commands.hpp"

namespace blindnav::cli {
namespace {

using namespace std::chrono_literals;

struct ControlArgs {
    std::string socket = "/run/blindnav/control.sock";
    std::vector<std::string> steps;
    double timeout_s = 600;
};

std::string send(const ControlArgs& a, const std::string& line) {
    const std::string answer = drivers::send_control_command(a.socket, line, 60000);
    if (answer.rfind("error", 0) == 0)
        throw Error("blindnavd refused '" + line + "': " + answer);
    return answer;
}

void press(const ControlArgs& a, const std::string& button, const std::string& kind) {
    const auto tap = [&](std::chrono::milliseconds hold) {
        send(a, "button " + button + " down");
        std::this_thread::sleep_for(hold);
        send(a, "button " + button + " up");
    };
    if (kind == "long") {
        tap(1200ms);
    } else if (kind == "double") {
        tap(80ms);
        std::this_thread::sleep_for(120ms);
        tap(80ms);
    } else if (kind.empty() || kind == "press") {
        tap(100ms);
    } else {
        throw Error("press " + button + " " + kind + ": the gesture is press, long or double");
    }
    std::this_thread::sleep_for(500ms);  // the gesture is complete after the double-press window
    send(a, "sync");
}

void wait_replay(const ControlArgs& a) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.timeout_s);
    while (std::chrono::steady_clock::now() < end) {
        const auto s = nlohmann::json::parse(send(a, "status"));
        const std::string source = s.at("source");
        if (source == "error" || source == "failed")
            throw Error("the replay could not be read (see the daemon's log)");
        if (source == "ended" && s.at("frames").at("processed") == s.at("frames").at("captured") &&
            s.at("actions_pending") == 0)
            return;
        std::this_thread::sleep_for(200ms);
    }
    throw Error("the replay did not finish within " + std::to_string(a.timeout_s) + " s");
}

void run(const ControlArgs& a) {
    for (const std::string& step : a.steps) {
        std::istringstream in(step);
        std::string verb, x, y;
        in >> verb >> x >> y;
        if (verb == "press") {
            press(a, x, y);
        } else if (verb == "wait") {
            wait_replay(a);
        } else if (verb == "sleep") {
            std::this_thread::sleep_for(std::chrono::duration<double>(std::stod(x)));
        } else {
            const std::string answer = send(a, step);
            if (verb == "status")
                std::cout << answer << std::endl;
        }
    }
}

}  // namespace

void add_control_command(CLI::App& app) {
    auto a = std::make_shared<ControlArgs>();
    CLI::App* cmd = app.add_subcommand("control", "send commands to a running blindnavd (control socket)");
    cmd->add_option("--socket", a->socket, "the daemon's control socket");
    cmd->add_option("--timeout", a->timeout_s, "longest wait for a replay, seconds");
    cmd->add_option("steps", a->steps,
                    "steps: status | action NAME [ARG] | replay PATH | press BUTTON [long|double] | wait | "
                    "sleep S | sync | quit")
        ->required();
    cmd->callback([a] { run(*a); });
}

}  // namespace blindnav::cli
