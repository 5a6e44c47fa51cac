#pragma once
// Procedural surface materials and photo decals. Everything is drawn from a cv::RNG seeded by the
// caller, so a scene's textures are the same bytes for the same seed.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace blindnav::sim {

enum class Material { plaster, brick, tiles, wood, paving, concrete, photo_wall, blank };

Material parse_material(const std::string& name);
const char* to_string(Material m);

// Photographs used as texture sources, as grey and colour copies.
struct PhotoLibrary {
    std::vector<cv::Mat> colour;  // CV_8UC3
    std::vector<cv::Mat> grey;    // CV_8UC1
    std::vector<std::string> names;
    bool empty() const { return colour.empty(); }
};

// Loads every readable .jpg/.jpeg/.png of `dir` (sorted by name); an empty library when the folder
// is absent. Large photos are downscaled to at most 1024 px.
PhotoLibrary load_photos(const std::string& dir);

// A grey texture of `size` texels for a surface of the given material. `texels_per_metre` sets the
// physical scale of bricks, tiles and posters. Photos, when present, are mixed in as posters,
// crops and stains; without them the result is procedural only (and still deterministic).
// `posters`: hang framed photo crops (walls); floors and ceilings get none.
cv::Mat make_material(Material m, cv::Size size, double texels_per_metre, const PhotoLibrary& photos,
                      cv::RNG& rng, bool posters = true);

// Fractal value noise in [0, 1] (sum of octaves of smoothly upsampled random grids).
cv::Mat fractal_noise(cv::Size size, double base_cell, int octaves, cv::RNG& rng);

}  // namespace blindnav::sim
