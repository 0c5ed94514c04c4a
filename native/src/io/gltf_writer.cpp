// Writing glTF 2.0: a scene read from glTF is copied with its point lights
// replaced; a scene made from arrays (the Blender add-on's export) is written
// as one primitive whose attributes round-trip through the reader exactly.
#include <cmath>
#include <cstring>
#include <iomanip>
#include <sstream>

#include <glm/common.hpp>
#include <glm/gtc/quaternion.hpp>

#include "error.h"
#include "io/atomic_file.h"
#include "io/gltf.h"
#include "io/gltf_document.h"

namespace lightopt {

namespace {

// A rotation that takes the given up axis to glTF's +y.
glm::dvec3 toGltfAxes(const glm::dvec3 &p, Axis up) {
    switch (up) {
    case Axis::X: return {-p.y, p.x, p.z};
    case Axis::Y: return p;
    case Axis::Z: return {p.x, p.z, -p.y};
    }
    return p;
}

// The same rotation applied to a lamp's orientation: its local axes keep
// pointing where they pointed (glTF's lights shine along local -Z too).
glm::dquat toGltfAxes(const glm::dquat &q, Axis up) {
    glm::dmat3 turn(1.0);
    for (int k = 0; k < 3; ++k) turn[k] = toGltfAxes(glm::dvec3(k == 0, k == 1, k == 2), up);
    return glm::normalize(glm::quat_cast(turn) * q);
}

// A point or spot light as KHR_lights_punctual's: candela = W 683 / (4 pi)
// (a spot has the point light's intensity inside its cone); the cone as
// Blender's glTF exporter writes it: outer = spot_size / 2, inner = outer (1 - spot_blend).
tinygltf::Light punctual(const Light &in, const std::string &name) {
    tinygltf::Light light;
    light.name = name;
    light.type = in.type == LightType::Spot ? "spot" : "point";
    light.color = {in.color.x, in.color.y, in.color.z};
    light.intensity = in.power * kLumensPerWatt / (4.0 * M_PI);
    if (in.type == LightType::Spot) {
        light.spot.outerConeAngle = 0.5 * in.spot.size;
        light.spot.innerConeAngle = light.spot.outerConeAngle * (1.0 - in.spot.blend);
    }
    return light;
}

// An area light, in the node's extras (io/gltf_reader.cpp reads it back).
tinygltf::Value areaExtras(const Light &in) {
    tinygltf::Value::Object light;
    light["type"] = tinygltf::Value(std::string("area"));
    light["shape"] = tinygltf::Value(std::string(in.area.shape == AreaShape::Disk ? "disk" : "rectangle"));
    light["size"] = tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(in.area.size.x), tinygltf::Value(in.area.size.y)});
    light["power"] = tinygltf::Value(in.power);
    light["color"] = tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(in.color.x), tinygltf::Value(in.color.y),
                                                            tinygltf::Value(in.color.z)});
    tinygltf::Value::Object extras;
    extras["lightopt_light"] = tinygltf::Value(light);
    return tinygltf::Value(extras);
}

// A point or spot light's IES profile, in the node's extras (io/gltf_reader.cpp reads it back).
tinygltf::Value iesExtras(const IesProfile &profile) {
    tinygltf::Value::Object extras;
    extras["lightopt_ies"] = tinygltf::Value(profile.text());
    return tinygltf::Value(extras);
}

class ArrayModelBuilder {
public:
    ArrayModelBuilder(const Scene &scene, Axis up) : scene_(scene), up_(up) {}

    tinygltf::Model build() {
        model_.asset.version = "2.0";
        model_.asset.generator = "lightopt";
        model_.buffers.emplace_back();
        tinygltf::Primitive primitive;
        primitive.mode = TINYGLTF_MODE_TRIANGLES;
        primitive.attributes["POSITION"] = addVec3(scene_.positions(), true, true);
        primitive.attributes["NORMAL"] = addVec3(scene_.normals(), true, false);
        primitive.attributes["COLOR_0"] = addTargetAndWeight();
        primitive.attributes["_ALBEDO"] = addVec3(scene_.albedo(), false, false);
        primitive.indices = addIndices();
        primitive.material = addMaterial();
        tinygltf::Mesh mesh;
        mesh.name = "lightopt_scene";
        mesh.primitives.push_back(primitive);
        model_.meshes.push_back(mesh);
        tinygltf::Node node;
        node.name = "lightopt_scene";
        node.mesh = 0;
        model_.nodes.push_back(node);
        tinygltf::Scene gltf_scene;
        gltf_scene.nodes.push_back(0);
        model_.scenes.push_back(gltf_scene);
        model_.defaultScene = 0;
        return std::move(model_);
    }

private:
    int addView(const void *data, size_t bytes, int target) {
        std::vector<unsigned char> &buffer = model_.buffers[0].data;
        while (buffer.size() % 4) buffer.push_back(0);
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = buffer.size();
        view.byteLength = bytes;
        view.target = target;
        const auto *begin = static_cast<const unsigned char *>(data);
        buffer.insert(buffer.end(), begin, begin + bytes);
        model_.bufferViews.push_back(view);
        return int(model_.bufferViews.size() - 1);
    }

    int addAccessor(int view, int type, int component, size_t count) {
        tinygltf::Accessor accessor;
        accessor.bufferView = view;
        accessor.type = type;
        accessor.componentType = component;
        accessor.count = count;
        model_.accessors.push_back(accessor);
        return int(model_.accessors.size() - 1);
    }

