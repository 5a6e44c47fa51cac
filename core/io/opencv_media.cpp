#include "core/io/opencv_media.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <vector>

#include "core/common/error.hpp"

namespace blindnav::io {
namespace {

// Where the plugin is looked for, in order: $BLINDNAV_MEDIA_PLUGIN; where it is installed beside
// the running executable (its own prefix, so that another installation's plugin is never taken);
// the build tree (both paths set by CMake).
std::vector<std::string> plugin_candidates() {
    std::vector<std::string> paths;
    if (const char* env = std::getenv("BLINDNAV_MEDIA_PLUGIN"); env != nullptr && *env != '\0')
        paths.emplace_back(env);
    std::error_code error;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
    if (!error)
        paths.push_back((exe.parent_path() / BLINDNAV_MEDIA_PLUGIN_FROM_BINDIR).lexically_normal().string());
    paths.emplace_back(BLINDNAV_MEDIA_PLUGIN_BUILT);
    return paths;
}

OpenCvMedia* load() {
    std::ostringstream tried;
    for (const std::string& path : plugin_candidates()) {
        // Never closed: the codecs stay loaded for the life of the process, as if linked.
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (handle == nullptr) {
            tried << "\n  " << dlerror();
            continue;
        }
        using Entry = OpenCvMedia* (*)();
        auto entry = reinterpret_cast<Entry>(dlsym(handle, "blindnav_opencv_media"));
        if (entry == nullptr) {
            tried << "\n  " << path << ": no blindnav_opencv_media entry point";
            continue;
        }
        return entry();
    }
    throw Error(
        "video files and images other than PNG and JPEG need OpenCV's codecs, through "
        "libblindnav_opencv_media.so, which could not be loaded (reinstall blindnav, or set "
        "BLINDNAV_MEDIA_PLUGIN):" +
        tried.str());
}

}  // namespace

OpenCvMedia& opencv_media() {
    static std::once_flag once;
    static OpenCvMedia* media = nullptr;
    std::call_once(once, [] { media = load(); });  // a throw leaves the flag unset: tried again next time
    return *media;
}

}  // namespace blindnav::io
