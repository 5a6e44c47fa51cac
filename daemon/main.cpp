// blindnavd: the navigation daemon the glasses run, started by systemd (Type=notify).
//   blindnavd --config /etc/blindnav/blindnavd.yaml
// It tells systemd when it is ready and feeds the watchdog only while its pipeline makes progress,
// so that a hung daemon is restarted. SIGTERM ends the current mode properly (a recording is saved).

#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <thread>

#include <systemd/sd-daemon.h>
#include <CLI/CLI.hpp>

#include "core/common/error.hpp"
#include "daemon/config.hpp"
#include "daemon/daemon.hpp"
#include "drivers/buttons/control_socket.hpp"

namespace {

std::atomic<bool> g_stop{false};

void on_signal(int) {
    g_stop.store(true);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app("blindnavd: navigation aid daemon (record, verify and navigate route maps)");
    std::string config_path = "/etc/blindnav/blindnavd.yaml";
    bool check_only = false;
    app.add_option("--config", config_path, "configuration file (YAML)");
    app.add_flag("--check-config", check_only, "validate the configuration and exit");
    CLI11_PARSE(app, argc, argv);

    std::signal(SIGTERM, on_signal);
    std::signal(SIGINT, on_signal);
    try {
        const blindnav::daemon::DaemonConfig config = blindnav::daemon::load_config(config_path);
        if (check_only) {
            std::cout << config_path << ": configuration is valid" << std::endl;
            return 0;
        }
        const auto start = std::chrono::steady_clock::now();
        blindnav::daemon::Daemon daemon(config, std::cout);
        std::unique_ptr<blindnav::drivers::ControlSocket> control;
        if (!config.control_socket.empty()) {
            control = std::make_unique<blindnav::drivers::ControlSocket>(
                config.control_socket,
                [&daemon](const std::string& line) { return daemon.handle_command(line); });
        }
        std::cout << "blindnavd: ready in "
                  << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << " s"
                  << std::endl;
        sd_notify(0, "READY=1\nSTATUS=ready");
        std::uint64_t watchdog_usec = 0;
        const bool watchdog = sd_watchdog_enabled(0, &watchdog_usec) > 0;
        auto next_ping = std::chrono::steady_clock::now();
        while (!g_stop.load() && !daemon.quit_requested()) {
            daemon.tick();
            if (watchdog && std::chrono::steady_clock::now() >= next_ping) {
                if (daemon.healthy())
                    sd_notify(0, "WATCHDOG=1");
                next_ping = std::chrono::steady_clock::now() + std::chrono::microseconds(watchdog_usec / 3);
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        sd_notify(0, "STOPPING=1");
        std::cout << "blindnavd: stopping" << std::endl;
        control.reset();
    } catch (const blindnav::Error& e) {
        std::cerr << "blindnavd: " << e.what() << std::endl;
        sd_notifyf(0, "STATUS=failed: %s", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "blindnavd: internal error: " << e.what() << std::endl;
        return 3;
    }
    return 0;
}
