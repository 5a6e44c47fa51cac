#pragma once
// The eye height as a term of the final adjustment: a walker's eye (or a car's camera) stays at one
// height over the floor, so each keyframe is held at one shared height over the floor points it
// stands over.
//
// Why: a monocular map's scale is carried from view to view by the points they share, and where
// few are shared it can jump. On the realistic preset's failures of 2026-12-24 (square seeds 2 and
// 4, zigzag seed 2; 3-4 % off the truth) the scale of everything after one fast turn (a corner taken
// with a glance aside) was 0.55-0.65 of the scale before it, while the rest of the map was whole.
// The reprojections alone hardly mind (their scale across the turn is a soft direction), the floor
// does: the camera stood 0.64 times as high over it after the turn. A keyframe's floor points are
// the map points beneath it, in the densest band of heights near the height of the keyframes
// before it (followed along the route, so a drifted scale still finds its floor).

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/data/map.hpp"
#include "core/slam/map_maintenance.hpp"

namespace blindnav::slam {

struct EyeHeightOptions {
    // One keyframe's height over its floor, as a share of the height: the head's bob is about 2 cm
    // of 1.6 m, and a band of floor points spreads about as much.
    double sigma = 0.02;
    double band = 0.05;  // a keyframe's floor points lie within this share of the height of each other
    // Where a keyframe's floor is looked for: this share of the height of the keyframes before it
    // below it (wide: the jumps seen were to 0.55-0.65 of the height, and the first keyframes
    // start from the whole map's median, which may lie on either side of a jump), within this share
    // of that height of it across "up" (the floor it stands on, not the floor it sees: a camera
    // looking ahead sees the floor from about two heights on, where an error in "up" tilts it),
    // among the points mapped within `time_window` seconds of it (where a route comes back over
    // itself, the floor of the first pass lies apart by the drift in between).
    double min_share = 0.5, max_share = 2.0;
    double radius = 0.6;
    double time_window = 8;
    // In the band, or the keyframe has no height term. Few: the floor under a keyframe is sparse
    // (3-7 points on the first leg of square seed 4), and its points share one keyframe's weight.
    int min_points = 3;
    int running = 5;  // keyframes whose heights say where the next one's floor is
};

struct EyeHeightTerms {
    int keyframes = 0;  // keyframes held to the height
    int terms = 0;      // floor points, over all of them
    double height = 0;  // the start of the shared height, map units
};

// The floor the terms are measured against: its "up" (unit) and the height the keyframes are
// expected at, map units (where the first keyframe's floor is looked for).
struct EyeHeightFloor {
    Eigen::Vector3d up = Eigen::Vector3d::UnitY();
    double height = 0;
};

// A floor point candidate beneath a keyframe: how far below its centre along "up", and the
// caller's index of it.
struct Beneath {
    double depth;
    std::size_t point;
};
// How far `point` lies below `centre` along `up`, if it is where the floor beneath a keyframe is
// looked for (EyeHeightOptions: min_share-max_share of `expected` below, within `radius` across).
std::optional<double> depth_beneath(const Eigen::Vector3d& centre, const Eigen::Vector3d& point,
                                    const Eigen::Vector3d& up, double expected,
                                    const EyeHeightOptions& options);
// The densest band of depths, `width` wide: the floor's points among those beneath a keyframe.
std::vector<Beneath> densest_band(std::vector<Beneath> beneath, double width);

// Adds to `bundle` (prepared over the keyframes of `segment`, or the whole map at -1) the eye-height
// terms of every keyframe with a floor beneath it; nothing when the map has no floor (then the
// adjustment is by reprojection alone).
EyeHeightTerms add_eye_height_terms(const data::Map& map, PreparedBundle& bundle, int segment,
                                    const EyeHeightOptions& options = {});

// The same against a floor known already, for the bundle's keyframes in `order` (recording order;
// those not in the bundle are passed over), fixed ones included: a local adjustment's fixed
// keyframes hold the shared height where the route had it.
EyeHeightTerms add_eye_height_terms(const data::Map& map, PreparedBundle& bundle,
                                    const std::vector<data::KeyframeId>& order, const EyeHeightFloor& floor,
                                    const EyeHeightOptions& options = {});

}  // namespace blindnav::slam
