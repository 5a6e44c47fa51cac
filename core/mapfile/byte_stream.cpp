#include "core/mapfile/byte_stream.hpp"

#include <cmath>

namespace blindnav::mapfile {

double ByteReader::finite(const char* what) {
    const double v = get<double>(what);
    if (!std::isfinite(v))
        fail(std::string(what) + " is not a finite number");
    return v;
}

std::uint64_t ByteReader::count(const char* what, std::size_t item_bytes, std::uint64_t limit) {
    const auto n = get<std::uint64_t>(what);
    if (n > limit)
        fail(std::string(what) + " (" + std::to_string(n) + ") exceeds the limit " + std::to_string(limit));
    if (item_bytes > 0 && n > remaining() / item_bytes)
        fail(std::string(what) + " (" + std::to_string(n) + ") does not fit in the file");
    return n;
}

void ByteReader::fail(const std::string& what) const {
    throw Error(origin_ + ": corrupt map file: " + what + " (at byte " + std::to_string(pos_) + ")");
}

}  // namespace blindnav::mapfile
