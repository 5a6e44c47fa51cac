#include "core/mapfile/map_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/camera/rolling_shutter.hpp"
#include "core/common/error.hpp"
#include "core/feature/brief_pattern.hpp"
#include "core/mapfile/byte_stream.hpp"

namespace blindnav::mapfile {
namespace {

constexpr char kMagic[8] = {'B', 'N', 'A', 'V', 'M', 'A', 'P', '\0'};
constexpr std::size_t kHeaderBytes = 32;

// Bounds far above any real route (a 1 km walk at 30 fps keeps a few thousand keyframes), far below
// what would exhaust memory on the wearable.
constexpr std::uint64_t kMaxKeyframes = 200'000;
constexpr std::uint64_t kMaxFeaturesPerKeyframe = 100'000;
constexpr std::uint64_t kMaxPoints = 20'000'000;
constexpr std::uint64_t kMaxFileBytes = 4ull << 30;

// Sizes of the smallest possible record, for the count checks of ByteReader.
constexpr std::size_t kFeatureBytes = 3 * 4 + 1 + 32 + 8;
constexpr std::size_t kKeyframeBytes = 3 * 8 + 12 * 8 + 8 + 8;
constexpr std::size_t kPointBytes = 8 + 3 * 8 + 8 + 32 + 3 * 8 + 2 * 8 + 2 * 4 + 8;

std::uint32_t crc32_of(const std::uint8_t* data, std::size_t size) {
    uLong crc = crc32(0L, Z_NULL, 0);
    // zlib takes uInt lengths: feed large buffers in pieces.
    while (size > 0) {
        const auto piece = static_cast<uInt>(std::min<std::size_t>(size, 1u << 30));
        crc = crc32(crc, data, piece);
        data += piece;
        size -= piece;
    }
    return static_cast<std::uint32_t>(crc);
}

bool is_critical(const SectionTag& t) {
    return t[0] >= 'A' && t[0] <= 'Z';
}
std::string tag_name(const SectionTag& t) {
    return std::string(t.begin(), t.end());
}

// ---- writing ---------------------------------------------------------------------------------

void put_pose(ByteWriter& w, const Eigen::Isometry3d& t) {
    const Eigen::Matrix3d r = t.linear();
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j)
            w.put(r(i, j));
    }
    for (int i = 0; i < 3; ++i)
        w.put(t.translation()(i));
}

std::vector<std::uint8_t> camera_section(const camera::CameraSettings& s) {
    ByteWriter w;
    const auto& c = s.camera;
    w.put(c.fx());
    w.put(c.fy());
    w.put(c.cx());
    w.put(c.cy());
    w.put(static_cast<std::int32_t>(c.width()));
    w.put(static_cast<std::int32_t>(c.height()));
    const auto& d = c.distortion();
    for (double v : {d.k1, d.k2, d.p1, d.p2, d.k3})
        w.put(v);
    w.put(s.fps);
    w.put(static_cast<std::int32_t>(s.orb.n_features));
    w.put(s.orb.scale_factor);
    w.put(static_cast<std::int32_t>(s.orb.n_levels));
    w.put(static_cast<std::int32_t>(s.orb.ini_th_fast));
    w.put(static_cast<std::int32_t>(s.orb.min_th_fast));
    return w.bytes();
}

