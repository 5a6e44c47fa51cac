#pragma once
// Scores a walk's guidance against the simulator's labels with the bars: next step on the
// frames where the truth is clear, lateral distance, off-route excursions announced in time, false
// alerts per 100 m. Used on ground-truth poses and on the real pipeline alike, so that the two are
// measured the same way.

#include <optional>
#include <string>
#include <vector>

#include "core/guidance/cue_policy.hpp"
#include "core/guidance/guide.hpp"
#include "core/sim/simulation.hpp"

namespace blindnav::test {

// Whether a next step is right for the true signed angle to the route (degrees, > 0 right).
bool step_correct(guidance::NextStep step, double truth_deg);

struct GuidanceResult {
    int frames = 0, guided = 0;  // all frames; those with a trusted pose
    int clear = 0, correct = 0, paper_correct = 0;
    double lateral_error_median_m = 0;
    int off_route_agree = 0;  // guided frames whose off-route state matches the truth
    int excursions = 0, announced_in_time = 0, false_alerts = 0;
    double walked_m = 0;
    double step_rate() const { return clear > 0 ? static_cast<double>(correct) / clear : 0; }
    double paper_rate() const { return clear > 0 ? static_cast<double>(paper_correct) / clear : 0; }
    std::string summary() const;
};

class GuidanceScore {
  public:
    // `route_length_m`: frames in the last 2 m are not scored for the next step (arrival).
    explicit GuidanceScore(double route_length_m) : route_length_m_(route_length_m) {}

    // One frame: its time, the true label and camera position, what guidance said, and the cue
    // played (if any).
    void add(double t, const sim::FrameLabel& label, const Eigen::Vector3d& true_position,
             const guidance::Guidance& g, const std::optional<guidance::Cue>& cue);
    GuidanceResult result() const;

  private:
    double route_length_m_;
    GuidanceResult r_;
    std::vector<double> lateral_errors_;
    std::optional<Eigen::Vector3d> last_position_;
    bool truth_off_ = false, alert_on_ = false, alert_justified_ = false;
    double truth_off_since_ = -1, last_off_cue_ = -1e9;
    bool this_excursion_announced_ = false;
};

}  // namespace blindnav::test
