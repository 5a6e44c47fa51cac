// Writes a small valid map file: the starting corpus of the map file fuzzer.
#include <fstream>

#include "core/mapfile/map_file.hpp"
#include "tests/support/map_fixture.hpp"

int main(int argc, char** argv) {
    if (argc != 2)
        return 2;
    blindnav::data::Map map;
    blindnav::test::build_fixture_map(map, 3, 40, 11);
    const auto bytes = blindnav::mapfile::encode(blindnav::test::fixture_settings(), map);
    std::ofstream(argv[1], std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    return 0;
}
