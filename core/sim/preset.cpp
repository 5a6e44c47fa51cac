#include "core/sim/preset.hpp"

#include <algorithm>

#include "core/common/error.hpp"

namespace blindnav::sim {

std::vector<std::string> preset_names() {
    return {"clean", "realistic"};
}

std::vector<std::string> hardship_names() {
    return {"distortion", "rolling_shutter", "blur",       "noise", "exposure_steps",
            "vignetting", "glances",         "start_turn", "hand",  "passer_by"};
}

SimPreset SimPreset::without(const std::string& hardship) const {
    const SimPreset clean = sim_preset("clean");
    SimPreset p = *this;
    p.name += "-" + hardship;
    if (hardship == "distortion")
        p.camera.distortion = clean.camera.distortion;
    else if (hardship == "rolling_shutter")
        p.effects.rolling_shutter_s = clean.effects.rolling_shutter_s;
    else if (hardship == "blur")
        p.effects.exposure_s = clean.effects.exposure_s;
    else if (hardship == "noise")
        p.effects.noise_sigma = clean.effects.noise_sigma;
    else if (hardship == "exposure_steps")
        p.effects.exposure_step = clean.effects.exposure_step;
    else if (hardship == "vignetting")
        p.effects.vignetting = clean.effects.vignetting;
    else if (hardship == "glances")
        p.look_around = clean.look_around;
    else if (hardship == "start_turn")
        p.start_turn_deg = clean.start_turn_deg;
    else if (hardship == "hand")
        p.effects.hand_over_lens_s = clean.effects.hand_over_lens_s;
    else if (hardship == "passer_by")
        p.effects.passer_by_s = clean.effects.passer_by_s;
    else
        throw Error("unknown hardship '" + hardship + "' of the simulation preset");
    return p;
}

SimPreset SimPreset::with_only(const std::vector<std::string>& hardships) const {
    for (const std::string& h : hardships) {
        const auto names = hardship_names();
        if (std::find(names.begin(), names.end(), h) == names.end())
            throw Error("unknown hardship '" + h + "' of the simulation preset");
    }
    SimPreset p = *this;
    for (const std::string& h : hardship_names()) {
        if (std::find(hardships.begin(), hardships.end(), h) == hardships.end())
            p = p.without(h);
    }
    return p;
}

SceneSpec SimPreset::applied_to(SceneSpec spec) const {
    if (spec.walker.start_turn_deg == 0)
        spec.walker.start_turn_deg = start_turn_deg;
    if (!(spec.walker.look_around.every_s > 0))
        spec.walker.look_around = look_around;
    return spec;
}

SimPreset sim_preset(const std::string& name) {
    SimPreset p;
    p.name = name;
    if (name == "clean")
        return p;
    if (name != "realistic")
        throw Error("unknown simulation preset '" + name + "' (known: clean, realistic)");
    // A wide lens on glasses: barrel distortion of k1 -0.3 bends a straight edge across the image
    // by about 20 px at its ends (OpenCV's radial-tangential model, as calibration gives it).
    p.camera.distortion.k1 = -0.3;
    p.camera.distortion.k2 = 0.08;
    // Indoor light: 12 ms exposures (about 25 px of smear at 120 deg/s), a 30 ms readout.
    p.effects.exposure_s = 0.012;
    p.effects.rolling_shutter_s = 0.03;
    p.effects.noise_sigma = 3.5;
    p.effects.exposure_drift = 0.1;
    p.effects.exposure_step = 0.2;
    p.effects.exposure_step_every_s = 3;
    p.effects.vignetting = 0.35;
    p.effects.hand_over_lens_s = 0.6;
    p.effects.passer_by_s = 1.0;
    p.start_turn_deg = 90;
    p.look_around = {.every_s = 6, .max_yaw_deg = 60, .max_rate_deg_s = 120, .max_pitch_deg = 12};
    return p;
}

}  // namespace blindnav::sim
