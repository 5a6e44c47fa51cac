#pragma once
// The detector model manifest (models/manifest.json): per model its format, files with sha256,
// input size, preprocessing and output layout. A model is used only when every file's checksum
// matches the manifest.

#include <map>
#include <string>
#include <vector>

#include "core/detect/decoders.hpp"

namespace blindnav::detect {

enum class ResizeMode { stretch, letterbox_top_left };

struct ModelFile {
    std::string name, sha256;
};

struct ModelEntry {
    std::string name;
    std::string format;                      // darknet | onnx
    std::map<std::string, ModelFile> files;  // role (config, weights, model, names) -> file
    int input_width = 0, input_height = 0;
    bool swap_rb = false;  // true: the network wants RGB
    double scale = 1.0;
    ResizeMode resize = ResizeMode::stretch;
    int pad = 114;
    OutputLayout layout = OutputLayout::darknet_yolo;
    std::string licence, url;
};

// Reads and validates a manifest; throws blindnav::Error naming the file and the entry.
std::vector<ModelEntry> load_manifest(const std::string& path);
const ModelEntry& find_model(const std::vector<ModelEntry>& manifest, const std::string& name);

// SHA-256 of a file, lower-case hex (OpenSSL's libcrypto: a vetted implementation).
std::string sha256_of_file(const std::string& path);
// Checks every file of `entry` in `dir`; throws blindnav::Error naming the first that is missing or
// does not match.
void verify_model_files(const ModelEntry& entry, const std::string& dir);

}  // namespace blindnav::detect
