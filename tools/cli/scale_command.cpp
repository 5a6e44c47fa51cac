// `blindnav scale`: gives a route map its metric scale by hand, for when the automatic one (the eye
// height over the fitted floor) is not good enough: check points (two recording times and the
// tape-measured distance between where the helper stood then) or a value given outright. The scale
// is stored in the map file (rewritten atomically) and used by verify, navigate and the daemon.

#include <cmath>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/common/error.hpp"
#include "core/guidance/ground_frame.hpp"
#include "core/guidance/map_scale.hpp"
#include "core/mapfile/map_file.hpp"
#include "tools/cli/commands.hpp"

namespace blindnav::cli {
namespace {

struct ScaleArgs {
    std::string map, out;
    double metres_per_unit = 0;
    std::vector<double> check_points;  // t1 t2 metres
    double eye_height = 1.6;
    bool clear = false;
};

void run(const ScaleArgs& a) {
    mapfile::RouteMap route = mapfile::load(a.map);
    const auto section = mapfile::tag(guidance::kScaleSection);
    nlohmann::ordered_json j;
    if (a.clear) {
        route.extra_sections.erase(section);
        std::cerr << "scale: stored scale removed; the eye height will scale the map\n";
        j["metres_per_unit"] = nullptr;
    } else {
        const guidance::StoredScale scale =
            a.check_points.empty() ? guidance::explicit_scale(a.metres_per_unit)
                                   : guidance::scale_from_check_points(*route.map, a.check_points[0],
                                                                       a.check_points[1], a.check_points[2]);
        route.extra_sections[section] = guidance::encode_scale(scale);
        std::cerr << "scale: " << scale.metres_per_unit << " m per map unit (" << scale.describe() << ")\n";
        j["metres_per_unit"] = scale.metres_per_unit;
        j["source"] =
            scale.source == guidance::StoredScale::Source::check_points ? "check_points" : "explicit";
        // The automatic scale beside it: a large difference means a wrong measurement or time, or a
        // floor the map did not see well; the technician should know which before relying on it.
        std::string why;
        if (const auto automatic = guidance::ground_frame_from_eye_height(*route.map, a.eye_height, &why)) {
            const double differs = 100.0 * (automatic->metres_per_unit() / scale.metres_per_unit - 1.0);
            std::cerr << "scale: the eye height (" << a.eye_height << " m) would give "
                      << automatic->metres_per_unit() << " (" << differs << " %)\n";
            j["eye_height_metres_per_unit"] = automatic->metres_per_unit();
            j["differs_percent"] = differs;
        } else {
            std::cerr << "scale: no floor found for the automatic scale (" << why
                      << "): navigation needs the floor for 'up' and will refuse this map\n";
        }
    }
    const std::string out = a.out.empty() ? a.map : a.out;
    mapfile::write_atomically(out, mapfile::encode(route.settings, *route.map, route.extra_sections));
    std::cerr << "scale: map written to " << out << "\n";
    std::cout << j.dump() << std::endl;
}

}  // namespace

void add_scale_command(CLI::App& app) {
    auto a = std::make_shared<ScaleArgs>();
    CLI::App* cmd =
        app.add_subcommand("scale", "give a route map its metric scale (check points or a value)");
    cmd->add_option("--map", a->map, "route map from `blindnav record`")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--out", a->out, "write the scaled map here (default: rewrite --map in place)");
    auto* value = cmd->add_option("--metres-per-unit", a->metres_per_unit, "the scale given outright");
    auto* points = cmd->add_option("--check-points", a->check_points,
                                   "T1 T2 METRES: two recording times (s) and the measured distance between "
                                   "where the camera was then")
                       ->expected(3);
    auto* clear = cmd->add_flag("--clear", a->clear, "remove a stored scale (back to the eye height)");
    cmd->add_option("--eye-height", a->eye_height, "eye height for the comparison with the automatic scale");
    value->excludes(points)->excludes(clear);
    points->excludes(clear);
    cmd->callback([a, cmd] {
        if (!a->clear && a->check_points.empty() && cmd->count("--metres-per-unit") == 0)
            throw CLI::ValidationError("scale", "give --check-points, --metres-per-unit or --clear");
        run(*a);
    });
}

}  // namespace blindnav::cli
