#pragma once
// The device's route maps: one folder, one `NAME.map` per route. Names are short and plain
// ([a-z0-9_-], up to 40 characters) so that no name can reach outside the folder, and so that
// they can be spoken. Imports are validated in full (the map file's own checks) before they are
// copied in atomically; nothing from outside is ever executed or followed through a link.

#include <cstdint>
#include <string>
#include <vector>

namespace blindnav::daemon {

bool valid_map_name(const std::string& name);

struct ImportResult {
    std::vector<std::string> imported;                         // names now in the store
    std::vector<std::pair<std::string, std::string>> refused;  // file name, reason
};

class MapStore {
  public:
    // Creates the folder if needed. Throws blindnav::Error when it cannot.
    MapStore(std::string dir, std::uintmax_t max_map_bytes);

    const std::string& dir() const { return dir_; }
    std::vector<std::string> list() const;  // sorted
    bool contains(const std::string& name) const;
    // The path of a stored map; throws blindnav::Error for an invalid name.
    std::string path_of(const std::string& name) const;
    // "route-N" with the smallest unused N.
    std::string next_free_name() const;

    // Imports every `*.map` regular file directly in `folder` (links and sub-folders are ignored).
    // A map that fails validation is refused and the store keeps what it had.
    ImportResult import_from(const std::string& folder);
    // Copies every stored map missing from `folder` into it (atomically); returns the names copied.
    std::vector<std::string> export_to(const std::string& folder) const;

  private:
    std::string dir_;
    std::uintmax_t max_bytes_;
};

// Reads a regular file without following a link, at most `max_bytes`. Throws blindnav::Error.
std::vector<std::uint8_t> read_file_nofollow(const std::string& path, std::uintmax_t max_bytes);

}  // namespace blindnav::daemon