std::vector<std::uint8_t> keyframe_section(const data::Map& map) {
    ByteWriter w;
    const auto order = map.keyframes_in_order();
    w.put(static_cast<std::uint64_t>(order.size()));
    for (data::KeyframeId id : order) {
        const data::Keyframe& kf = *map.keyframe(id);
        w.put(kf.id());
        w.put(static_cast<std::uint64_t>(kf.frame_index()));
        w.put(kf.stamp().ns());
        put_pose(w, kf.world_to_camera());
        const auto& f = kf.features();
        w.put(static_cast<std::uint64_t>(f.size()));
        for (std::size_t i = 0; i < f.size(); ++i) {
            const cv::KeyPoint& k = f.keypoints[i];
            w.put(k.pt.x);
            w.put(k.pt.y);
            w.put(k.angle);
            w.put(static_cast<std::uint8_t>(k.octave));
            w.put_bytes(f.descriptors[i].data(), sizeof(feature::Descriptor));
            w.put(kf.point(i));
        }
        w.put(static_cast<std::uint64_t>(kf.covisibility().size()));
        for (const auto& [other, weight] : kf.covisibility()) {
            w.put(other);
            w.put(static_cast<std::int32_t>(weight));
        }
    }
    return w.bytes();
}

std::vector<std::uint8_t> point_section(const data::Map& map) {
    ByteWriter w;
    const auto ids = map.point_ids();
    w.put(static_cast<std::uint64_t>(ids.size()));
    for (data::PointId id : ids) {
        const data::MapPoint& p = *map.point(id);
        w.put(p.id());
        for (int i = 0; i < 3; ++i)
            w.put(p.position()(i));
        w.put(p.first_keyframe());
        w.put_bytes(p.descriptor().data(), sizeof(feature::Descriptor));
        for (int i = 0; i < 3; ++i)
            w.put(p.normal()(i));
        w.put(p.min_distance());
        w.put(p.max_distance());
        w.put(static_cast<std::int32_t>(p.visible()));
        w.put(static_cast<std::int32_t>(p.found()));
        w.put(static_cast<std::uint64_t>(p.observations().size()));
        for (const auto& [kf, feature] : p.observations()) {
            w.put(kf);
            w.put(static_cast<std::int32_t>(feature));
        }
    }
    return w.bytes();
}

std::vector<std::uint8_t> order_section(const data::Map& map) {
    ByteWriter w;
    const auto order = map.keyframes_in_order();
    w.put(static_cast<std::uint64_t>(order.size()));
    for (data::KeyframeId id : order)
        w.put(id);
    return w.bytes();
}

// The map segment of each keyframe, in route order; written only when the map has more than one
// (a recording whose segments never met): a reader that does not know the section must refuse the
// file, since it would join the parts of the route across the gap.
std::vector<std::uint8_t> segment_section(const data::Map& map) {
    ByteWriter w;
    const auto order = map.keyframes_in_order();
    w.put(static_cast<std::uint64_t>(order.size()));
    for (data::KeyframeId id : order)
        w.put(static_cast<std::int32_t>(map.keyframe(id)->segment()));
    return w.bytes();
}

bool has_several_segments(const data::Map& map) {
    const auto order = map.keyframes_in_order();
    return std::any_of(order.begin(), order.end(), [&](data::KeyframeId id) {
        return map.keyframe(id)->segment() != map.keyframe(order.front())->segment();
    });
}

void read_segments(ByteReader& r, data::Map& map) {
    const auto order = map.keyframes_in_order();
    const auto n = r.count("segment count", 4, kMaxKeyframes);
    if (n != order.size())
        r.fail("the segments do not list each keyframe of the route");
    for (data::KeyframeId id : order) {
        const auto segment = r.get<std::int32_t>("keyframe segment");
        if (segment < 0)
            r.fail("a keyframe has a negative segment");
        map.keyframe(id)->set_segment(segment);
    }
}

// A rolling-shutter camera's readout (f64 seconds) and, per route keyframe (u64 count, route
// order), the rotation rate its rows were corrected for (3 x f64 rad/s). Ancillary: a reader
// without it loses only the correction of stored keyframe positions, which localization does not
// use (it works on the points); written only for such a camera, so other maps are as before.
std::vector<std::uint8_t> readout_section(const camera::CameraSettings& s, const data::Map& map) {
    ByteWriter w;
    w.put(s.readout_s);
    const auto order = map.keyframes_in_order();
    w.put(static_cast<std::uint64_t>(order.size()));
    for (data::KeyframeId id : order) {
        for (int a = 0; a < 3; ++a)
            w.put(map.keyframe(id)->angular_velocity()(a));
    }
    return w.bytes();
}

