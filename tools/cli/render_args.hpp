// The options `raypack render` and `raypack profile` share (which scene, its
// size and seed, how to render it), and loading the scene they choose.
#pragma once

#include <cstdint>
#include <string>

#include "../scenes/scene_file.hpp"
#include "arg_cursor.hpp"
#include "raypack/raypack.hpp"

namespace raypack::tools {

/// The scene a render-like command was asked for.
struct SceneChoice {
  std::string path;  // a scene file, or
  std::string name;  // a built-in scene ("default" when neither is given)
  unsigned long width = 0, height = 0;  // 0: the scene's own
  unsigned long seed = 1;  // of random-N and points-N
};

/// Takes the argument under the cursor (and its value) if it is one of the
/// shared options: SCENE.json, --scene, --width, --height, --seed, --threads,
/// --method, --shading, --accel, --no-shadows. Anything else starting with '-'
/// is an unknown option: false with the error set, as for a bad value.
inline bool take_render_option(ArgCursor& cursor, SceneChoice* scene, RenderOptions* options, std::string* error) {
  const std::string& a = cursor.arg();
  std::string v;
  if (a == "--scene") {
    if (!cursor.value(&scene->name)) return *error = "--scene needs a name", false;
  } else if (a == "--width" || a == "--height" || a == "--seed") {
    unsigned long* target = a == "--width" ? &scene->width : a == "--height" ? &scene->height : &scene->seed;
    return a == "--seed" ? cursor.count(0, 4294967295ul, target, error) : cursor.count(1, 65536, target, error);
  } else if (a == "--threads") {
    unsigned long threads;
    if (!cursor.count(0, 1024, &threads, error)) return false;
    options->threads = unsigned(threads);
  } else if (a == "--method") {
    if (!cursor.value(&v) || !parse_method(v, &options->method))
      return *error = "--method must be stable, naive, geometric or precise, got '" + v + "'", false;
  } else if (a == "--shading") {
    if (!cursor.value(&v) || (v != "lambert" && v != "facing"))
      return *error = "--shading must be lambert or facing, got '" + v + "'", false;
    options->shading = v == "facing" ? Shading::Facing : Shading::Lambert;
  } else if (a == "--accel") {
    if (!cursor.value(&v) || !parse_accel(v, &options->accel))
      return *error = "--accel must be brute, bvh or auto, got '" + v + "'", false;
  } else if (a == "--no-shadows") {
    options->shadows = false;
  } else if (!a.empty() && a[0] == '-') {
    return *error = "unknown option '" + a + "' (see --help)", false;
  } else if (scene->path.empty()) {
    scene->path = a;
  } else {
    return *error = "more than one scene file given ('" + scene->path + "', '" + a + "')", false;
  }
  return true;
}

/// After the arguments: an error if they name both a scene file and a built-in scene.
inline bool scene_choice_clear(const SceneChoice& choice, std::string* error) {
  if (!choice.path.empty() && !choice.name.empty()) return *error = "give a scene file or --scene, not both", false;
  return true;
}

/// The chosen scene file or built-in scene, resized as asked.
inline bool load_chosen_scene(const SceneChoice& choice, SceneDesc* desc, std::string* error) {
  if (!choice.path.empty()) {
    if (!load_scene_file(choice.path, desc, error)) return false;
  } else if (!builtin_scene(choice.name.empty() ? "default" : choice.name, choice.seed, desc)) {
    return *error = "unknown scene '" + choice.name + "' (built-in: " + builtin_scene_names() + ")", false;
  }
  if (choice.width) desc->camera.width = uint32_t(choice.width);
  if (choice.height) desc->camera.height = uint32_t(choice.height);
  return true;
}

}  // namespace raypack::tools
