#pragma once
// Verify mode's bookkeeping: how much of a walk was localized, how soon, how much of the route it
// covered, the longest unsure stretch, and the verdict in words a helper can act on.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/data/map.hpp"
#include "core/slam/localizer.hpp"

namespace blindnav::session {

struct Verdict {
    bool usable = false;
    std::vector<std::string> problems;  // empty when usable
    std::string advice;                 // what to do about it; empty when usable
    std::string summary;                // one sentence, for speech or a log
};

class VerificationTally {
  public:
    explicit VerificationTally(const data::Map& map);

    void add(const slam::LocalizationResult& r, double t);
    // A fault of the map itself, found before the walk (its scale, say): part of the verdict.
    void add_map_problem(std::string problem) { map_problems_.push_back(std::move(problem)); }
    // May be asked at any time; the walk so far.
    Verdict verdict() const;

    std::size_t frames() const { return frames_; }
    std::size_t localized() const { return localized_; }
    std::size_t low_confidence() const { return low_; }
    std::size_t lost() const { return lost_; }
    std::size_t relocalizations() const { return relocalizations_; }
    double first_fix_s() const { return first_fix_; }  // < 0: never localized
    double route_coverage() const;
    double longest_gap_s() const;

  private:
    std::vector<Eigen::Vector3d> centres_;  // route keyframes in order
    std::vector<bool> covered_;
    std::vector<std::string> map_problems_;
    std::size_t frames_ = 0, localized_ = 0, low_ = 0, lost_ = 0, relocalizations_ = 0;
    double first_t_ = -1, last_t_ = -1, first_fix_ = -1, longest_gap_ = 0, gap_start_ = -1;
};

}  // namespace blindnav::session
