#pragma once
// A Unix stream socket that takes one command per line and answers one line: the technician's and
// the tests' way to press buttons, ask for status or load maps without the hardware. Each line is
// handed to the handler on the socket's own thread; the handler must be quick and thread-safe.

#include <atomic>
#include <functional>
#include <string>
#include <thread>

namespace blindnav::drivers {

class ControlSocket {
  public:
    using Handler = std::function<std::string(const std::string& line)>;
    // Creates the socket at `path` (a stale one is replaced; mode 0660). Throws blindnav::Error.
    ControlSocket(std::string path, Handler handler);
    ~ControlSocket();
    ControlSocket(const ControlSocket&) = delete;
    ControlSocket& operator=(const ControlSocket&) = delete;

    const std::string& path() const { return path_; }

  private:
    void run();

    std::string path_;
    Handler handler_;
    int listen_fd_ = -1;
    int wake_[2] = {-1, -1};
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

// Client side (tools and tests): sends one line, returns the answer. Throws blindnav::Error.
std::string send_control_command(const std::string& path, const std::string& line, int timeout_ms = 5000);

}  // namespace blindnav::drivers
