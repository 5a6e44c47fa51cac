#pragma once
// Short non-speech sounds that come before a prompt, so the kind of cue is known at once (and
// without words, for users who turn speech off). Ids are the cue policy's `earcon` names.

#include <string>

#include "drivers/audio/clip.hpp"

namespace blindnav::drivers {

// An unknown id gives an empty clip ("progress" is deliberately quiet: a single soft tick).
Clip make_earcon(const std::string& id, int sample_rate);

}  // namespace blindnav::drivers
