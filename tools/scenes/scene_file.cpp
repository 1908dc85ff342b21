// JSON scene loading with nlohmann-json. Every value is checked here, with its
// JSON path in the message, before the kernel sees it.
//
// {
//   "camera": {"position": [x,y,z], "look_at": [x,y,z], "up": [x,y,z],
//              "vfov": degrees, "width": px, "height": px},
//   "background": [r,g,b],
//   "spheres": [{"center": [x,y,z], "radius": r, "albedo": [r,g,b] or a number}],
//   "lights":  [{"direction": [x,y,z], "color": [r,g,b], "intensity": i}]
// }
#include "scene_file.hpp"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>

namespace raypack::tools {
namespace {

using nlohmann::json;

struct ParseError {
  std::string message;
};

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw ParseError{path + ": " + what}; }

std::string show(const json& v) {
  std::string s = v.dump();
  return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

void check_keys(const json& obj, const std::string& path, std::initializer_list<const char*> allowed) {
  if (!obj.is_object()) fail(path, "expected an object, got " + show(obj));
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool known = false;
    for (const char* k : allowed) known = known || it.key() == k;
    if (!known) {
      std::string list;
      for (const char* k : allowed) list += std::string(list.empty() ? "" : ", ") + k;
      fail(path, "unknown key \"" + it.key() + "\" (expected one of: " + list + ")");
    }
  }
}

float number(const json& v, const std::string& path) {
  if (!v.is_number()) fail(path, "expected a number, got " + show(v));
  const double d = v.get<double>();
  if (!std::isfinite(d) || std::fabs(d) > 3.0e38) fail(path, show(v) + " is not a finite float");
  return float(d);
}

void vec3(const json& v, const std::string& path, float out[3]) {
  if (!v.is_array() || v.size() != 3) fail(path, "expected an array of 3 numbers, got " + show(v));
  for (int k = 0; k < 3; ++k) out[k] = number(v[k], path + "[" + std::to_string(k) + "]");
}

uint32_t dimension(const json& v, const std::string& path) {
  if (!v.is_number_integer() || v.get<long long>() <= 0 || v.get<long long>() > 65536)
    fail(path, "expected an integer in [1, 65536], got " + show(v));
  return uint32_t(v.get<long long>());
}

void non_negative(const float* v, int n, const std::string& path) {
  for (int k = 0; k < n; ++k)
    if (v[k] < 0.f) fail(n == 1 ? path : path + "[" + std::to_string(k) + "]", std::to_string(v[k]) + " is negative");
}

void parse(const json& root, SceneDesc* desc) {
  check_keys(root, "scene", {"camera", "background", "spheres", "lights"});
  desc->name = "file";
  if (root.contains("camera")) {
    const json& c = root["camera"];
    check_keys(c, "camera", {"position", "look_at", "up", "vfov", "width", "height"});
    Camera& cam = desc->camera;
    if (c.contains("position")) vec3(c["position"], "camera.position", cam.pos);
    if (c.contains("look_at")) vec3(c["look_at"], "camera.look_at", cam.look_at);
    if (c.contains("up")) vec3(c["up"], "camera.up", cam.up);
    if (c.contains("vfov")) {
      cam.vfov_deg = number(c["vfov"], "camera.vfov");
      if (!(cam.vfov_deg > 0.f && cam.vfov_deg < 180.f))
        fail("camera.vfov", show(c["vfov"]) + " is not in (0, 180) degrees");
    }
    if (c.contains("width")) cam.width = dimension(c["width"], "camera.width");
    if (c.contains("height")) cam.height = dimension(c["height"], "camera.height");
    const float* p = cam.pos;
    const float* t = cam.look_at;
    if (p[0] == t[0] && p[1] == t[1] && p[2] == t[2]) fail("camera.look_at", "equals camera.position");
  }
  if (root.contains("background")) {
    // The library accepts any finite background (a negative one can mark
    // misses in an API caller's image); a scene file is a colour, so >= 0.
    vec3(root["background"], "background", desc->background);
    non_negative(desc->background, 3, "background");
  }
  if (root.contains("spheres")) {
    const json& list = root["spheres"];
    if (!list.is_array()) fail("spheres", "expected an array, got " + show(list));
    desc->spheres.reserve(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = "spheres[" + std::to_string(i) + "]";
      const json& s = list[i];
      check_keys(s, path, {"center", "radius", "albedo"});
      Sphere sphere;
      if (s.contains("center")) vec3(s["center"], path + ".center", sphere.center);
      if (s.contains("radius")) {
        sphere.radius = number(s["radius"], path + ".radius");
        if (!(sphere.radius > 0.f)) fail(path + ".radius", show(s["radius"]) + " is not > 0");
        if (!(sphere.radius >= kMinRadius && sphere.radius <= kMaxRadius))
          fail(path + ".radius", show(s["radius"]) + " is not in [1e-18, 1e18]");
      }
      if (s.contains("albedo")) {
        if (s["albedo"].is_number()) {
          const float a = number(s["albedo"], path + ".albedo");
          sphere.albedo[0] = sphere.albedo[1] = sphere.albedo[2] = a;
        } else {
          vec3(s["albedo"], path + ".albedo", sphere.albedo);
        }
        non_negative(sphere.albedo, 3, path + ".albedo");
      }
      desc->spheres.push_back(sphere);
    }
  }
  if (root.contains("lights")) {
    const json& list = root["lights"];
    if (!list.is_array()) fail("lights", "expected an array, got " + show(list));
    desc->lights.clear();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = "lights[" + std::to_string(i) + "]";
      const json& l = list[i];
      check_keys(l, path, {"direction", "color", "intensity"});
      DistantLight light;
      if (l.contains("direction")) vec3(l["direction"], path + ".direction", light.direction);
      const float* d = light.direction;
      if (double(d[0]) * d[0] + double(d[1]) * d[1] + double(d[2]) * d[2] == 0.0)
        fail(path + ".direction", "has zero length");
      if (l.contains("color")) {
        vec3(l["color"], path + ".color", light.color);
        non_negative(light.color, 3, path + ".color");
      }
      if (l.contains("intensity")) {
        light.intensity = number(l["intensity"], path + ".intensity");
        non_negative(&light.intensity, 1, path + ".intensity");
      }
      desc->lights.push_back(light);
    }
  }
}

}  // namespace

bool parse_scene_json(const std::string& text, SceneDesc* desc, std::string* error) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for numbers beyond double (1e400).
    *error = std::string("not valid JSON: ") + e.what();
    return false;
  }
  SceneDesc parsed;
  // A file without "lights" gets one white light from above and behind the camera.
  DistantLight light;
  light.direction[0] = -1.f, light.direction[1] = -1.f, light.direction[2] = -1.f;
  light.intensity = 3.f;
  parsed.lights = {light};
  try {
    parse(root, &parsed);
  } catch (const ParseError& e) {
    *error = e.message;
    return false;
  } catch (const json::exception& e) {
    *error = std::string("invalid scene: ") + e.what();
    return false;
  }
  *desc = std::move(parsed);
  return true;
}

bool load_scene_file(const std::string& path, SceneDesc* desc, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = path + ": cannot open";
    return false;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (!parse_scene_json(text.str(), desc, error)) {
    *error = path + ": " + *error;
    return false;
  }
  return true;
}

}  // namespace raypack::tools
