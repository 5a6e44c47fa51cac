#include "core/session/verification.hpp"

#include <algorithm>

namespace blindnav::session {

VerificationTally::VerificationTally(const data::Map& map) {
    for (data::KeyframeId id : map.keyframes_in_order())
        centres_.push_back(map.keyframe(id)->centre());
    covered_.assign(centres_.size(), false);
}

void VerificationTally::add(const slam::LocalizationResult& r, double t) {
    if (first_t_ < 0)
        first_t_ = t;
    last_t_ = t;
    ++frames_;
    switch (r.state) {
        case slam::LocalizationState::localized:
            ++localized_;
            break;
        case slam::LocalizationState::low_confidence:
            ++low_;
            break;
        case slam::LocalizationState::lost:
            ++lost_;
            break;
    }
    if (r.relocalized)
        ++relocalizations_;
    if (r.state != slam::LocalizationState::localized) {
        if (gap_start_ < 0 && first_fix_ >= 0)
            gap_start_ = t;
        return;
    }
    if (first_fix_ < 0)
        first_fix_ = t - first_t_;
    if (gap_start_ >= 0)
        longest_gap_ = std::max(longest_gap_, t - gap_start_);
    gap_start_ = -1;
    // The route keyframe nearest to the camera is covered (sideways steps still count).
    const Eigen::Vector3d c = r.world_to_camera.inverse().translation();
    std::size_t nearest = 0;
    for (std::size_t k = 1; k < centres_.size(); ++k) {
        if ((centres_[k] - c).squaredNorm() < (centres_[nearest] - c).squaredNorm())
            nearest = k;
    }
    if (!centres_.empty())
        covered_[nearest] = true;
}

double VerificationTally::route_coverage() const {
    if (covered_.empty())
        return 0;
    return static_cast<double>(std::count(covered_.begin(), covered_.end(), true)) /
           static_cast<double>(covered_.size());
}

double VerificationTally::longest_gap_s() const {
    return gap_start_ >= 0 ? std::max(longest_gap_, last_t_ - gap_start_) : longest_gap_;
}

Verdict VerificationTally::verdict() const {
    Verdict v;
    const double share = frames_ == 0 ? 0 : static_cast<double>(localized_) / static_cast<double>(frames_);
    const double coverage = route_coverage();
    const auto percent = [](double x) { return std::to_string(static_cast<int>(100 * x)) + " %"; };
    if (frames_ == 0)
        v.problems.push_back("the walk had no frames");
    if (first_fix_ < 0)
        v.problems.push_back("the walk was never localized in this map");
    if (first_fix_ > 2.0)
        v.problems.push_back("the first position fix took " + std::to_string(first_fix_) + " s");
    if (share < 0.9)
        v.problems.push_back("only " + percent(share) + " of frames were localized");
    if (coverage < 0.9)
        v.problems.push_back("only " + percent(coverage) + " of the route was localized along");
    if (longest_gap_s() > 2.0)
        v.problems.push_back("the position was unsure for " + std::to_string(longest_gap_s()) +
                             " s in one stretch");
    const bool walk_ok = v.problems.empty();
    v.problems.insert(v.problems.end(), map_problems_.begin(), map_problems_.end());
    v.usable = v.problems.empty();
    if (v.usable) {
        v.summary = "the map is usable: localized on " + percent(share) + " of frames along " +
                    percent(coverage) + " of the route.";
    } else {
        v.summary = "the map is not good enough: " + v.problems.front() + ".";
        v.advice =
            walk_ok ? "record the route again, walking steadily through the turns with the floor in view"
            : first_fix_ < 0 ? "check that the walk is on this map's route; if it is, record the route again"
                             : "record the route again (steady walk, good light, textured surroundings)";
    }
    return v;
}

}  // namespace blindnav::session