void read_readout(ByteReader& r, camera::CameraSettings& s, data::Map& map) {
    s.readout_s = r.finite("readout");
    if (!(s.readout_s > 0 && s.readout_s <= 1.0 / s.fps))
        r.fail("readout out of range");
    const auto order = map.keyframes_in_order();
    const auto n = r.count("keyframe rate count", 24, kMaxKeyframes);
    if (n != order.size())
        r.fail("the rotation rates do not list each keyframe of the route");
    const camera::PinholeCamera& c = s.camera;
    const camera::PinholeCamera pinhole(c.fx(), c.fy(), c.cx(), c.cy(), c.width(), c.height());
    const camera::RollingShutter shutter(s.readout_s, c.height());
    for (data::KeyframeId id : order) {
        Eigen::Vector3d rate;
        for (int a = 0; a < 3; ++a)
            rate(a) = r.finite("keyframe rotation rate");
        if (rate.norm() > 50)  // rad/s: no head turns so
            r.fail("keyframe rotation rate out of range");
        data::Keyframe& kf = *map.keyframe(id);
        std::vector<Eigen::Vector2d> corrected = kf.features().undistorted;
        for (std::size_t i = 0; i < corrected.size(); ++i) {
            corrected[i] = camera::to_middle_row(pinhole, corrected[i],
                                                 shutter.row_time(kf.features().keypoints[i].pt.y), rate);
        }
        kf.set_readout_correction(rate, std::move(corrected));
    }
}

void put_section(ByteWriter& w, const SectionTag& t, const std::vector<std::uint8_t>& bytes) {
    w.put_bytes(t.data(), 4);
    w.put(static_cast<std::uint64_t>(bytes.size()));
    w.put_bytes(bytes.data(), bytes.size());
}

// ---- reading ---------------------------------------------------------------------------------

Eigen::Isometry3d get_pose(ByteReader& r, const char* what) {
    Eigen::Matrix3d rot;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j)
            rot(i, j) = r.finite(what);
    }
    Eigen::Vector3d t;
    for (int i = 0; i < 3; ++i)
        t(i) = r.finite(what);
    if ((rot.transpose() * rot - Eigen::Matrix3d::Identity()).norm() > 1e-6 || rot.determinant() < 0) {
        r.fail(std::string(what) + " is not a rotation");
    }
    if (t.norm() > 1e9)
        r.fail(std::string(what) + " translation is out of range");
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = rot;
    pose.translation() = t;
    return pose;
}

camera::CameraSettings read_camera(ByteReader& r, const std::string& origin) {
    camera::CameraSettings s;
    const double fx = r.finite("camera fx"), fy = r.finite("camera fy");
    const double cx = r.finite("camera cx"), cy = r.finite("camera cy");
    const auto width = r.get<std::int32_t>("camera width");
    const auto height = r.get<std::int32_t>("camera height");
    camera::Distortion d;
    d.k1 = r.finite("camera k1");
    d.k2 = r.finite("camera k2");
    d.p1 = r.finite("camera p1");
    d.p2 = r.finite("camera p2");
    d.k3 = r.finite("camera k3");
    s.fps = r.finite("camera fps");
    s.orb.n_features = r.get<std::int32_t>("ORB nFeatures");
    s.orb.scale_factor = r.finite("ORB scaleFactor");
    s.orb.n_levels = r.get<std::int32_t>("ORB nLevels");
    s.orb.ini_th_fast = r.get<std::int32_t>("ORB iniThFAST");
    s.orb.min_th_fast = r.get<std::int32_t>("ORB minThFAST");
    if (width <= 0 || height <= 0 || width > 20000 || height > 20000)
        r.fail("camera image size is not valid");
    s.camera = camera::PinholeCamera(fx, fy, cx, cy, width, height, d);
    s.source = origin;
    camera::validate(s, origin + ": corrupt map file: camera");
    return s;
}

