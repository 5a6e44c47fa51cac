#include "core/sim/scene_spec.hpp"

#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "core/common/error.hpp"
#include "core/sim/world_builder.hpp"

// Scene files are JSON (nlohmann/json) or YAML (yaml-cpp); YAML is converted to the same JSON
// tree so that one reader validates both.

namespace blindnav::sim {
namespace {

using nlohmann::json;

json yaml_to_json(const YAML::Node& node) {
    switch (node.Type()) {
        case YAML::NodeType::Sequence: {
            json arr = json::array();
            for (const auto& item : node)
                arr.push_back(yaml_to_json(item));
            return arr;
        }
        case YAML::NodeType::Map: {
            json obj = json::object();
            for (const auto& kv : node)
                obj[kv.first.as<std::string>()] = yaml_to_json(kv.second);
            return obj;
        }
        case YAML::NodeType::Scalar: {
            const std::string s = node.Scalar();
            if (s == "true" || s == "yes")
                return true;
            if (s == "false" || s == "no")
                return false;
            try {
                std::size_t used = 0;
                const double v = std::stod(s, &used);
                if (used == s.size())
                    return v;
            } catch (const std::exception&) {
            }
            return s;
        }
        default:
            return nullptr;
    }
}

class Fields {
  public:
    Fields(const json& j, std::string where) : j_(j), where_(std::move(where)) {
        if (!j_.is_object())
            fail("", "must be an object");
    }
    bool has(const char* key) const { return j_.contains(key) && !j_[key].is_null(); }
    double number(const char* key) const {
        if (!has(key) || !j_[key].is_number())
            fail(key, "must be a number");
        return j_[key].get<double>();
    }
    double number_or(const char* key, double fallback) const { return has(key) ? number(key) : fallback; }
    double positive(const char* key, double fallback) const {
        const double v = number_or(key, fallback);
        if (!(v > 0))
            fail(key, "must be positive");
        return v;
    }
    bool flag_or(const char* key, bool fallback) const {
        if (!has(key))
            return fallback;
        if (!j_[key].is_boolean())
            fail(key, "must be true or false");
        return j_[key].get<bool>();
    }
    std::string text_or(const char* key, const std::string& fallback) const {
        if (!has(key))
            return fallback;
        if (!j_[key].is_string())
            fail(key, "must be a string");
        return j_[key].get<std::string>();
    }
    template <int N>
    Eigen::Matrix<double, N, 1> vec(const char* key) const {
        if (!has(key) || !j_[key].is_array() || j_[key].size() != N)
            fail(key, "must be a list of " + std::to_string(N) + " numbers");
        Eigen::Matrix<double, N, 1> v;
        for (int i = 0; i < N; ++i) {
            if (!j_[key][static_cast<std::size_t>(i)].is_number())
                fail(key, "must hold numbers");
            v[i] = j_[key][static_cast<std::size_t>(i)].get<double>();
        }
        return v;
    }
    const json& list(const char* key) const {
        if (!has(key) || !j_[key].is_array())
            fail(key, "must be a list");
        return j_[key];
    }
    const json& object(const char* key) const { return j_[key]; }
    [[noreturn]] void fail(const std::string& key, const std::string& what) const {
        throw Error(where_ + (key.empty() ? "" : "." + key) + " " + what);
    }
    const std::string& where() const { return where_; }

