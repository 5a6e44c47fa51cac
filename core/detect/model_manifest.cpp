#include "core/detect/model_manifest.hpp"

#include <openssl/evp.h>

#include <array>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/common/error.hpp"

namespace blindnav::detect {

std::vector<ModelEntry> load_manifest(const std::string& path) {
    std::ifstream in(path);
    if (!in)
        throw Error(path + ": cannot open the model manifest");
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        throw Error(path + ": not valid JSON: " + e.what());
    }
    std::vector<ModelEntry> out;
    try {
        for (const auto& m : j.at("models")) {
            ModelEntry e;
            e.name = m.at("name").get<std::string>();
            auto fail = [&](const std::string& what) {
                throw Error(path + ": model '" + e.name + "': " + what);
            };
            e.format = m.at("format").get<std::string>();
            if (e.format != "darknet" && e.format != "onnx")
                fail("format must be darknet or onnx");
            for (const auto& [role, f] : m.at("files").items()) {
                ModelFile file{f.at("name").get<std::string>(), f.at("sha256").get<std::string>()};
                if (file.sha256.size() != 64 ||
                    file.sha256.find_first_not_of("0123456789abcdef") != std::string::npos) {
                    fail("file " + file.name + ": sha256 must be 64 lower-case hex digits");
                }
                if (file.name.find('/') != std::string::npos || file.name == "..")
                    fail("file names must not contain '/'");
                e.files[role] = file;
            }
            const bool darknet = e.format == "darknet";
            for (const char* role : darknet ? std::vector<const char*>{"config", "weights", "names"}
                                            : std::vector<const char*>{"model", "names"}) {
                if (e.files.count(role) == 0)
                    fail(std::string("missing file '") + role + "'");
            }
            e.input_width = m.at("input").at("width").get<int>();
            e.input_height = m.at("input").at("height").get<int>();
            if (e.input_width < 32 || e.input_height < 32 || e.input_width > 2048 || e.input_height > 2048 ||
                e.input_width % 32 != 0 || e.input_height % 32 != 0) {
                fail("input size must be a multiple of 32 in [32, 2048]");
            }
            const auto& p = m.at("preprocess");
            const std::string color = p.at("color").get<std::string>();
            if (color != "rgb" && color != "bgr")
                fail("preprocess.color must be rgb or bgr");
            e.swap_rb = color == "rgb";
            e.scale = p.at("scale").get<double>();
            if (!(e.scale > 0 && e.scale <= 1))
                fail("preprocess.scale must be in (0, 1]");
            const std::string resize = p.at("resize").get<std::string>();
            if (resize == "stretch") {
                e.resize = ResizeMode::stretch;
            } else if (resize == "letterbox_top_left") {
                e.resize = ResizeMode::letterbox_top_left;
            } else {
                fail("preprocess.resize must be stretch or letterbox_top_left");
            }
            e.pad = p.value("pad", 114);
            e.layout = parse_layout(m.at("decode").get<std::string>());
            e.licence = m.at("licence").get<std::string>();
            e.url = m.at("url").get<std::string>();
            out.push_back(std::move(e));
        }
    } catch (const nlohmann::json::exception& ex) {
        throw Error(path + ": " + ex.what());
    }
    return out;
}

const ModelEntry& find_model(const std::vector<ModelEntry>& manifest, const std::string& name) {
    for (const auto& e : manifest) {
        if (e.name == name)
            return e;
    }
    std::string names;
    for (const auto& e : manifest)
        names += (names.empty() ? "" : ", ") + e.name;
    throw Error("no detector model '" + name + "' in the manifest (known: " + names + ")");
}

std::string sha256_of_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw Error(path + ": cannot open");
    EVP_MD_CTX* ctx = EVP_MD_CTX_new();
    EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr);
    std::array<char, 1 << 16> buf{};
    while (in) {
        in.read(buf.data(), buf.size());
        EVP_DigestUpdate(ctx, buf.data(), static_cast<std::size_t>(in.gcount()));
    }
    std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
    unsigned int n = 0;
    EVP_DigestFinal_ex(ctx, digest.data(), &n);
    EVP_MD_CTX_free(ctx);
    static const char* hex = "0123456789abcdef";
    std::string out;
    for (unsigned int i = 0; i < n; ++i) {
        out += hex[digest[i] >> 4];
        out += hex[digest[i] & 15];
    }
    return out;
}

void verify_model_files(const ModelEntry& entry, const std::string& dir) {
    for (const auto& [role, f] : entry.files) {
        const std::string path = (std::filesystem::path(dir) / f.name).string();
        if (!std::filesystem::exists(path))
            throw Error(path + ": missing (model '" + entry.name + "'; fetch it with models/fetch_model.sh)");
        const std::string sum = sha256_of_file(path);
        if (sum != f.sha256) {
            throw Error(path + ": checksum " + sum + " does not match the manifest's " + f.sha256 +
                        " for model '" + entry.name + "': refusing a file that is not the verified one");
        }
    }
}

}  // namespace blindnav::detect
