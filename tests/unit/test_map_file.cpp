// Map file: exact round trips, atomic replacement, and refusal of truncated, corrupted and hostile
// files with a clear error (never a crash: the same cases run under ASan in `make asan`).
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/camera/rolling_shutter.hpp"
#include "core/common/error.hpp"
#include "core/mapfile/map_file.hpp"
#include "tests/support/map_fixture.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav {
namespace {

using Bytes = std::vector<std::uint8_t>;

// Field-by-field comparison, written against the data classes rather than the file format.
void expect_same_map(const data::Map& a, const data::Map& b) {
    ASSERT_EQ(a.keyframes_in_order(), b.keyframes_in_order());
    ASSERT_EQ(a.point_ids(), b.point_ids());
    for (data::KeyframeId id : a.keyframes_in_order()) {
        const data::Keyframe& x = *a.keyframe(id);
        const data::Keyframe& y = *b.keyframe(id);
        EXPECT_EQ(x.frame_index(), y.frame_index());
        EXPECT_EQ(x.stamp(), y.stamp());
        EXPECT_EQ(x.segment(), y.segment());
        EXPECT_EQ(x.angular_velocity(), y.angular_velocity());
        EXPECT_TRUE(x.world_to_camera().matrix() == y.world_to_camera().matrix());
        ASSERT_EQ(x.features().size(), y.features().size());
        for (std::size_t i = 0; i < x.features().size(); ++i) {
            const auto& k1 = x.features().keypoints[i];
            const auto& k2 = y.features().keypoints[i];
            // Size and response are extraction-time values the file does not keep (map_file.hpp).
            EXPECT_TRUE(k1.pt == k2.pt && k1.angle == k2.angle && k1.octave == k2.octave);
            EXPECT_EQ(x.features().undistorted[i], y.features().undistorted[i]);
            EXPECT_EQ(x.features().descriptors[i], y.features().descriptors[i]);
        }
        EXPECT_EQ(x.points(), y.points());
        EXPECT_EQ(x.covisibility(), y.covisibility());
        // The grid is rebuilt on load: it must answer the same queries.
        EXPECT_EQ(x.grid().in_area(320, 240, 100), y.grid().in_area(320, 240, 100));
    }
    for (data::PointId id : a.point_ids()) {
        const data::MapPoint& p = *a.point(id);
        const data::MapPoint& q = *b.point(id);
        EXPECT_EQ(p.position(), q.position());
        EXPECT_EQ(p.first_keyframe(), q.first_keyframe());
        EXPECT_EQ(p.descriptor(), q.descriptor());
        EXPECT_EQ(p.normal(), q.normal());
        EXPECT_EQ(p.min_distance(), q.min_distance());
        EXPECT_EQ(p.max_distance(), q.max_distance());
        EXPECT_EQ(p.visible(), q.visible());
        EXPECT_EQ(p.found(), q.found());
        EXPECT_EQ(p.observations(), q.observations());
    }
}

class MapFileTest : public ::testing::Test {
  protected:
    void SetUp() override {
        test::build_fixture_map(map_);
        settings_ = test::fixture_settings();
        bytes_ = mapfile::encode(settings_, map_);
    }
    data::Map map_;
    camera::CameraSettings settings_;
    Bytes bytes_;
};

std::string decode_error(const Bytes& b) {
    try {
        mapfile::decode(b.data(), b.size(), "test.map");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

// Recomputes the header's length and checksum, so that a change reaches the section validation.
void reseal(Bytes& b) {
    const std::uint64_t payload = b.size() - 32;
    std::memcpy(b.data() + 16, &payload, 8);
    const auto crc =
        static_cast<std::uint32_t>(crc32(crc32(0L, Z_NULL, 0), b.data() + 32, static_cast<uInt>(payload)));
    std::memcpy(b.data() + 24, &crc, 4);
}

// Byte offset of a section's body (after tag and length).
std::size_t section_body(const Bytes& b, const char* name) {
    std::size_t pos = 32;
    while (pos + 12 <= b.size()) {
        std::uint64_t len;
        std::memcpy(&len, b.data() + pos + 4, 8);
        if (std::memcmp(b.data() + pos, name, 4) == 0)
            return pos + 12;
        pos += 12 + len;
    }
    return 0;
}

TEST_F(MapFileTest, FixtureIsANonTrivialMap) {
    EXPECT_EQ(map_.keyframe_count(), 6u);
    EXPECT_GT(map_.point_count(), 150u);
    EXPECT_FALSE(map_.keyframe(0)->covisibility().empty());
}

TEST_F(MapFileTest, DecodeReproducesTheMapAndReencodesIdentically) {
    const mapfile::RouteMap loaded = mapfile::decode(bytes_.data(), bytes_.size(), "mem");
    expect_same_map(map_, *loaded.map);
    EXPECT_EQ(loaded.settings.camera.fx(), settings_.camera.fx());
    EXPECT_EQ(loaded.settings.camera.distortion().k1, settings_.camera.distortion().k1);
    EXPECT_EQ(loaded.settings.orb.n_features, settings_.orb.n_features);
    EXPECT_EQ(mapfile::encode(loaded.settings, *loaded.map), bytes_);
}

TEST_F(MapFileTest, ARestoredMapKeepsGrowingWithFreshIds) {
    mapfile::RouteMap loaded = mapfile::decode(bytes_.data(), bytes_.size(), "mem");
    const auto ids = map_.point_ids();
    const data::PointId fresh = loaded.map->add_point(Eigen::Vector3d(0, 0, 5), 0).id();
    EXPECT_GT(fresh, ids.back());
    const data::KeyframeId kf =
        loaded.map->add_keyframe(99, Timestamp::from_ns(5), {}, Eigen::Isometry3d::Identity(), 640, 480).id();
    EXPECT_EQ(kf, 6);
}

TEST_F(MapFileTest, SaveLoadFileRoundTrip) {
    test::TempDir dir;
    const std::string path = dir.file("route.map");
    mapfile::save(path, settings_, map_);
    EXPECT_EQ(std::filesystem::file_size(path), bytes_.size());
    const mapfile::RouteMap loaded = mapfile::load(path);
    expect_same_map(map_, *loaded.map);
    // Saving over it again leaves exactly one file behind: no temporary files.
    mapfile::save(path, loaded.settings, *loaded.map);
    EXPECT_EQ(
        std::distance(std::filesystem::directory_iterator(dir.path()), std::filesystem::directory_iterator()),
        1);
    EXPECT_EQ(test::read_file(path), std::string(bytes_.begin(), bytes_.end()));
}

TEST_F(MapFileTest, FailedSaveLeavesTheOldFileAndNoTemporary) {
    test::TempDir dir;
    const std::string good = dir.file("route.map");
    mapfile::save(good, settings_, map_);
    // A directory in the way of the rename: the save must fail cleanly.
    std::filesystem::create_directories(dir.path() / "busy" / "child");
    EXPECT_THROW(mapfile::save(dir.file("busy"), settings_, map_), Error);
    EXPECT_THROW(mapfile::save(dir.file("missing/route.map"), settings_, map_), Error);
    EXPECT_EQ(
        std::distance(std::filesystem::directory_iterator(dir.path()), std::filesystem::directory_iterator()),
        2);
    EXPECT_NO_THROW(mapfile::load(good));
}

TEST_F(MapFileTest, EveryTruncationIsRefused) {
    for (std::size_t n = 0; n < bytes_.size(); n += (n < 64 ? 1 : 97)) {
        const Bytes cut(bytes_.begin(), bytes_.begin() + static_cast<long>(n));
        EXPECT_NE(decode_error(cut), "") << "length " << n;
    }
}

TEST_F(MapFileTest, FlippedBytesAreCaughtByTheChecksum) {
    for (std::size_t pos = 32; pos < bytes_.size(); pos += 131) {
        Bytes b = bytes_;
        b[pos] ^= 0x5a;
        EXPECT_NE(decode_error(b).find("checksum"), std::string::npos) << "byte " << pos;
    }
}

TEST_F(MapFileTest, HeaderProblemsAreNamed) {
    Bytes b = bytes_;
    b[0] = 'X';
    EXPECT_NE(decode_error(b).find("not a blindnav map"), std::string::npos);
    b = bytes_;
    b[8] = 9;
    EXPECT_NE(decode_error(b).find("format version 9"), std::string::npos);
    b = bytes_;
    b[12] = 77;
    EXPECT_NE(decode_error(b).find("descriptor pattern"), std::string::npos);
    b = bytes_;
    b.push_back(0);
    EXPECT_NE(decode_error(b).find("trailing"), std::string::npos);
    EXPECT_NE(decode_error(Bytes{}).find("truncated"), std::string::npos);
}

TEST_F(MapFileTest, HostileCountsWithAValidChecksumAreRefused) {
    const std::size_t kfrm = section_body(bytes_, "KFRM");
    ASSERT_GT(kfrm, 0u);
    for (std::uint64_t hostile : {std::uint64_t{7}, std::uint64_t{1} << 40, ~std::uint64_t{0}}) {
        Bytes b = bytes_;
        std::memcpy(b.data() + kfrm, &hostile, 8);
        reseal(b);
        EXPECT_NE(decode_error(b), "") << hostile;
    }
    // The first keyframe's feature count (after id, frame index, stamp and a 12-double pose).
    Bytes b = bytes_;
    const std::uint64_t huge = 99'999;
    std::memcpy(b.data() + kfrm + 8 + 24 + 96, &huge, 8);
    reseal(b);
    EXPECT_NE(decode_error(b).find("feature count"), std::string::npos);
}

TEST_F(MapFileTest, BrokenLinksWithAValidChecksumAreRefused) {
    // First feature of the first keyframe: x, y, angle, level (u8), descriptor, point id.
    const std::size_t first_feature = section_body(bytes_, "KFRM") + 8 + 24 + 96 + 8;
    Bytes b = bytes_;
    const data::PointId bogus = 123456;
    std::memcpy(b.data() + first_feature + 45, &bogus, 8);
    reseal(b);
    EXPECT_NE(decode_error(b), "");

    // A non-rotation pose.
    b = bytes_;
    const double two = 2.0;
    std::memcpy(b.data() + section_body(bytes_, "KFRM") + 8 + 24, &two, 8);
    reseal(b);
    EXPECT_NE(decode_error(b).find("not a rotation"), std::string::npos);

    // A keypoint level beyond the pyramid.
    b = bytes_;
    const std::uint8_t level = 8;
    std::memcpy(b.data() + first_feature + 12, &level, 1);
    reseal(b);
    EXPECT_NE(decode_error(b).find("level"), std::string::npos);

    // A NaN in the camera.
    b = bytes_;
    const double nan = std::nan("");
    std::memcpy(b.data() + section_body(bytes_, "CAMR"), &nan, 8);
    reseal(b);
    EXPECT_NE(decode_error(b).find("camera fx"), std::string::npos);
}

TEST_F(MapFileTest, AncillarySectionsAreKeptAndUnknownCriticalOnesRefused) {
    const std::map<mapfile::SectionTag, Bytes> extra = {{mapfile::tag("rout"), Bytes{1, 2, 3}}};
    const Bytes with = mapfile::encode(settings_, map_, extra);
    const mapfile::RouteMap loaded = mapfile::decode(with.data(), with.size(), "mem");
    EXPECT_EQ(loaded.extra_sections, extra);
    const Bytes critical = mapfile::encode(settings_, map_, {{mapfile::tag("XTRA"), Bytes{1}}});
    EXPECT_NE(decode_error(critical).find("XTRA"), std::string::npos);
}

// A map whose recording left parts that never met keeps each keyframe's segment, in a critical
// section that older readers refuse (they would join the parts across the gap); a map of one
// segment is written without it, as before.
TEST_F(MapFileTest, SegmentsOfARouteInPartsRoundTripAndAreValidated) {
    EXPECT_EQ(section_body(bytes_, "SGMT"), 0u) << "a map of one segment has no segment section";
    const auto order = map_.keyframes_in_order();
    for (std::size_t k = order.size() / 2; k < order.size(); ++k)
        map_.keyframe(order[k])->set_segment(3);
    const Bytes parts = mapfile::encode(settings_, map_);
    ASSERT_NE(section_body(parts, "SGMT"), 0u);
    const mapfile::RouteMap loaded = mapfile::decode(parts.data(), parts.size(), "mem");
    expect_same_map(map_, *loaded.map);
    EXPECT_EQ(loaded.map->keyframes_in_order(3).size(), order.size() - order.size() / 2);
    EXPECT_EQ(mapfile::encode(loaded.settings, *loaded.map), parts);

    Bytes negative = parts;
    const std::int32_t minus_one = -1;
    std::memcpy(negative.data() + section_body(parts, "SGMT") + 8, &minus_one, 4);
    reseal(negative);
    EXPECT_NE(decode_error(negative).find("negative segment"), std::string::npos) << decode_error(negative);

    Bytes short_count = parts;
    const std::uint64_t fewer = order.size() - 1;
    std::memcpy(short_count.data() + section_body(parts, "SGMT"), &fewer, 8);
    reseal(short_count);
    EXPECT_NE(decode_error(short_count).find("SGMT"), std::string::npos) << decode_error(short_count);

    // Twice: the second is an unknown critical section.
    const std::size_t at = section_body(parts, "SGMT") - 12;
    Bytes twice = parts;
    twice.insert(twice.end(), parts.begin() + static_cast<std::ptrdiff_t>(at), parts.end());
    reseal(twice);
    EXPECT_NE(decode_error(twice).find("unexpected critical section 'SGMT'"), std::string::npos)
        << decode_error(twice);
}

// A rolling shutter's keyframes keep the rate their rows were corrected for; loading corrects the
// positions derived from the stored keypoints again, exactly as recording did.
TEST_F(MapFileTest, ARollingShuttersRatesRoundTripAndCorrectPositionsOnLoading) {
    EXPECT_EQ(section_body(bytes_, "rshu"), 0u) << "a global shutter's map has no readout section";
    settings_.readout_s = 0.03;
    const camera::PinholeCamera& c = settings_.camera;
    const camera::PinholeCamera pinhole(c.fx(), c.fy(), c.cx(), c.cy(), c.width(), c.height());
    const camera::RollingShutter shutter(settings_.readout_s, c.height());
    double moved = 0;
    int k = 0;
    for (data::KeyframeId id : map_.keyframes_in_order()) {
        data::Keyframe& kf = *map_.keyframe(id);
        const Eigen::Vector3d rate(0.1 * k, 1.5 - 0.4 * k, -0.05 * k);
        ++k;
        std::vector<Eigen::Vector2d> corrected = kf.features().undistorted;
        for (std::size_t i = 0; i < corrected.size(); ++i) {
            corrected[i] = camera::to_middle_row(pinhole, corrected[i],
                                                 shutter.row_time(kf.features().keypoints[i].pt.y), rate);
            moved = std::max(moved, (corrected[i] - kf.features().undistorted[i]).norm());
        }
        kf.set_readout_correction(rate, std::move(corrected));
    }
    EXPECT_GT(moved, 5.0);  // pixels: the correction is not a no-op
    const Bytes rolling = mapfile::encode(settings_, map_);
    const std::size_t body = section_body(rolling, "rshu");
    ASSERT_NE(body, 0u);
    const mapfile::RouteMap loaded = mapfile::decode(rolling.data(), rolling.size(), "mem");
    EXPECT_EQ(loaded.settings.readout_s, 0.03);
    EXPECT_TRUE(loaded.extra_sections.empty());
    expect_same_map(map_, *loaded.map);
    EXPECT_EQ(mapfile::encode(loaded.settings, *loaded.map), rolling);

    Bytes negative = rolling;
    const double minus = -0.01;
    std::memcpy(negative.data() + body, &minus, 8);
    reseal(negative);
    EXPECT_NE(decode_error(negative).find("readout out of range"), std::string::npos)
        << decode_error(negative);

    Bytes not_finite = rolling;
    const double nan = std::nan("");
    std::memcpy(not_finite.data() + body + 16, &nan, 8);
    reseal(not_finite);
    EXPECT_NE(decode_error(not_finite).find("rshu"), std::string::npos) << decode_error(not_finite);

    Bytes short_count = rolling;
    const std::uint64_t fewer = map_.keyframes_in_order().size() - 1;
    std::memcpy(short_count.data() + body + 8, &fewer, 8);
    reseal(short_count);
    EXPECT_NE(decode_error(short_count).find("do not list each keyframe"), std::string::npos)
        << decode_error(short_count);
}

TEST_F(MapFileTest, DroppingUnmatchedFeaturesKeepsEveryLinkAndShrinksTheFile) {
    // Give the first keyframe features that see no point, as recording leaves them.
    data::Map grown;
    test::build_fixture_map(grown);
    const std::size_t before = grown.keyframe(0)->features().size();
    std::vector<std::size_t> with_points;
    for (std::size_t i = 0; i < before; ++i) {
        if (grown.keyframe(0)->point(i) != data::kNone)
            with_points.push_back(i);
    }
    ASSERT_LT(with_points.size(), before);  // the fixture has single-view features
    const auto positions_before = grown.point_ids();
    grown.drop_unmatched_features();
    const data::Keyframe& kf = *grown.keyframe(0);
    EXPECT_EQ(kf.features().size(), with_points.size());
    EXPECT_EQ(kf.tracked_points(), static_cast<int>(with_points.size()));
    EXPECT_EQ(grown.point_ids(), positions_before);
    for (data::PointId id : grown.point_ids()) {
        for (const auto& [kf_id, f] : grown.point(id)->observations()) {
            EXPECT_EQ(grown.keyframe(kf_id)->point(static_cast<std::size_t>(f)), id);
        }
    }
    const Bytes compact = mapfile::encode(settings_, grown);
    EXPECT_LT(compact.size(), bytes_.size());
    const mapfile::RouteMap loaded = mapfile::decode(compact.data(), compact.size(), "mem");
    expect_same_map(grown, *loaded.map);
}

TEST(MapFile, MissingFileIsNamed) {
    try {
        mapfile::load("/nonexistent/route.map");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/route.map"), std::string::npos);
    }
}

}  // namespace
}  // namespace blindnav
