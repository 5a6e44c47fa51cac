#pragma once
// The recorder's research knobs, offered alike by `blindnav record` (real sequences) and
// `blindnav eval routes` (synthetic ones), so that a finding on one can be checked on the other.

#include <CLI/CLI.hpp>

#include "core/slam/recorder.hpp"

namespace blindnav::cli {

struct RecorderResearchArgs {
    bool no_align = false;
    bool no_frame_refinement = false;
    double aligned_sigma = slam::RecorderOptions{}.aligned_observation_sigma;
    double shared_view_deg = slam::RecorderOptions{}.shared_view_deg;
    double final_candidate_sigma = slam::RecorderOptions{}.final_candidate_aligned_sigma;
    double final_candidate_margin = slam::RecorderOptions{}.final_candidate_margin;
    double eye_height_sigma = slam::RecorderOptions{}.final_eye_height_sigma;
    double local_eye_height_sigma = slam::RecorderOptions{}.local_eye_height_sigma;

    // `options` with the knobs set.
    slam::RecorderOptions applied_to(slam::RecorderOptions options) const {
        options.align_observations = !no_align;
        options.refine_frame_poses = !no_frame_refinement;
        options.aligned_observation_sigma = aligned_sigma;
        options.shared_view_deg = shared_view_deg;
        options.final_candidate_aligned_sigma = final_candidate_sigma;
        options.final_candidate_margin = final_candidate_margin;
        options.final_eye_height_sigma = eye_height_sigma;
        options.local_eye_height_sigma = local_eye_height_sigma;
        return options;
    }
};

inline void add_recorder_research_options(CLI::App* cmd, RecorderResearchArgs& a) {
    cmd->add_flag("--no-align", a.no_align,
                  "research: keep keyframe observations where the detector put them (to measure what "
                  "aligning them to earlier views gives)");
    cmd->add_flag("--no-frame-refinement", a.no_frame_refinement,
                  "research: give each frame's pose as tracked, through its reference keyframe, instead of "
                  "solving it again against the final map (see slam/frame_refinement.hpp)");
    cmd->add_option("--aligned-sigma", a.aligned_sigma,
                    "research: pixel sigma of aligned observations in adjustments, relative to detected ones "
                    "(default 1; see slam::RecorderOptions::aligned_observation_sigma)")
        ->check(CLI::Range(0.05, 10.0));
    cmd->add_option("--shared-view-deg", a.shared_view_deg,
                    "research: observations of a point from directions this close (degrees) share one "
                    "observation's weight in adjustments (default 2; 0 = off; see "
                    "slam::RecorderOptions::shared_view_deg)")
        ->check(CLI::Range(0.0, 30.0));
    cmd->add_option("--final-candidate-sigma", a.final_candidate_sigma,
                    "research: the final adjustment also tries aligned observations at this sigma and keeps "
                    "the solution whose floor stays more level (default 0.05; 0 = off; see "
                    "slam/final_adjustment.hpp)")
        ->check(CLI::Range(0.0, 10.0));
    cmd->add_option("--final-candidate-margin", a.final_candidate_margin,
                    "research: the default weight is kept only when the candidate's floor drifts more than "
                    "this many times the default's (default 1.5; 1 = whichever is more level; see "
                    "slam::RecorderOptions::final_candidate_margin)")
        ->check(CLI::Range(1.0, 10.0));
    cmd->add_option(
           "--eye-height-sigma", a.eye_height_sigma,
           "research: the final adjustment holds each keyframe at one height over the floor beneath "
           "it, at this sigma (a share of the height; default 0.02; 0 = off; see slam/eye_height.hpp)")
        ->check(CLI::Range(0.0, 1.0));
    cmd->add_option("--local-eye-height-sigma", a.local_eye_height_sigma,
                    "research: each local adjustment while recording holds its keyframes at the height the "
                    "route had before it, at this sigma (default 0 = off; see slam/local_eye_height.hpp)")
        ->check(CLI::Range(0.0, 1.0));
}

}  // namespace blindnav::cli
