// libFuzzer target for the map file loader. The checksum would stop almost every mutation at the
// header, so for inputs whose first byte is even the harness re-seals the header (length and CRC)
// before decoding: that drives the mutations into the section parsers and their bounds checks.
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "core/common/error.hpp"
#include "core/mapfile/map_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::uint8_t> bytes(data, data + size);
    if (size >= 32 && (data[0] & 1) == 0) {
        bytes[0] = 'B';  // the magic's first byte carries the harness's switch
        const std::uint64_t payload = size - 32;
        std::memcpy(bytes.data() + 16, &payload, 8);
        const auto crc = static_cast<std::uint32_t>(
            crc32(crc32(0L, Z_NULL, 0), bytes.data() + 32, static_cast<uInt>(payload)));
        std::memcpy(bytes.data() + 24, &crc, 4);
    }
    try {
        const blindnav::mapfile::RouteMap map = blindnav::mapfile::decode(bytes.data(), bytes.size(), "fuzz");
        // A map that loads must also encode again without trouble.
        (void)blindnav::mapfile::encode(map.settings, *map.map, map.extra_sections);
    } catch (const blindnav::Error&) {
    }
    return 0;
}
