#include "daemon/map_store.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/common/error.hpp"
#include "core/mapfile/map_file.hpp"

namespace blindnav::daemon {

namespace fs = std::filesystem;

bool valid_map_name(const std::string& name) {
    if (name.empty() || name.size() > 40 || name.front() == '-')
        return false;
    return std::all_of(name.begin(), name.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
    });
}

std::vector<std::uint8_t> read_file_nofollow(const std::string& path, std::uintmax_t max_bytes) {
    const int fd = open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0)
        throw Error(path + ": cannot open (" + std::strerror(errno) + ")");
    struct stat st {};
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        throw Error(path + ": not a regular file");
    }
    if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
        close(fd);
        throw Error(path + ": too large (" + std::to_string(st.st_size) + " bytes, limit " +
                    std::to_string(max_bytes) + ")");
    }
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(st.st_size));
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = read(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            close(fd);
            throw Error(path + ": read failed");
        }
        done += static_cast<std::size_t>(n);
    }
    close(fd);
    return bytes;
}

MapStore::MapStore(std::string dir, std::uintmax_t max_map_bytes)
    : dir_(std::move(dir)), max_bytes_(max_map_bytes) {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (!fs::is_directory(dir_))
        throw Error("map store " + dir_ + ": cannot create the folder (" + ec.message() + ")");
}

std::vector<std::string> MapStore::list() const {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir_, ec)) {
        if (!e.is_regular_file() || e.is_symlink() || e.path().extension() != ".map")
            continue;
        const std::string name = e.path().stem().string();
        if (valid_map_name(name))
            names.push_back(name);
    }
    std::sort(names.begin(), names.end());
    return names;
}

bool MapStore::contains(const std::string& name) const {
    return valid_map_name(name) && fs::is_regular_file(fs::path(dir_) / (name + ".map"));
}

std::string MapStore::path_of(const std::string& name) const {
    if (!valid_map_name(name))
        throw Error("'" + name + "' is not a valid map name (a-z, 0-9, - and _, at most 40)");
    return (fs::path(dir_) / (name + ".map")).string();
}

std::string MapStore::next_free_name() const {
    for (int n = 1;; ++n) {
        const std::string name = "route-" + std::to_string(n);
        if (!contains(name))
            return name;
    }
}

ImportResult MapStore::import_from(const std::string& folder) {
    ImportResult result;
    struct stat st {};
    if (lstat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
        result.refused.push_back({folder, "not a folder"});
        return result;
    }
    std::error_code ec;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(folder, ec)) {
        if (e.is_symlink() || !e.is_regular_file() || e.path().extension() != ".map")
            continue;
        files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
        // File names on a stick are anyone's: lower-case them and refuse what is still not plain.
        std::string name = file.stem().string();
        std::transform(name.begin(), name.end(), name.begin(),
                       [](unsigned char c) { return c == ' ' ? '-' : static_cast<char>(std::tolower(c)); });
        if (!valid_map_name(name)) {
            result.refused.push_back({file.filename().string(), "the name must be a-z, 0-9, - and _"});
            continue;
        }
        try {
            const auto bytes = read_file_nofollow(file.string(), max_bytes_);
            mapfile::decode(bytes.data(), bytes.size(), file.filename().string());  // full validation
            mapfile::write_atomically(path_of(name), bytes);
            result.imported.push_back(name);
        } catch (const std::exception& e) {
            result.refused.push_back({file.filename().string(), e.what()});
        }
    }
    return result;
}

std::vector<std::string> MapStore::export_to(const std::string& folder) const {
    std::vector<std::string> copied;
    struct stat st {};
    if (lstat(folder.c_str(), &st) != 0) {
        if (mkdir(folder.c_str(), 0755) != 0)
            throw Error(folder + ": cannot create (" + std::strerror(errno) + ")");
    } else if (!S_ISDIR(st.st_mode)) {
        throw Error(folder + ": not a folder");
    }
    for (const std::string& name : list()) {
        const fs::path target = fs::path(folder) / (name + ".map");
        if (fs::exists(fs::symlink_status(target)))
            continue;
        mapfile::write_atomically(target.string(), read_file_nofollow(path_of(name), max_bytes_));
        copied.push_back(name);
    }
    return copied;
}

}  // namespace blindnav::daemon
