// JSON scene files: spheres, lights, camera and background, with defaults
// for missing fields and errors that name the field and the index.
#pragma once

#include <string>

#include "scene_desc.hpp"

namespace raypack::tools {

/// Parses JSON text. On failure returns false and sets `error` to a message
/// such as "spheres[3].radius: -1 is not > 0".
bool parse_scene_json(const std::string& text, SceneDesc* desc, std::string* error);
/// Reads and parses a file; the error names the file.
bool load_scene_file(const std::string& path, SceneDesc* desc, std::string* error);

}  // namespace raypack::tools
