// `blindnav sim`: renders the record and navigate passes of a synthetic route with exact ground truth.

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "core/common/error.hpp"
#include "core/sim/preset.hpp"
#include "core/sim/route.hpp"
#include "core/sim/sequence_writer.hpp"
#include "core/sim/simulation.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/photo_paths.hpp"
#include "tools/cli/progress.hpp"
#include "tools/cli/scene_choice.hpp"

namespace blindnav::cli {
namespace {

struct SimArgs {
    std::string route = "straight", scene, textures, out, pass = "both", preset = "clean";
    std::uint64_t seed = 1;
    bool outdoor = false, no_photos = false, labels_only = false, seed_given = false, k1_given = false;
    double k1 = 0, k2 = 0, fps = 30;
};

void run(const SimArgs& a) {
    if (a.out.empty())
        throw Error("--out is required");
    sim::SceneSpec spec = chosen_scene(a.scene, a.route, a.outdoor, a.seed);
    if (a.seed_given)
        spec.seed = a.seed;  // a scene file's own seed unless --seed is given
    const sim::SimPreset preset = sim::sim_preset(a.preset);
    spec = preset.applied_to(spec);
    const std::string photo_dir = find_photos(a.textures, a.no_photos);
    std::cerr << "sim: scene \"" << spec.name << "\", seed " << spec.seed << ", preset " << preset.name
              << ", textures: " << (photo_dir.empty() ? "procedural only" : photo_dir) << "\n";
    const auto start = std::chrono::steady_clock::now();
    sim::SimCamera cam = preset.camera;
    cam.fps = a.fps;
    if (a.k1_given) {  // the lens given outright wins over the preset's
        cam.distortion.k1 = a.k1;
        cam.distortion.k2 = a.k2;
    }
    sim::Simulation simulation(spec, cam, sim::load_photos(photo_dir), preset.effects);

    nlohmann::ordered_json summary;
    std::size_t frames = 0;
    for (sim::Pass pass : {sim::Pass::record, sim::Pass::navigate}) {
        if (a.pass != "both" && a.pass != sim::to_string(pass))
            continue;
        const std::string dir = (std::filesystem::path(a.out) / sim::to_string(pass)).string();
        Progress progress(std::string("sim ") + sim::to_string(pass));
        sim::WriteOptions options;
        options.images = !a.labels_only;
        options.progress = [&](std::size_t done, std::size_t total) { progress.update(done, total); };
        sim::write_pass(simulation, pass, dir, options);
        summary[sim::to_string(pass)] = {{"dir", dir}, {"frames", simulation.frame_count(pass)}};
        frames += simulation.frame_count(pass);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    summary["route_length_m"] = simulation.recorded_path().length();
    summary["obstacles"] = simulation.obstacles().size();
    summary["seconds"] = seconds;
    summary["fps"] = frames / seconds;
    std::cout << summary.dump() << std::endl;
}

}  // namespace

void add_sim_command(CLI::App& app) {
    auto a = std::make_shared<SimArgs>();
    CLI::App* cmd =
        app.add_subcommand("sim", "render synthetic record/navigate walks with exact ground truth");
    cmd->add_option("--route", a->route, "straight, L, U, square or zigzag")
        ->check(CLI::IsMember(sim::route_names()));
    cmd->add_option("--scene", a->scene, "scene file (JSON or YAML) instead of --route");
    cmd->add_option("--seed", a->seed, "random seed: the same seed gives the same bytes");
    cmd->add_option("--out", a->out, "output folder (gets record/ and navigate/)")->required();
    cmd->add_flag("--outdoor", a->outdoor, "open square with scattered walls, boxes and posts");
    cmd->add_option("--textures", a->textures, "folder of photos for textures (default ../shared/photos)");
    cmd->add_flag("--no-photos", a->no_photos, "procedural textures only");
    cmd->add_option("--pass", a->pass, "record, navigate or both")
        ->check(CLI::IsMember({"record", "navigate", "both"}));
    cmd->add_option(
           "--preset", a->preset,
           "camera and walker: clean, or realistic (distortion, rolling shutter, blur, auto-exposure, "
           "vignetting, noise, glances aside, a turn on the spot, a hand and a passer-by)")
        ->check(CLI::IsMember(sim::preset_names()));
    cmd->add_option("--k1", a->k1, "radial distortion k1 of the rendered camera");
    cmd->add_option("--k2", a->k2, "radial distortion k2 of the rendered camera");
    cmd->add_option("--fps", a->fps, "frame rate")->check(CLI::Range(1.0, 240.0));
    cmd->add_flag("--labels-only", a->labels_only, "write ground truth and labels without images");
    cmd->callback([a, cmd] {
        a->seed_given = cmd->count("--seed") > 0;
        a->k1_given = cmd->count("--k1") > 0 || cmd->count("--k2") > 0;
        run(*a);
    });
}

}  // namespace blindnav::cli
