#pragma once
// Where the offline tools find detector models and their manifest.

#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>

#include "core/common/error.hpp"

namespace blindnav::cli {

inline std::string default_manifest() {
    for (const char* p : {"models/manifest.json", "../models/manifest.json"}) {
        if (std::filesystem::exists(p))
            return p;
    }
    return BLINDNAV_SOURCE_DIR "/models/manifest.json";
}

// --model is a manifest name (looked up in $BLINDNAV_MODELS, then ../shared/models) or a folder
// whose name is a manifest name.
inline std::pair<std::string, std::string> resolve_model(const std::string& model) {
    namespace fs = std::filesystem;
    if (fs::is_directory(model)) {
        fs::path p = fs::path(model).lexically_normal();
        if (p.filename().empty())
            p = p.parent_path();  // a trailing slash
        return {p.filename().string(), model};
    }
    for (const std::string& base :
         {std::string(std::getenv("BLINDNAV_MODELS") ? std::getenv("BLINDNAV_MODELS") : ""),
          std::string("../shared/models"), std::string(BLINDNAV_SOURCE_DIR "/../shared/models")}) {
        if (!base.empty() && fs::is_directory(fs::path(base) / model))
            return {model, (fs::path(base) / model).string()};
    }
    throw Error("model '" + model +
                "' not found: give its folder, or set BLINDNAV_MODELS to the folder holding it");
}

}  // namespace blindnav::cli
