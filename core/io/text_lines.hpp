#pragma once
// Line-oriented reading of the plain-text formats (TUM, KITTI, EuRoC) with messages that name the
// file and line number.

#include <functional>
#include <string>
#include <vector>

namespace blindnav::io {

// Calls `fn(fields, line_number)` for each non-empty line that does not start with '#'. Fields are
// split at whitespace and commas. Throws blindnav::Error when the file cannot be read.
void for_each_record(const std::string& path,
                     const std::function<void(const std::vector<std::string>&, int)>& fn);

// Parses a finite double; throws blindnav::Error naming path and line otherwise.
double parse_number(const std::string& field, const std::string& path, int line);

}  // namespace blindnav::io
