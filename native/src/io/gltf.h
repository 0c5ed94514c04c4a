// glTF 2.0 scenes in and out (tinygltf).
//
// Reading: every mesh primitive of the default scene, in node order, with
// node transforms applied. target = COLOR_0 as linear RGB radiance, alpha =
// weight (VEC3 colours weigh 1; a primitive without COLOR_0 weighs 0).
// albedo = _ALBEDO where lightopt wrote one, else the material's
// baseColorFactor (textures are not sampled: a warning says so). Point lights
// of KHR_lights_punctual become lights, candela to watts as W = cd 4 pi / 683.
// A node's extras {"lightopt_mount": "ceiling" | "wall" | "region"} mark
// where lights may hang (SceneFile::mounting, Blender's custom properties
// export as extras). A point or spot light's node whose extras hold
// {"lightopt_ies": "<the LM-63 file's text>"} has that IES profile.
//
// Writing: the scene with its point lights replaced by the given ones.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "light.h"
#include "radiance/lights/ies.h"
#include "scene.h"
#include "settings.h"

namespace lightopt {

struct GltfDocument;  // the parsed file, kept to write results into it

// 683 lm/W: the luminous efficacy that ties watts to candela and lux.
inline constexpr double kLumensPerWatt = 683.0;

// The first vertex of one primitive of the file, and what the file calls it
// ("meshes[2].primitives[0]"), so that a problem found after reading names it.
struct VertexSource {
    size_t first_vertex;
    std::string element;
};

// The triangles a node or a material of the file holds, by its name, so a
// caller can mark them as mounting (lo_scene_mount_named).
struct NamedTriangles {
    std::string name;
    size_t first = 0, count = 0;
};

struct SceneFile : MeshVectors {
    LightSet lights;
    // The IES profiles its lights name (Light::ies, 1-based), one per
    // distinct text; the scene made from the file gets them in this order.
    std::vector<std::shared_ptr<const IesProfile>> ies_profiles;
    std::vector<VertexSource> sources;  // by first_vertex; empty where unknown
    std::vector<std::string> warnings;
    std::shared_ptr<const GltfDocument> document;  // null for BSP or arrays
    // The mounting its nodes' extras name (mounting.h): "lightopt_mount":
    // "ceiling" or "wall" marks the node's triangles, one byte per triangle
    // (empty when none is marked); "region" makes its world bounding box a
    // region, 6 doubles, and leaves its mesh out of the geometry.
    std::vector<uint8_t> mounting;
    std::vector<double> regions;
    std::vector<NamedTriangles> named;  // every node's and material's
};

SceneFile readGltf(const std::string &path);
// The same from bytes in memory (.glb by its magic, else .gltf JSON); name
// stands for the file in messages. External buffers are not read.
SceneFile readGltfBytes(const uint8_t *data, size_t size, const std::string &name);

// source: the document the scene was read from, or null to write the scene's
// own arrays (turned from settings.up to glTF's y-up).
void writeGltf(const std::string &path, const Scene &scene, const GltfDocument *source,
               const Settings &settings, const LightSet &lights);

}  // namespace lightopt