struct KeyframeLinks {
    std::vector<data::PointId> points;
    std::map<data::KeyframeId, int> covisibility;
};

void read_keyframes(ByteReader& r, const camera::CameraSettings& s, data::Map& map,
                    std::map<data::KeyframeId, KeyframeLinks>& links,
                    std::vector<data::KeyframeId>& file_order) {
    const auto n = r.count("keyframe count", kKeyframeBytes, kMaxKeyframes);
    const double w = s.camera.width(), h = s.camera.height();
    for (std::uint64_t k = 0; k < n; ++k) {
        const auto id = r.get<data::KeyframeId>("keyframe id");
        if (id < 0)
            r.fail("negative keyframe id");
        if (links.count(id) != 0)
            r.fail("keyframe id " + std::to_string(id) + " appears twice");
        const auto frame_index = r.get<std::uint64_t>("keyframe frame index");
        const auto stamp = r.get<std::int64_t>("keyframe timestamp");
        const Eigen::Isometry3d pose = get_pose(r, "keyframe pose");
        const auto nf = r.count("feature count", kFeatureBytes, kMaxFeaturesPerKeyframe);
        feature::Features f;
        f.keypoints.resize(nf);
        f.undistorted.resize(nf);
        f.descriptors.resize(nf);
        KeyframeLinks& l = links[id];
        l.points.resize(nf);
        for (std::uint64_t i = 0; i < nf; ++i) {
            cv::KeyPoint& kp = f.keypoints[i];
            kp.pt.x = r.get<float>("keypoint x");
            kp.pt.y = r.get<float>("keypoint y");
            kp.angle = r.get<float>("keypoint angle");
            kp.octave = r.get<std::uint8_t>("keypoint level");
            r.get_bytes(f.descriptors[i].data(), sizeof(feature::Descriptor), "descriptor");
            l.points[i] = r.get<data::PointId>("feature's map point");
            const bool finite = std::isfinite(kp.pt.x) && std::isfinite(kp.pt.y) && std::isfinite(kp.angle);
            if (!finite || kp.pt.x < 0 || kp.pt.y < 0 || kp.pt.x >= w || kp.pt.y >= h) {
                r.fail("keypoint outside the image");
            }
            if (kp.angle < -720 || kp.angle > 720)
                r.fail("keypoint angle out of range");
            if (kp.octave >= s.orb.n_levels)
                r.fail("keypoint level out of range");
            kp.size = static_cast<float>(31.0 * std::pow(s.orb.scale_factor, kp.octave));
            // Derived exactly as the extractor derives it.
            f.undistorted[i] = s.camera.undistorted_pixel({kp.pt.x, kp.pt.y});
            if (!f.undistorted[i].allFinite())
                r.fail("keypoint does not undistort");
        }
        const auto nc = r.count("covisibility count", 12, kMaxKeyframes);
        for (std::uint64_t i = 0; i < nc; ++i) {
            const auto other = r.get<data::KeyframeId>("covisible keyframe");
            const auto weight = r.get<std::int32_t>("covisibility weight");
            if (weight <= 0 || other == id || !l.covisibility.emplace(other, weight).second) {
                r.fail("bad covisibility entry");
            }
        }
        map.restore_keyframe(id, frame_index, Timestamp::from_ns(stamp), std::move(f), pose, s.camera.width(),
                             s.camera.height());
        file_order.push_back(id);
    }
}

