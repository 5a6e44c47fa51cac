#pragma once
// The one exception type that crosses module boundaries: its message is meant for a person
// (a field technician or an engineer), so it always names the file, key or value at fault.

#include <stdexcept>
#include <string>

namespace blindnav {

class Error : public std::runtime_error {
  public:
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace blindnav