  private:
    const json& j_;
    std::string where_;
};

SceneSpec from_json(const json& root, const std::string& path) {
    const Fields f(root, path + ": scene");
    SceneSpec s;
    s.name = f.text_or("name", "scene");
    for (const auto& p : f.list("route")) {
        if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
            f.fail("route", "points must be [x, z] pairs of numbers");
        }
        s.route.emplace_back(p[0].get<double>(), p[1].get<double>());
    }
    if (s.route.size() < 2)
        f.fail("route", "needs at least two points");
    s.outdoor = f.text_or("kind", "indoor") == "outdoor";
    if (f.text_or("kind", "indoor") != "indoor" && !s.outdoor)
        f.fail("kind", "must be indoor or outdoor");
    s.corridor_width = f.positive("corridor_width", s.corridor_width);
    if (s.corridor_width < 1.0 || s.corridor_width > 10)
        f.fail("corridor_width", "must be in [1, 10] m");
    s.wall_height = f.positive("wall_height", s.wall_height);
    s.ceiling = f.flag_or("ceiling", !s.outdoor);
    s.eye_height = f.positive("eye_height", s.eye_height);
    if (s.eye_height >= s.wall_height && s.ceiling)
        f.fail("eye_height", "must be below the ceiling");
    s.texture_poor = f.flag_or("texture_poor", false);
    s.seed = static_cast<std::uint64_t>(f.number_or("seed", 1));
    if (f.has("surfaces")) {
        int i = 0;
        for (const auto& j : f.list("surfaces")) {
            const Fields g(j, f.where() + ".surfaces[" + std::to_string(i++) + "]");
            ExtraSurface e;
            e.origin = g.vec<3>("origin");
            e.u_axis = g.vec<3>("u");
            e.v_axis = g.vec<3>("v");
            if (std::abs(e.u_axis.normalized().dot(e.v_axis.normalized())) > 1e-6 || e.u_axis.norm() < 1e-9 ||
                e.v_axis.norm() < 1e-9) {
                g.fail("u", "and v must be non-zero and perpendicular");
            }
            e.width = g.positive("width", 1);
            e.height = g.positive("height", 1);
            e.material = parse_material(g.text_or("material", "plaster"));
            e.texels_per_metre = g.positive("texels_per_metre", 200);
            s.extra_surfaces.push_back(e);
        }
    }
    if (f.has("obstacles")) {
        std::vector<Obstacle> obstacles;
        int i = 0;
        for (const auto& j : f.list("obstacles")) {
            const Fields g(j, f.where() + ".obstacles[" + std::to_string(i++) + "]");
            Obstacle o;
            o.centre = g.vec<2>("position");
            o.facing = g.has("facing") ? Eigen::Vector2d(g.vec<2>("facing")) : Eigen::Vector2d(0, -1);
            if (o.facing.norm() < 1e-9)
                g.fail("facing", "must not be zero");
            o.facing.normalize();
            o.width = g.positive("width", 0.6);
            o.height = g.positive("height", 1.5);
            o.photo = g.text_or("photo", "");
            o.label = g.text_or("class", o.photo.empty() ? "board" : photo_class(o.photo));
            o.on_route = g.flag_or("on_route", false);
            obstacles.push_back(o);
        }
        s.obstacles = obstacles;
    }
    if (f.has("walker")) {
        const Fields w(f.object("walker"), f.where() + ".walker");
        if (w.has("record_speed"))
            s.walker.record_speed = w.positive("record_speed", 1.15);
        if (w.has("navigate_speed"))
            s.walker.navigate_speed = w.positive("navigate_speed", 1.15);
        if (w.has("start_offset"))
            s.walker.start_offset = w.vec<2>("start_offset");
        if (w.has("past_start_m")) {
            s.walker.past_start_m = w.number("past_start_m");
            if (s.walker.past_start_m < 0 || s.walker.past_start_m > 10)
                w.fail("past_start_m", "must be in [0, 10] m");
        }
        if (w.has("excursions")) {
            std::vector<Excursion> list;
            int i = 0;
            for (const auto& j : w.list("excursions")) {
                const Fields e(j, w.where() + ".excursions[" + std::to_string(i++) + "]");
                list.push_back({e.number("start_m"), e.positive("duration_s", 3), e.number("offset_m")});
            }
            s.walker.excursions = list;
        }
    }
    return s;
}

}  // namespace

SceneSpec load_scene_spec(const std::string& path) {
    std::ifstream in(path);
    if (!in)
        throw Error(path + ": cannot open scene file");
    std::stringstream text;
    text << in.rdbuf();
    json root;
    const bool yaml = path.ends_with(".yaml") || path.ends_with(".yml");
    try {
        root = yaml ? yaml_to_json(YAML::Load(text.str())) : json::parse(text.str());
    } catch (const std::exception& e) {
        throw Error(path + ": not valid " + (yaml ? "YAML" : "JSON") + ": " + e.what());
    }
    return from_json(root, path);
}

}  // namespace blindnav::sim