void read_points(ByteReader& r, data::Map& map, std::map<data::KeyframeId, KeyframeLinks>& links) {
    const auto n = r.count("map point count", kPointBytes, kMaxPoints);
    std::set<data::PointId> seen;
    for (std::uint64_t k = 0; k < n; ++k) {
        const auto id = r.get<data::PointId>("map point id");
        if (id < 0 || !seen.insert(id).second)
            r.fail("map point id " + std::to_string(id) + " is negative or repeated");
        Eigen::Vector3d pos;
        for (int i = 0; i < 3; ++i)
            pos(i) = r.finite("map point position");
        if (pos.norm() > 1e9)
            r.fail("map point position out of range");
        const auto first = r.get<data::KeyframeId>("map point's first keyframe");
        feature::Descriptor desc;
        r.get_bytes(desc.data(), sizeof(desc), "map point descriptor");
        Eigen::Vector3d normal;
        for (int i = 0; i < 3; ++i)
            normal(i) = r.finite("map point normal");
        const double lo = r.finite("map point min distance"), hi = r.finite("map point max distance");
        const auto visible = r.get<std::int32_t>("map point visible count");
        const auto found = r.get<std::int32_t>("map point found count");
        if (std::abs(normal.norm() - 1.0) > 1e-6)
            r.fail("map point normal is not a unit vector");
        if (!(lo >= 0 && hi >= lo))
            r.fail("map point distance range is not valid");
        if (visible < 1 || found < 0)
            r.fail("map point counts are not valid");
        data::MapPoint& p = map.restore_point(id, pos, first);
        p.set_descriptor(desc);
        p.set_normal(normal);
        p.set_distance_range(lo, hi);
        p.set_counts(visible, found);
        const auto no = r.count("observation count", 12, kMaxKeyframes);
        if (no < 2)
            r.fail("map point " + std::to_string(id) + " has fewer than 2 observations");
        for (std::uint64_t i = 0; i < no; ++i) {
            const auto kf = r.get<data::KeyframeId>("observing keyframe");
            const auto feature = r.get<std::int32_t>("observing feature");
            auto it = links.find(kf);
            if (it == links.end())
                r.fail("map point observed by unknown keyframe " + std::to_string(kf));
            if (feature < 0 || static_cast<std::size_t>(feature) >= it->second.points.size() ||
                it->second.points[static_cast<std::size_t>(feature)] != id) {
                r.fail("observation of map point " + std::to_string(id) + " does not match its keyframe");
            }
            if (p.observations().count(kf) != 0)
                r.fail("map point observed twice by one keyframe");
            p.add_observation(kf, feature);
        }
    }
}

}  // namespace

SectionTag tag(const char (&four)[5]) {
    return {four[0], four[1], four[2], four[3]};
}

std::vector<std::uint8_t> encode(const camera::CameraSettings& settings, const data::Map& map,
                                 const std::map<SectionTag, std::vector<std::uint8_t>>& extra_sections) {
    ByteWriter payload;
    put_section(payload, tag("CAMR"), camera_section(settings));
    put_section(payload, tag("KFRM"), keyframe_section(map));
    put_section(payload, tag("MPTS"), point_section(map));
    put_section(payload, tag("ORDR"), order_section(map));
    if (has_several_segments(map))
        put_section(payload, tag("SGMT"), segment_section(map));
    if (settings.readout_s > 0)
        put_section(payload, tag("rshu"), readout_section(settings, map));
    for (const auto& [t, bytes] : extra_sections)
        put_section(payload, t, bytes);

    ByteWriter out;
    out.put_bytes(kMagic, sizeof(kMagic));
    out.put(kFormatVersion);
    out.put(feature::kBriefPatternVersion);
    out.put(static_cast<std::uint64_t>(payload.bytes().size()));
    out.put(crc32_of(payload.bytes().data(), payload.bytes().size()));
    out.put(std::uint32_t{0});
    out.put_bytes(payload.bytes().data(), payload.bytes().size());
    return out.bytes();
}

