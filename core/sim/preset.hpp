#pragma once
// Named settings of the simulated camera and walker, one place for `blindnav sim`, `blindnav eval
// routes` and the tests. "clean" is the camera and walker the project's routes were first measured
// with. "realistic" is as hard as a helper's first minute on a real street (issue 31): a wide lens
// with strong barrel distortion, a rolling shutter, longer exposures (more blur when the head
// turns), auto-exposure steps, vignetting and more noise; a walker who starts by turning on the
// spot and glances aside at up to 120 deg/s; a hand over the lens and a passer-by filling half of
// the view once each. Not modelled: a fisheye lens (the product's camera model is radial-
// tangential; a fisheye model belongs with `blindnav calibrate`, issue 35) and the translation
// during a rolling shutter's readout (under 4 cm at walking speed).

#include <string>
#include <vector>

#include "core/sim/camera_effects.hpp"
#include "core/sim/scene_spec.hpp"
#include "core/sim/simulation.hpp"

namespace blindnav::sim {

struct SimPreset {
    std::string name;
    SimCamera camera;
    EffectSettings effects;
    // Applied to a scene's walker (both walks).
    double start_turn_deg = 0;
    LookAroundSpec look_around;

    // The scene with this preset's walker (a turn the scene file sets itself is kept).
    SceneSpec applied_to(SceneSpec spec) const;
    // The same preset with one hardship as the clean preset has it, to measure what each costs:
    // one of hardship_names(). Throws blindnav::Error for an unknown name.
    SimPreset without(const std::string& hardship) const;
    // The same preset with only these hardships (every other one as the clean preset has it).
    SimPreset with_only(const std::vector<std::string>& hardships) const;
};

std::vector<std::string> preset_names();
std::vector<std::string> hardship_names();
// Throws blindnav::Error naming the known presets for an unknown name.
SimPreset sim_preset(const std::string& name);

}  // namespace blindnav::sim
