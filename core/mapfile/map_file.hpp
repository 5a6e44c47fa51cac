#pragma once
// The route map file: everything localization and guidance need from a recording, in one
// versioned, checksummed, little-endian binary file.
//
// Layout (all integers little-endian):
//   header  "BNAVMAP\0", u32 format version, u32 BRIEF pattern version, u64 payload bytes,
//           u32 CRC-32 (zlib) of the payload, u32 reserved (0)
//   payload a sequence of sections: 4-character tag, u64 length, bytes.
// Sections whose tag starts with an upper-case letter are critical (a reader that does not know one
// refuses the file); a lower-case first letter marks an ancillary section that an older reader may
// skip (the convention of PNG chunks). Critical sections of version 1, in this order:
//   CAMR camera and ORB settings, KFRM keyframes, MPTS map points, ORDR recording order (the route),
//   then, only in a map whose recording left parts that never met (Keyframe::segment), SGMT: each
//   route keyframe's segment (i32, route order). A reader without SGMT refuses such a file rather
//   than join the parts across the gap; a map of one segment is written as before.
// Per feature the file keeps position, angle, level and descriptor; the undistorted position is
// derived again on loading exactly as the extractor derives it, the keypoint size from its level,
// and the FAST response (read only while extracting) is not kept.
// Ancillary, written only for a rolling-shutter camera (CameraSettings::readout_s): rshu, the
// readout and each route keyframe's rotation rate, by which its positions are corrected on loading
// as when it was recorded.
// Modules above the map (place recognition, guidance) add their own sections as `extra_sections`.
//
// Loading checks every count, index, id and number against the file's own bounds before it is used:
// a truncated, corrupted or hostile file gives blindnav::Error, never a crash or an out-of-bounds read.

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/camera/camera_settings.hpp"
#include "core/data/map.hpp"

namespace blindnav::mapfile {

inline constexpr std::uint32_t kFormatVersion = 1;

using SectionTag = std::array<char, 4>;
SectionTag tag(const char (&four)[5]);

struct RouteMap {
    camera::CameraSettings settings;
    std::unique_ptr<data::Map> map = std::make_unique<data::Map>();
    std::map<SectionTag, std::vector<std::uint8_t>> extra_sections;  // owned and validated by their readers
};

// Serializes a map. Culled keyframes and points are not in a Map, so they are not written.
std::vector<std::uint8_t> encode(const camera::CameraSettings& settings, const data::Map& map,
                                 const std::map<SectionTag, std::vector<std::uint8_t>>& extra_sections = {});
// Parses and validates; `origin` names the source in error messages.
RouteMap decode(const std::uint8_t* data, std::size_t size, const std::string& origin);

// Writes atomically: a temporary file beside `path`, fsync, rename, fsync of the folder. A failed or
// interrupted save leaves any earlier file at `path` untouched.
void save(const std::string& path, const camera::CameraSettings& settings, const data::Map& map,
          const std::map<SectionTag, std::vector<std::uint8_t>>& extra_sections = {});
void write_atomically(const std::string& path, const std::vector<std::uint8_t>& bytes);
RouteMap load(const std::string& path);

}  // namespace blindnav::mapfile