RouteMap decode(const std::uint8_t* data, std::size_t size, const std::string& origin) {
    ByteReader header(data, size, origin);
    char magic[8];
    header.get_bytes(magic, sizeof(magic), "file header");
    if (std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) {
        throw Error(origin + ": not a blindnav map file (wrong magic bytes)");
    }
    const auto version = header.get<std::uint32_t>("format version");
    if (version != kFormatVersion) {
        throw Error(origin + ": map file format version " + std::to_string(version) +
                    " is not supported (this build reads version " + std::to_string(kFormatVersion) +
                    "); record the route again or update the software");
    }
    const auto pattern = header.get<std::uint32_t>("descriptor pattern version");
    if (pattern != feature::kBriefPatternVersion) {
        throw Error(origin + ": map was recorded with ORB descriptor pattern " + std::to_string(pattern) +
                    ", this build uses " + std::to_string(feature::kBriefPatternVersion) +
                    "; record the route again");
    }
    const auto payload_size = header.get<std::uint64_t>("payload size");
    const auto crc = header.get<std::uint32_t>("checksum");
    header.get<std::uint32_t>("reserved");
    if (payload_size != header.remaining()) {
        throw Error(origin + ": map file is truncated or has trailing bytes (payload " +
                    std::to_string(header.remaining()) + " bytes, header says " +
                    std::to_string(payload_size) + ")");
    }
    const std::uint8_t* payload = data + kHeaderBytes;
    if (crc32_of(payload, payload_size) != crc) {
        throw Error(origin + ": map file checksum does not match: the file is corrupt");
    }

    RouteMap out;
    std::map<data::KeyframeId, KeyframeLinks> links;
    std::vector<data::KeyframeId> file_order;
    ByteReader sections(payload, payload_size, origin);
    const std::vector<SectionTag> critical = {tag("CAMR"), tag("KFRM"), tag("MPTS"), tag("ORDR")};
    std::size_t next_critical = 0;
    bool segments_read = false;  // SGMT: optional, after ORDR
    while (sections.remaining() > 0) {
        SectionTag t;
        sections.get_bytes(t.data(), 4, "section tag");
        const auto length = sections.count("section length", 1, kMaxFileBytes);
        const std::uint8_t* body = sections.take(length, "section body");
        ByteReader r(body, length, origin + " [" + tag_name(t) + "]");
        if (next_critical < critical.size() && t == critical[next_critical]) {
            switch (next_critical) {
                case 0:
                    out.settings = read_camera(r, origin);
                    break;
                case 1:
                    read_keyframes(r, out.settings, *out.map, links, file_order);
                    break;
                case 2:
                    read_points(r, *out.map, links);
                    break;
                case 3: {
                    const auto n = r.count("route length", 8, kMaxKeyframes);
                    std::vector<data::KeyframeId> order(n);
                    for (auto& id : order)
                        id = r.get<data::KeyframeId>("route keyframe");
                    auto sorted = order;
                    std::sort(sorted.begin(), sorted.end());
                    auto expected = file_order;
                    std::sort(expected.begin(), expected.end());
                    if (sorted != expected)
                        r.fail("the route order does not list each keyframe exactly once");
                    out.map->restore_order(std::move(order));
                    break;
                }
                default:
                    break;
            }
            if (r.remaining() != 0)
                r.fail("unexpected bytes at the end of the section");
            ++next_critical;
        } else if (t == tag("SGMT") && next_critical == critical.size() && !segments_read) {
            read_segments(r, *out.map);
            if (r.remaining() != 0)
                r.fail("unexpected bytes at the end of the section");
            segments_read = true;
        } else if (is_critical(t)) {
            throw Error(origin + ": corrupt or newer map file: unexpected critical section '" + tag_name(t) +
                        "'");
        } else {
            if (!out.extra_sections.emplace(t, std::vector<std::uint8_t>(body, body + length)).second) {
                throw Error(origin + ": corrupt map file: section '" + tag_name(t) + "' appears twice");
            }
        }
    }
    if (next_critical != critical.size()) {
        throw Error(origin + ": corrupt map file: section '" + tag_name(critical[next_critical]) +
                    "' is missing");
    }
    if (const auto rshu = out.extra_sections.find(tag("rshu")); rshu != out.extra_sections.end()) {
        ByteReader r(rshu->second.data(), rshu->second.size(), origin + " [rshu]");
        read_readout(r, out.settings, *out.map);
        if (r.remaining() != 0)
            r.fail("unexpected bytes at the end of the section");
        out.extra_sections.erase(rshu);
    }

    // Both directions of every feature-point link must agree (the point side was checked on reading).
    data::Map& map = *out.map;
    for (auto& [kf_id, l] : links) {
        data::Keyframe* kf = map.keyframe(kf_id);
        for (std::size_t i = 0; i < l.points.size(); ++i) {
            const data::PointId p_id = l.points[i];
            if (p_id == data::kNone)
                continue;
            const data::MapPoint* p = map.point(p_id);
            if (p == nullptr)
                throw Error(origin + ": corrupt map file: keyframe " + std::to_string(kf_id) +
                            " refers to a missing map point");
            auto it = p->observations().find(kf_id);
            if (it == p->observations().end() || it->second != static_cast<int>(i)) {
                throw Error(origin + ": corrupt map file: keyframe " + std::to_string(kf_id) +
                            " and map point " + std::to_string(p_id) + " disagree");
            }
            kf->set_point(i, p_id);
        }
        for (const auto& [other, w] : l.covisibility) {
            if (map.keyframe(other) == nullptr) {
                throw Error(origin + ": corrupt map file: covisibility refers to a missing keyframe");
            }
        }
        kf->set_covisibility(std::move(l.covisibility));
    }
    return out;
}

