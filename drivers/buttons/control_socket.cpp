#include "drivers/buttons/control_socket.hpp"

#include <cerrno>
#include <cstring>
#include <map>

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "core/common/error.hpp"

namespace blindnav::drivers {
namespace {

constexpr std::size_t kMaxLine = 4096;
constexpr std::size_t kMaxClients = 8;

sockaddr_un address_of(const std::string& path) {
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    if (path.size() >= sizeof a.sun_path)
        throw Error("control socket: path too long: " + path);
    std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
    return a;
}

bool write_all(int fd, const std::string& s) {
    std::size_t done = 0;
    while (done < s.size()) {
        const ssize_t n = ::send(fd, s.data() + done, s.size() - done, MSG_NOSIGNAL);
        if (n <= 0) {
            if (n < 0 && errno == EINTR)
                continue;
            return false;
        }
        done += static_cast<std::size_t>(n);
    }
    return true;
}

}  // namespace

ControlSocket::ControlSocket(std::string path, Handler handler)
    : path_(std::move(path)), handler_(std::move(handler)) {
    const sockaddr_un a = address_of(path_);
    struct stat st {};
    if (lstat(path_.c_str(), &st) == 0) {
        if (!S_ISSOCK(st.st_mode))
            throw Error("control socket: " + path_ + " exists and is not a socket");
        unlink(path_.c_str());  // left by a daemon that did not stop cleanly
    }
    listen_fd_ = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (listen_fd_ < 0 || bind(listen_fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 ||
        listen(listen_fd_, 4) != 0) {
        const std::string why = std::strerror(errno);
        if (listen_fd_ >= 0)
            close(listen_fd_);
        throw Error("control socket: cannot listen on " + path_ + " (" + why + ")");
    }
    chmod(path_.c_str(), 0660);
    if (pipe2(wake_, O_CLOEXEC) != 0) {
        close(listen_fd_);
        throw Error("control socket: pipe failed");
    }
    thread_ = std::thread([this] { run(); });
}

ControlSocket::~ControlSocket() {
    stop_.store(true);
    const char c = 0;
    [[maybe_unused]] const ssize_t n = write(wake_[1], &c, 1);
    thread_.join();
    close(listen_fd_);
    close(wake_[0]);
    close(wake_[1]);
    unlink(path_.c_str());
}

void ControlSocket::run() {
    std::map<int, std::string> clients;  // fd -> partial line
    while (!stop_.load()) {
        std::vector<pollfd> fds{{wake_[0], POLLIN, 0}, {listen_fd_, POLLIN, 0}};
        for (const auto& [fd, _] : clients)
            fds.push_back({fd, POLLIN, 0});
        if (poll(fds.data(), fds.size(), 500) < 0 && errno != EINTR)
            break;
        if (fds[0].revents)
            break;
        if ((fds[1].revents & POLLIN) && clients.size() < kMaxClients) {
            const int c = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
            if (c >= 0)
                clients[c];
        }
        for (std::size_t i = 2; i < fds.size(); ++i) {
            if (!fds[i].revents)
                continue;
            const int fd = fds[i].fd;
            char buf[512];
            const ssize_t n = read(fd, buf, sizeof buf);
            bool drop = n <= 0;
            if (!drop) {
                std::string& pending = clients[fd];
                pending.append(buf, static_cast<std::size_t>(n));
                std::size_t nl;
                while (!drop && (nl = pending.find('\n')) != std::string::npos) {
                    std::string line = pending.substr(0, nl);
                    pending.erase(0, nl + 1);
                    if (!line.empty() && line.back() == '\r')
                        line.pop_back();
                    std::string answer;
                    try {
                        answer = handler_(line);
                    } catch (const std::exception& e) {
                        answer = std::string("error ") + e.what();
                    }
                    drop = !write_all(fd, answer + "\n");
                }
                if (pending.size() > kMaxLine) {
                    write_all(fd, "error line too long\n");
                    drop = true;
                }
            }
            if (drop) {
                close(fd);
                clients.erase(fd);
            }
        }
    }
    for (const auto& [fd, _] : clients)
        close(fd);
}

std::string send_control_command(const std::string& path, const std::string& line, int timeout_ms) {
    const sockaddr_un a = address_of(path);
    const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0 || connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
        const std::string why = std::strerror(errno);
        if (fd >= 0)
            close(fd);
        throw Error("control socket " + path + ": " + why);
    }
    if (!write_all(fd, line + "\n")) {
        close(fd);
        throw Error("control socket " + path + ": send failed");
    }
    std::string answer;
    while (answer.find('\n') == std::string::npos) {
        pollfd p{fd, POLLIN, 0};
        if (poll(&p, 1, timeout_ms) <= 0) {
            close(fd);
            throw Error("control socket " + path + ": no answer");
        }
        char buf[512];
        const ssize_t n = read(fd, buf, sizeof buf);
        if (n <= 0)
            break;
        answer.append(buf, static_cast<std::size_t>(n));
    }
    close(fd);
    if (auto nl = answer.find('\n'); nl != std::string::npos)
        answer.resize(nl);
    return answer;
}

}  // namespace blindnav::drivers
