#include "tests/support/guidance_score.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace blindnav::test {

bool step_correct(guidance::NextStep s, double truth_deg) {
    using guidance::NextStep;
    if (std::abs(truth_deg) <= 10)
        return s == NextStep::straight;
    if (std::abs(truth_deg) >= 150)
        return s == NextStep::turn_around || s == (truth_deg > 0 ? NextStep::right : NextStep::left);
    return s == (truth_deg > 0 ? NextStep::right : NextStep::left);
}

void GuidanceScore::add(double t, const sim::FrameLabel& label, const Eigen::Vector3d& true_position,
                        const guidance::Guidance& g, const std::optional<guidance::Cue>& cue) {
    ++r_.frames;
    if (last_position_)
        r_.walked_m += (true_position - *last_position_).norm();
    last_position_ = true_position;
    if (g.valid) {
        ++r_.guided;
        lateral_errors_.push_back(std::abs(g.lateral_m - label.lateral_m));
        r_.off_route_agree += g.off_route == label.off_route;
        // Next step, where the truth is clear and the walk is not at its very end.
        if (label.route_s < route_length_m_ - 2.0 &&
            (std::abs(label.angle_to_route_deg) <= 10 || std::abs(label.angle_to_route_deg) >= 35)) {
            ++r_.clear;
            r_.correct += step_correct(g.next_step, label.angle_to_route_deg);
            r_.paper_correct += step_correct(g.paper_step, label.angle_to_route_deg);
        }
    }
    // Off-route: each true excursion beyond 0.60 m announced (a cue) within 0.5 s. A cue a moment
    // before the truth crosses 0.60 m (the estimated route is a few cm off the labels') counts for it.
    const bool off_cue = cue && cue->kind == guidance::CueKind::off_route;
    if (off_cue)
        last_off_cue_ = t;
    if (label.off_route && !truth_off_) {
        ++r_.excursions;
        truth_off_since_ = t;
        this_excursion_announced_ = t - last_off_cue_ <= 1.0;
        r_.announced_in_time += this_excursion_announced_;
    }
    truth_off_ = label.off_route;
    if (off_cue && truth_off_since_ >= 0 && !this_excursion_announced_) {
        this_excursion_announced_ = true;
        if (t - truth_off_since_ <= 0.5)
            ++r_.announced_in_time;
    }
    // False alert: an alert episode during which the truth never went beyond 0.60 m.
    const bool alert = g.valid && g.off_route;
    if (alert && !alert_on_)
        alert_justified_ = false;
    if (alert && label.lateral_m > 0.60)
        alert_justified_ = true;
    if (!alert && alert_on_ && !alert_justified_)
        ++r_.false_alerts;
    alert_on_ = alert;
}

GuidanceResult GuidanceScore::result() const {
    GuidanceResult r = r_;
    if (!lateral_errors_.empty()) {
        std::vector<double> e = lateral_errors_;
        std::nth_element(e.begin(), e.begin() + static_cast<long>(e.size() / 2), e.end());
        r.lateral_error_median_m = e[e.size() / 2];
    }
    return r;
}

std::string GuidanceResult::summary() const {
    std::ostringstream s;
    s << "next step " << 100 * step_rate() << " % (paper rule " << 100 * paper_rate() << " %) of " << clear
      << " clear frames; lateral error median " << 100 * lateral_error_median_m
      << " cm; off-route state agrees " << (guided > 0 ? 100.0 * off_route_agree / guided : 0.0) << " %; "
      << announced_in_time << "/" << excursions << " excursions announced within 0.5 s; " << false_alerts
      << " false alerts in " << walked_m << " m; " << guided << "/" << frames << " frames guided";
    return s.str();
}

}  // namespace blindnav::test
