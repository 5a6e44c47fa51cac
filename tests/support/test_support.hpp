#pragma once
// Helpers shared by the tests: temporary folders and the path of the shared real data.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace blindnav::test {

// A fresh folder removed when the object dies.
class TempDir {
  public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }
    std::string file(const std::string& name) const { return (path_ / name).string(); }

  private:
    std::filesystem::path path_;
};

// ../shared (or $BLINDNAV_SHARED), or an empty path when it is not there.
std::filesystem::path shared_dir();
// A file or folder under shared/, or empty when absent: callers GTEST_SKIP() with a message.
std::filesystem::path shared_path(const std::string& relative);

std::string read_file(const std::string& path);

// A WAV file as ALSA's `file` PCM writes it: its format and interleaved 16-bit samples (empty when
// the file is not a RIFF/WAVE file).
struct Wav {
    int channels = 0, rate = 0;
    std::vector<std::int16_t> samples;
};
Wav read_wav(const std::string& path);

struct CommandResult {
    int exit_code = -1;
    std::string out;  // stdout, with stderr appended when merge_stderr
};
// Runs a shell command (tests only: arguments are our own temp paths).
CommandResult run_command(const std::string& command, bool merge_stderr = false);
// The last non-empty line of a command's output (our tools end with one JSON line).
std::string last_line(const std::string& text);

}  // namespace blindnav::test