void write_atomically(const std::string& path, const std::vector<std::uint8_t>& bytes) {
    namespace fs = std::filesystem;
    const fs::path target(path);
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    std::string name = ".";  // built in steps: GCC 12 warns falsely (-Wrestrict) on `"." + s + ".X"`
    name += target.filename().string();
    name += ".XXXXXX";
    std::string tmp = (dir / name).string();
    const int fd = ::mkstemp(tmp.data());
    if (fd < 0)
        throw Error(path + ": cannot create a temporary file beside it: " + std::strerror(errno));
    auto fail = [&](const char* what) {
        const int e = errno;
        ::close(fd);
        ::unlink(tmp.c_str());
        throw Error(path + ": " + what + ": " + std::strerror(e));
    };
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0) {
            if (errno == EINTR)
                continue;
            fail("write failed");
        }
        done += static_cast<std::size_t>(n);
    }
    if (::fchmod(fd, 0644) != 0)
        fail("cannot set permissions");
    if (::fsync(fd) != 0)
        fail("fsync failed");
    if (::close(fd) != 0) {
        const int e = errno;
        ::unlink(tmp.c_str());
        throw Error(path + ": close failed: " + std::strerror(e));
    }
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
        const int e = errno;
        ::unlink(tmp.c_str());
        throw Error(path + ": cannot replace the file: " + std::strerror(e));
    }
    // The rename itself must reach the disk too.
    if (const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY); dfd >= 0) {
        ::fsync(dfd);
        ::close(dfd);
    }
}

void save(const std::string& path, const camera::CameraSettings& settings, const data::Map& map,
          const std::map<SectionTag, std::vector<std::uint8_t>>& extra_sections) {
    write_atomically(path, encode(settings, map, extra_sections));
}

RouteMap load(const std::string& path) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec)
        throw Error(path + ": cannot open map file: " + ec.message());
    if (size > kMaxFileBytes)
        throw Error(path + ": map file is too large (" + std::to_string(size) + " bytes)");
    std::vector<std::uint8_t> bytes(size);
    std::ifstream in(path, std::ios::binary);
    if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size))) {
        throw Error(path + ": cannot read map file");
    }
    return decode(bytes.data(), bytes.size(), path);
}

}  // namespace blindnav::mapfile
