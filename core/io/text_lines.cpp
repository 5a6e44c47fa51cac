#include "core/io/text_lines.hpp"

#include <charconv>
#include <cmath>
#include <fstream>

#include "core/common/error.hpp"

namespace blindnav::io {

void for_each_record(const std::string& path,
                     const std::function<void(const std::vector<std::string>&, int)>& fn) {
    std::ifstream in(path);
    if (!in) {
        throw Error(path + ": cannot open");
    }
    std::string line;
    std::vector<std::string> fields;
    int number = 0;
    while (std::getline(in, line)) {
        ++number;
        if (!line.empty() && line.back() == '\r') {
            line.pop_back();
        }
        const std::size_t first = line.find_first_not_of(" \t");
        if (first == std::string::npos || line[first] == '#') {
            continue;
        }
        fields.clear();
        std::string current;
        for (char c : line) {
            if (c == ' ' || c == '\t' || c == ',') {
                if (!current.empty()) {
                    fields.push_back(current);
                    current.clear();
                }
            } else {
                current.push_back(c);
            }
        }
        if (!current.empty()) {
            fields.push_back(current);
        }
        fn(fields, number);
    }
    if (in.bad()) {
        throw Error(path + ": read error");
    }
}

double parse_number(const std::string& field, const std::string& path, int line) {
    double v = 0;
    const char* begin = field.data();
    const char* end = field.data() + field.size();
    if (!field.empty() && *begin == '+') {
        ++begin;
    }
    const auto [ptr, ec] = std::from_chars(begin, end, v);
    if (ec != std::errc() || ptr != end || !std::isfinite(v)) {
        throw Error(path + ":" + std::to_string(line) + ": \"" + field + "\" is not a number");
    }
    return v;
}

}  // namespace blindnav::io