    int addVec3(const std::vector<glm::vec3> &values, bool rotate, bool with_bounds) {
        std::vector<float> data;
        data.reserve(values.size() * 3);
        glm::dvec3 lo(INFINITY), hi(-INFINITY);
        for (const glm::vec3 &v : values) {
            const glm::dvec3 out = rotate ? toGltfAxes(glm::dvec3(v), up_) : glm::dvec3(v);
            data.insert(data.end(), {float(out.x), float(out.y), float(out.z)});
            lo = glm::min(lo, glm::dvec3(glm::vec3(out)));
            hi = glm::max(hi, glm::dvec3(glm::vec3(out)));
        }
        const int view = addView(data.data(), data.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
        const int accessor = addAccessor(view, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT, values.size());
        if (with_bounds) {  // POSITION must carry its bounds
            model_.accessors[size_t(accessor)].minValues = {lo.x, lo.y, lo.z};
            model_.accessors[size_t(accessor)].maxValues = {hi.x, hi.y, hi.z};
        }
        return accessor;
    }

    int addTargetAndWeight() {
        std::vector<float> data;
        data.reserve(scene_.vertexCount() * 4);
        for (size_t v = 0; v < scene_.vertexCount(); ++v) {
            const glm::vec3 &t = scene_.target()[v];
            data.insert(data.end(), {t.x, t.y, t.z, scene_.weight()[v]});
        }
        const int view = addView(data.data(), data.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
        return addAccessor(view, TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_FLOAT, scene_.vertexCount());
    }

    int addIndices() {
        const auto &triangles = scene_.triangles();
        const int view = addView(triangles.data(), triangles.size() * sizeof(glm::uvec3),
                                 TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
        return addAccessor(view, TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                           triangles.size() * 3);
    }

    // Other viewers see the area-weighted mean albedo; lightopt reads _ALBEDO.
    int addMaterial() {
        glm::dvec3 sum(0.0);
        double area = 0.0;
        for (size_t v = 0; v < scene_.vertexCount(); ++v) {
            sum += glm::dvec3(scene_.albedo()[v]) * scene_.area()[v];
            area += scene_.area()[v];
        }
        const glm::dvec3 mean = area > 0.0 ? sum / area : glm::dvec3(1.0);
        tinygltf::Material material;
        material.name = "lightopt_albedo";
        material.pbrMetallicRoughness.baseColorFactor = {mean.x, mean.y, mean.z, 1.0};
        material.pbrMetallicRoughness.metallicFactor = 0.0;
        material.pbrMetallicRoughness.roughnessFactor = 1.0;
        model_.materials.push_back(material);
        return int(model_.materials.size() - 1);
    }

    const Scene &scene_;
    Axis up_;
    tinygltf::Model model_;
};

std::string lightName(size_t index) {
    std::ostringstream name;
    name << "lightopt_light_" << std::setw(3) << std::setfill('0') << index;
    return name.str();
}

void replaceLights(tinygltf::Model &model, const Scene &scene, const LightSet &lights, Axis up) {
    model.lights.clear();
    for (tinygltf::Node &node : model.nodes) {
        node.extensions.erase("KHR_lights_punctual");
        if (node.extras.IsObject() && (node.extras.Has("lightopt_light") || node.extras.Has("lightopt_ies")))
            node.extras = tinygltf::Value();
    }
    if (model.scenes.empty()) model.scenes.emplace_back();
    if (model.defaultScene < 0 || model.defaultScene >= int(model.scenes.size())) model.defaultScene = 0;
    for (size_t i = 0; i < lights.size(); ++i) {
        tinygltf::Node node;
        node.name = lightName(i);
        const glm::dvec3 p = toGltfAxes(lights[i].position, up);
        node.translation = {p.x, p.y, p.z};
        if (lights[i].type != LightType::Point || lights[i].ies) {  // an IES profile turns with its lamp
            const glm::dquat q = toGltfAxes(lights[i].orientation, up);
            node.rotation = {q.x, q.y, q.z, q.w};
        }
        if (lights[i].type == LightType::Area) {
            node.extras = areaExtras(lights[i]);
        } else {
            if (lights[i].ies) node.extras = iesExtras(scene.iesProfile(lights[i].ies, i));
            model.lights.push_back(punctual(lights[i], node.name));
            tinygltf::Value::Object reference;
            reference["light"] = tinygltf::Value(int(model.lights.size() - 1));
            node.extensions["KHR_lights_punctual"] = tinygltf::Value(reference);
        }
        model.nodes.push_back(node);
        model.scenes[size_t(model.defaultScene)].nodes.push_back(int(model.nodes.size() - 1));
    }
}

bool endsWith(const std::string &text, const std::string &suffix) {
    return text.size() >= suffix.size() &&
           text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

void writeGltf(const std::string &path, const Scene &scene, const GltfDocument *source,
               const Settings &settings, const LightSet &lights) {
    // A document read from glTF is in glTF's axes already.
    const Axis up = source ? Axis::Y : settings.up;
    tinygltf::Model model = source ? source->model : ArrayModelBuilder(scene, up).build();
    replaceLights(model, scene, lights, up);
    const bool binary = endsWith(path, ".glb");
    // Into memory first (buffers and images embedded), so that the one
    // checked writer puts it on disk: tinygltf's own file writer ignores
    // write errors, and a full disk left half a file with status OK.
    std::ostringstream text;
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToStream(&model, text, !binary, binary))
        fail(LO_ERROR_IO, "cannot write '", path, "': tinygltf could not serialise the scene");
    writeTextAtomically(path, text.str());
}

}  // namespace lightopt
