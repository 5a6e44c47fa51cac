#include "drivers/audio/earcons.hpp"

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

namespace blindnav::drivers {
namespace {

struct Tone {
    double hz, seconds, gap_s;
};

Clip tones(const std::vector<Tone>& parts, int rate, double amplitude) {
    Clip c;
    c.sample_rate = rate;
    for (const Tone& t : parts) {
        const auto n = static_cast<std::size_t>(t.seconds * rate);
        const auto ramp = static_cast<std::size_t>(0.005 * rate);  // 5 ms fades: no clicks
        for (std::size_t i = 0; i < n; ++i) {
            double env = 1.0;
            if (i < ramp)
                env = static_cast<double>(i) / static_cast<double>(ramp);
            if (n - i < ramp)
                env = static_cast<double>(n - i) / static_cast<double>(ramp);
            const double v =
                amplitude * env * std::sin(2 * std::numbers::pi * t.hz * static_cast<double>(i) / rate);
            c.samples.push_back(static_cast<std::int16_t>(v * 32767));
        }
        c.samples.insert(c.samples.end(), static_cast<std::size_t>(t.gap_s * rate), 0);
    }
    return c;
}

}  // namespace

Clip make_earcon(const std::string& id, int rate) {
    // Urgent sounds are high, fast and repeated; calm ones are low and single.
    if (id == "obstacle")
        return tones({{1400, 0.06, 0.03}, {1400, 0.06, 0.03}, {1400, 0.06, 0.0}}, rate, 0.8);
    if (id == "lost")
        return tones({{880, 0.12, 0.02}, {660, 0.12, 0.02}, {440, 0.18, 0.0}}, rate, 0.7);
    if (id == "found" || id == "on_route")
        return tones({{523, 0.08, 0.01}, {784, 0.12, 0.0}}, rate, 0.5);
    if (id == "off_route")
        return tones({{330, 0.18, 0.05}, {330, 0.18, 0.0}}, rate, 0.7);
    if (id == "turn_left" || id == "turn_right" || id == "turn_around")
        return tones({{660, 0.08, 0.03}, {660, 0.08, 0.0}}, rate, 0.5);
    if (id == "turn_ahead")  // a turn is coming: soft, rising
        return tones({{523, 0.06, 0.02}, {659, 0.06, 0.0}}, rate, 0.35);
    if (id == "bear_left" || id == "bear_right")
        return tones({{660, 0.08, 0.0}}, rate, 0.5);
    if (id == "arrived")
        return tones({{523, 0.1, 0.02}, {659, 0.1, 0.02}, {784, 0.2, 0.0}}, rate, 0.5);
    if (id == "progress")
        return tones({{440, 0.03, 0.0}}, rate, 0.25);
    if (id == "mode")
        return tones({{600, 0.05, 0.02}, {900, 0.05, 0.0}}, rate, 0.5);
    if (id == "error")
        return tones({{220, 0.25, 0.0}}, rate, 0.7);
    return Clip{rate, {}};
}

Clip concatenate(const Clip& a, double gap_s, const Clip& b) {
    Clip c = a;
    if (c.samples.empty())
        c.sample_rate = b.sample_rate;
    if (!c.samples.empty() && !b.samples.empty())
        c.samples.insert(c.samples.end(), static_cast<std::size_t>(gap_s * c.sample_rate), 0);
    if (b.sample_rate == c.sample_rate) {
        c.samples.insert(c.samples.end(), b.samples.begin(), b.samples.end());
    } else {
        const double step = static_cast<double>(b.sample_rate) / c.sample_rate;
        for (double i = 0; i < static_cast<double>(b.samples.size()); i += step)
            c.samples.push_back(b.samples[static_cast<std::size_t>(i)]);
    }
    return c;
}

}  // namespace blindnav::drivers
