#include "tests/support/test_support.hpp"

#include <sys/wait.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

namespace blindnav::test {

TempDir::TempDir() {
    std::random_device rd;
    const auto base = std::filesystem::temp_directory_path();
    for (int attempt = 0; attempt < 100; ++attempt) {
        auto candidate = base / ("blindnav-test-" + std::to_string(rd()));
        if (std::filesystem::create_directory(candidate)) {
            path_ = candidate;
            return;
        }
    }
    throw std::runtime_error("cannot create a temporary folder");
}

TempDir::~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
}

std::filesystem::path shared_dir() {
    const char* env = std::getenv("BLINDNAV_SHARED");
    std::filesystem::path p =
        env != nullptr ? std::filesystem::path(env) : std::filesystem::path(BLINDNAV_SHARED_DIR);
    std::error_code ec;
    return std::filesystem::is_directory(p, ec) ? p : std::filesystem::path();
}

std::filesystem::path shared_path(const std::string& relative) {
    const auto dir = shared_dir();
    if (dir.empty()) {
        return {};
    }
    std::error_code ec;
    const auto p = dir / relative;
    return std::filesystem::exists(p, ec) ? p : std::filesystem::path();
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

Wav read_wav(const std::string& path) {
    const std::string b = read_file(path);
    Wav w;
    if (b.size() < 12 || b.compare(0, 4, "RIFF") != 0 || b.compare(8, 4, "WAVE") != 0)
        return w;
    std::size_t p = 12;
    while (p + 8 <= b.size()) {
        std::uint32_t size;
        std::memcpy(&size, b.data() + p + 4, 4);
        if (b.compare(p, 4, "fmt ") == 0 && p + 16 <= b.size()) {
            std::uint16_t channels;
            std::uint32_t rate;
            std::memcpy(&channels, b.data() + p + 10, 2);
            std::memcpy(&rate, b.data() + p + 12, 4);
            w.channels = channels;
            w.rate = static_cast<int>(rate);
        } else if (b.compare(p, 4, "data") == 0) {
            const std::size_t n = std::min<std::size_t>(size, b.size() - p - 8) / 2;
            w.samples.resize(n);
            std::memcpy(w.samples.data(), b.data() + p + 8, n * 2);
        }
        p += 8 + size + (size & 1);
    }
    return w;
}

CommandResult run_command(const std::string& command, bool merge_stderr) {
    CommandResult r;
    const std::string full = command + (merge_stderr ? " 2>&1" : "");
    std::FILE* pipe = popen(full.c_str(), "r");
    if (pipe == nullptr) {
        return r;
    }
    char buffer[4096];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) {
        r.out.append(buffer, n);
    }
    const int status = pclose(pipe);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

std::string last_line(const std::string& text) {
    std::size_t end = text.find_last_not_of("\n");
    if (end == std::string::npos) {
        return "";
    }
    const std::size_t start = text.rfind('\n', end);
    return text.substr(start == std::string::npos ? 0 : start + 1,
                       end - (start == std::string::npos ? 0 : start + 1) + 1);
}

}  // namespace blindnav::test
