#pragma once
// Where the offline tools find the photos that texture synthetic scenes.

#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/common/error.hpp"

namespace blindnav::cli {

// `textures` when given (it must be a folder), else $BLINDNAV_PHOTOS, else ../shared/photos from the
// working folder or from the source tree; "" (procedural textures only) when `none` or nothing is found.
inline std::string find_photos(const std::string& textures, bool none) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (none)
        return "";
    if (!textures.empty()) {
        if (!fs::is_directory(textures, ec))
            throw Error(textures + ": --textures is not a folder");
        return textures;
    }
    if (const char* env = std::getenv("BLINDNAV_PHOTOS"); env != nullptr && fs::is_directory(env, ec))
        return env;
    const fs::path exe_dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
    for (const fs::path& p : {fs::path("../shared/photos"), exe_dir / "../../../shared/photos"}) {
        if (fs::is_directory(p, ec))
            return fs::weakly_canonical(p, ec).string();
    }
    return "";
}

}  // namespace blindnav::cli
