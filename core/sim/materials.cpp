#include "core/sim/materials.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "core/io/image_file.hpp"

namespace blindnav::sim {
namespace {

int irange(cv::RNG& rng, int lo, int hi) {
    return hi <= lo ? lo : rng.uniform(lo, hi);
}
double drange(cv::RNG& rng, double lo, double hi) {
    return rng.uniform(lo, hi);
}

// Multiplies the texture by a low-frequency pattern: uneven light and dirt.
void add_shading(cv::Mat& img, double strength, cv::RNG& rng) {
    cv::Mat shade = fractal_noise(img.size(), std::max(img.cols, img.rows) / 3.0, 3, rng);
    shade = 1.0 - strength + 2 * strength * shade;
    cv::Mat f;
    img.convertTo(f, CV_32F);
    f = f.mul(shade);
    f.convertTo(img, CV_8U);
}

void add_speckle(cv::Mat& img, double sigma, cv::RNG& rng) {
    cv::Mat noise(img.size(), CV_16S);
    rng.fill(noise, cv::RNG::NORMAL, 0, sigma);
    cv::Mat wide;
    img.convertTo(wide, CV_16S);
    wide += noise;
    wide.convertTo(img, CV_8U);
}

// Small marks of random shape and tone: they give every surface distinct corners.
void add_marks(cv::Mat& img, double texels_per_metre, double per_square_metre, cv::RNG& rng) {
    const double area = img.total() / (texels_per_metre * texels_per_metre);
    const int count = static_cast<int>(area * per_square_metre);
    const int mean = static_cast<int>(cv::mean(img)[0]);
    for (int i = 0; i < count; ++i) {
        const cv::Point c(irange(rng, 0, img.cols), irange(rng, 0, img.rows));
        const int r = std::max(2, static_cast<int>(texels_per_metre * drange(rng, 0.01, 0.06)));
        const int tone = std::clamp(mean + (rng.uniform(0, 2) == 0 ? -1 : 1) * irange(rng, 25, 70), 0, 255);
        switch (irange(rng, 0, 3)) {
            case 0:
                cv::circle(img, c, r, cv::Scalar(tone), -1, cv::LINE_AA);
                break;
            case 1:
                cv::rectangle(img, c, c + cv::Point(r * irange(rng, 1, 4), r * irange(rng, 1, 3)),
                              cv::Scalar(tone), -1, cv::LINE_AA);
                break;
            default: {
                const cv::Point d(irange(rng, -4 * r, 4 * r), irange(rng, -4 * r, 4 * r));
                cv::line(img, c, c + d, cv::Scalar(tone), std::max(1, r / 3), cv::LINE_AA);
            }
        }
    }
}

// Text-like rows of short dark strokes on a light card: notices, signs, labels.
void draw_text_block(cv::Mat& img, cv::Rect area, double tpm, cv::RNG& rng) {
    const int line = std::max(3, static_cast<int>(tpm * drange(rng, 0.02, 0.045)));
    const int ink = irange(rng, 10, 70);
    for (int y = area.y + line; y + line < area.y + area.height - line / 2; y += 2 * line) {
        for (int x = area.x + line; x < area.x + area.width - line;) {
            const int word = irange(rng, line, 5 * line);
            const int end = std::min(x + word, area.x + area.width - line);
            cv::rectangle(img, {x, y}, {end, y + line - 1}, cv::Scalar(ink), -1);
            x = end + irange(rng, line / 2 + 1, line * 2);
        }
    }
}

// A procedural poster: a card with shapes and text, for when no photos are available.
cv::Mat procedural_poster(cv::Size size, double tpm, cv::RNG& rng) {
    cv::Mat p(size, CV_8U, cv::Scalar(irange(rng, 170, 245)));
    const int shapes = irange(rng, 3, 9);
    for (int i = 0; i < shapes; ++i) {
        const cv::Point c(irange(rng, 0, size.width), irange(rng, 0, size.height / 2 + 1));
        const int r = irange(rng, std::max(3, size.width / 12), std::max(4, size.width / 4));
        const int tone = irange(rng, 0, 200);
        if (rng.uniform(0, 2) == 0) {
            cv::circle(p, c, r, cv::Scalar(tone), -1, cv::LINE_AA);
        } else {
            const cv::Point tri[3] = {c, c + cv::Point(r, r / 2), c + cv::Point(-r / 3, r)};
            cv::fillConvexPoly(p, tri, 3, cv::Scalar(tone), cv::LINE_AA);
        }
    }
    draw_text_block(p, cv::Rect(0, size.height / 2, size.width, size.height / 2), tpm, rng);
    return p;
}

// Doors, notice boards and switches along a wall: what corridors have, and corners with them.
void add_fixtures(cv::Mat& img, double tpm, cv::RNG& rng) {
    const double width_m = img.cols / tpm, height_m = img.rows / tpm;
    // Texture row 0 is the floor (walls' v axis points up): y = floor + height.
    auto at_height = [&](double metres) { return static_cast<int>(metres * tpm); };
    if (height_m > 2.3) {
        for (double x = drange(rng, 0.3, 2.5); x + 1.0 < width_m; x += drange(rng, 2.5, 5.0)) {
            const int x0 = static_cast<int>(x * tpm), x1 = static_cast<int>((x + 0.9) * tpm);
            const int tone = irange(rng, 40, 200);
            cv::rectangle(img, {x0 - at_height(0.05), 0}, {x1 + at_height(0.05), at_height(2.1)},
                          cv::Scalar(irange(rng, 20, 90)), -1);
            cv::rectangle(img, {x0, 0}, {x1, at_height(2.05)}, cv::Scalar(tone), -1);
            cv::rectangle(img, {x0 + at_height(0.1), at_height(1.2)}, {x1 - at_height(0.1), at_height(1.9)},
                          cv::Scalar(std::clamp(tone + irange(rng, -40, 40), 0, 255)), at_height(0.015));
            const int hy = at_height(1.0);
            cv::rectangle(img, {x1 - at_height(0.15), hy}, {x1 - at_height(0.05), hy + at_height(0.03)},
                          cv::Scalar(220 - tone / 2), -1);
        }
    }
    for (double x = drange(rng, 0.2, 1.5); x + 0.6 < width_m; x += drange(rng, 1.0, 2.5)) {
        const double y = drange(rng, 1.1, std::max(1.11, std::min(height_m - 0.5, 1.8)));
        const cv::Size size(at_height(drange(rng, 0.2, 0.6)), at_height(drange(rng, 0.15, 0.45)));
        const cv::Rect r(static_cast<int>(x * tpm), at_height(y), size.width, size.height);
        if ((r & cv::Rect(0, 0, img.cols, img.rows)) != r || r.width < 8 || r.height < 8)
            continue;
        img(r).setTo(cv::Scalar(irange(rng, 180, 250)));
        draw_text_block(img, r, tpm, rng);
    }
    // Skirting board.
    cv::rectangle(img, {0, 0}, {img.cols, at_height(0.08)}, cv::Scalar(irange(rng, 30, 120)), -1);
}

// A grey photo crop (or, without photos, a procedural card) pasted as a framed poster.
void add_poster(cv::Mat& img, const PhotoLibrary& photos, double tpm, cv::RNG& rng) {
    if (photos.empty()) {
        const cv::Size size(std::min(img.cols - 8, static_cast<int>(tpm * drange(rng, 0.3, 0.8))),
                            std::min(img.rows - 8, static_cast<int>(tpm * drange(rng, 0.4, 0.9))));
        if (size.width < 16 || size.height < 16)
            return;
        const cv::Point at(irange(rng, 4, img.cols - size.width - 3),
                           irange(rng, 4, img.rows - size.height - 3));
        procedural_poster(size, tpm, rng).copyTo(img(cv::Rect(at, size)));
        return;
    }
    const cv::Mat& src =
        photos.grey[static_cast<std::size_t>(irange(rng, 0, static_cast<int>(photos.grey.size())))];
    const int w = std::min(img.cols - 4, static_cast<int>(tpm * drange(rng, 0.4, 1.1)));
    const int h = std::min(img.rows - 4, static_cast<int>(w * drange(rng, 0.6, 1.4)));
    if (w < 16 || h < 16)
        return;
    // Crop a random part of the photo with the poster's aspect.
    const double aspect = static_cast<double>(w) / h;
    int cw = src.cols, ch = static_cast<int>(src.cols / aspect);
    if (ch > src.rows) {
        ch = src.rows;
        cw = static_cast<int>(src.rows * aspect);
    }
    cw = std::max(8, static_cast<int>(cw * drange(rng, 0.5, 1.0)));
    ch = std::max(8, static_cast<int>(ch * cw / std::max(1.0, static_cast<double>(cw))));
    ch = std::min(ch, src.rows);
    const cv::Rect crop(irange(rng, 0, src.cols - cw + 1), irange(rng, 0, src.rows - ch + 1), cw, ch);
    cv::Mat poster;
    cv::resize(src(crop), poster, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    const cv::Point at(irange(rng, 2, img.cols - w - 1), irange(rng, 2, img.rows - h - 1));
    const int frame = std::max(2, static_cast<int>(tpm * 0.02));
    cv::rectangle(img, at - cv::Point(frame, frame), at + cv::Point(w + frame, h + frame),
                  cv::Scalar(irange(rng, 10, 80)), -1);
    poster.copyTo(img(cv::Rect(at, poster.size())));
}

cv::Mat plaster(cv::Size size, double tpm, cv::RNG& rng) {
    cv::Mat n = fractal_noise(size, tpm * 0.5, 6, rng);
    cv::Mat img;
    const double base = drange(rng, 120, 200), amp = drange(rng, 40, 80);
    n.convertTo(img, CV_8U, amp, base - amp / 2);
    return img;
}

cv::Mat brick(cv::Size size, double tpm, cv::RNG& rng) {
    const int bh = std::max(4, static_cast<int>(tpm * drange(rng, 0.065, 0.09)));
    const int bw = std::max(8, static_cast<int>(tpm * drange(rng, 0.2, 0.3)));
    const int mortar = std::max(1, static_cast<int>(tpm * 0.012));
    const int base = irange(rng, 70, 150);
    cv::Mat img(size, CV_8U, cv::Scalar(std::min(255, base + irange(rng, 30, 70))));
    for (int row = 0, y = 0; y < size.height; ++row, y += bh) {
        const int shift = (row % 2) * bw / 2 + irange(rng, -2, 3);
        for (int x = -shift; x < size.width; x += bw) {
            const int tone = std::clamp(base + irange(rng, -35, 36), 0, 255);
            cv::rectangle(img, {x + mortar, y + mortar}, {x + bw - mortar, y + bh - mortar}, cv::Scalar(tone),
                          -1);
        }
    }
    return img;
}

cv::Mat tiles(cv::Size size, double tpm, cv::RNG& rng) {
    const int t = std::max(8, static_cast<int>(tpm * drange(rng, 0.3, 0.6)));
    const int grout = std::max(1, static_cast<int>(tpm * 0.008));
    const int base = irange(rng, 90, 190);
    cv::Mat img(size, CV_8U, cv::Scalar(std::max(0, base - irange(rng, 40, 80))));
    for (int y = 0; y < size.height; y += t) {
        for (int x = 0; x < size.width; x += t) {
            const int tone = std::clamp(base + irange(rng, -25, 26), 0, 255);
            cv::rectangle(img, {x + grout, y + grout}, {x + t - grout, y + t - grout}, cv::Scalar(tone), -1);
        }
    }
    return img;
}

cv::Mat wood(cv::Size size, double tpm, cv::RNG& rng) {
    // Grain: noise stretched along x, then planks of varying tone.
    cv::Mat grain = fractal_noise(cv::Size(std::max(1, size.width / 8), size.height), tpm * 0.02, 4, rng);
    cv::resize(grain, grain, size, 0, 0, cv::INTER_LINEAR);
    cv::Mat img;
    grain.convertTo(img, CV_8U, 90, drange(rng, 60, 110));
    const int plank = std::max(6, static_cast<int>(tpm * drange(rng, 0.1, 0.2)));
    for (int y = 0; y < size.height; y += plank) {
        cv::Mat band = img(cv::Rect(0, y, size.width, std::min(plank, size.height - y)));
        band += cv::Scalar(irange(rng, 0, 40));
        cv::line(img, {0, y}, {size.width, y}, cv::Scalar(irange(rng, 20, 50)), std::max(1, plank / 20));
        for (int x = irange(rng, 0, size.width); x < size.width; x += irange(rng, plank * 6, plank * 20)) {
            cv::line(img, {x, y}, {x, y + plank}, cv::Scalar(30), 1);
        }
    }
    return img;
}

cv::Mat paving(cv::Size size, double tpm, cv::RNG& rng) {
    cv::Mat img = tiles(size, tpm, rng);
    cv::Mat n = fractal_noise(size, tpm * 0.1, 4, rng);
    cv::Mat f;
    img.convertTo(f, CV_32F);
    f += (n - 0.5) * 60;
    f.convertTo(img, CV_8U);
    return img;
}

cv::Mat photo_wall(cv::Size size, double tpm, const PhotoLibrary& photos, cv::RNG& rng) {
    if (photos.empty()) {
        return plaster(size, tpm, rng);
    }
    // Photo crops tiled with random scale, each a different part of a different photo.
    cv::Mat img(size, CV_8U);
    const int cell = std::max(16, static_cast<int>(tpm * drange(rng, 0.6, 1.2)));
    for (int y = 0; y < size.height; y += cell) {
        for (int x = 0; x < size.width; x += cell) {
            const cv::Mat& src =
                photos.grey[static_cast<std::size_t>(irange(rng, 0, static_cast<int>(photos.grey.size())))];
            const int side = std::min({src.cols, src.rows, irange(rng, 80, 400)});
            const cv::Rect crop(irange(rng, 0, src.cols - side + 1), irange(rng, 0, src.rows - side + 1),
                                side, side);
            const cv::Rect dst(x, y, std::min(cell, size.width - x), std::min(cell, size.height - y));
            cv::Mat piece;
            cv::resize(src(crop), piece, cv::Size(cell, cell), 0, 0, cv::INTER_AREA);
            if (rng.uniform(0, 2) == 1)
                cv::flip(piece, piece, 1);
            if (const int turn = rng.uniform(0, 4); turn > 0) {
                cv::rotate(piece, piece,
                           turn == 1   ? cv::ROTATE_90_CLOCKWISE
                           : turn == 2 ? cv::ROTATE_180
                                       : cv::ROTATE_90_COUNTERCLOCKWISE);
            }
            piece(cv::Rect(0, 0, dst.width, dst.height)).copyTo(img(dst));
        }
    }
    return img;
}

}  // namespace

Material parse_material(const std::string& name) {
    for (Material m : {Material::plaster, Material::brick, Material::tiles, Material::wood, Material::paving,
                       Material::concrete, Material::photo_wall, Material::blank}) {
        if (name == to_string(m))
            return m;
    }
    throw Error("unknown material \"" + name +
                "\" (plaster, brick, tiles, wood, paving, concrete, photo, blank)");
}

const char* to_string(Material m) {
    switch (m) {
        case Material::plaster:
            return "plaster";
        case Material::brick:
            return "brick";
        case Material::tiles:
            return "tiles";
        case Material::wood:
            return "wood";
        case Material::paving:
            return "paving";
        case Material::concrete:
            return "concrete";
        case Material::photo_wall:
            return "photo";
        case Material::blank:
            return "blank";
    }
    return "?";
}

PhotoLibrary load_photos(const std::string& dir) {
    PhotoLibrary lib;
    std::error_code ec;
    if (dir.empty() || !std::filesystem::is_directory(dir, ec)) {
        return lib;
    }
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        std::string ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
        if (e.is_regular_file() && (ext == ".jpg" || ext == ".jpeg" || ext == ".png"))
            files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
        cv::Mat img;
        try {
            img = io::read_colour_image(f.string());
        } catch (const Error&) {
            continue;  // an unreadable photo is left out, as before
        }
        const double s = 1024.0 / std::max(img.cols, img.rows);
        if (s < 1)
            cv::resize(img, img, cv::Size(), s, s, cv::INTER_AREA);
        cv::Mat grey;
        cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
        lib.colour.push_back(img);
        lib.grey.push_back(grey);
        lib.names.push_back(f.filename().string());
    }
    return lib;
}

cv::Mat fractal_noise(cv::Size size, double base_cell, int octaves, cv::RNG& rng) {
    cv::Mat acc = cv::Mat::zeros(size, CV_32F);
    double amplitude = 1.0, total = 0.0, cell = std::max(2.0, base_cell);
    for (int o = 0; o < octaves && cell >= 1.0; ++o) {
        const cv::Size grid(std::max(2, static_cast<int>(size.width / cell) + 2),
                            std::max(2, static_cast<int>(size.height / cell) + 2));
        cv::Mat g(grid, CV_32F);
        rng.fill(g, cv::RNG::UNIFORM, 0.0, 1.0);
        cv::Mat up;
        cv::resize(g, up, cv::Size(static_cast<int>(grid.width * cell), static_cast<int>(grid.height * cell)),
                   0, 0, cv::INTER_CUBIC);
        acc += amplitude * up(cv::Rect(0, 0, size.width, size.height));
        total += amplitude;
        amplitude *= 0.55;
        cell /= 2;
    }
    acc /= total;
    cv::Mat clipped;
    cv::min(cv::max(acc, 0.0), 1.0, clipped);
    return clipped;
}

cv::Mat make_material(Material m, cv::Size size, double tpm, const PhotoLibrary& photos, cv::RNG& rng,
                      bool posters) {
    cv::Mat img;
    switch (m) {
        case Material::blank:
            return cv::Mat(size, CV_8U, cv::Scalar(irange(rng, 150, 200)));
        case Material::plaster:
            img = plaster(size, tpm, rng);
            break;
        case Material::brick:
            img = brick(size, tpm, rng);
            break;
        case Material::tiles:
            img = tiles(size, tpm, rng);
            break;
        case Material::wood:
            img = wood(size, tpm, rng);
            break;
        case Material::paving:
            img = paving(size, tpm, rng);
            break;
        case Material::concrete:
            img = plaster(size, tpm * 0.5, rng);
            break;
        case Material::photo_wall:
            img = photo_wall(size, tpm, photos, rng);
            break;
    }
    add_marks(img, tpm, m == Material::photo_wall ? 1.0 : 6.0, rng);
    if (posters) {
        add_fixtures(img, tpm, rng);
        const double area = size.area() / (tpm * tpm);
        const int count = static_cast<int>(area / drange(rng, 1.5, 3.0));
        for (int i = 0; i < count; ++i)
            add_poster(img, photos, tpm, rng);
    }
    add_shading(img, 0.25, rng);
    add_speckle(img, 4.0, rng);
    return img;
}

}  // namespace blindnav::sim
