// Reading glTF 2.0 into flat arrays. Every index and byte range in the file is
// checked before it is used: the reader is fuzzed, and a malformed file must
// end in an Error that names the element, never in a crash.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "error.h"
#include "io/confined_files.h"
#include "io/gltf.h"
#include "io/gltf_document.h"
#include "io/input_file.h"
#include "io/input_limits.h"
#include "io/json_nesting.h"

namespace lightopt {

namespace {

constexpr int kMaxNodeDepth = 1024;
const char *const kMountNames[3] = {"ceiling", "wall", "region"};

template <int N>
using Element = std::array<double, N>;

// The extensions a file may require: the one lightopt reads. Any other
// (Draco or meshopt compression, mesh quantization, KTX2 textures, ...)
// changes what the data means, so reading as if it were absent is wrong.
const std::set<std::string> kReadExtensions = {"KHR_lights_punctual"};

// What an accessor may hold, by its use (glTF 2.0, 3.7.2.1 and 3.7.2.2).
enum class Use {
    kFloats,   // POSITION, NORMAL, _ALBEDO: FLOAT (quantized needs KHR_mesh_quantization)
    kColours,  // COLOR_0: FLOAT, or normalized UNSIGNED_BYTE or UNSIGNED_SHORT
    kIndices,  // UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT
};

std::string componentTypeName(int type) {
    switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE (5120)";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE (5121)";
    case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT (5122)";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT (5123)";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT (5125)";
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT (5126)";
    default: return "unknown (" + std::to_string(type) + ")";
    }
}

class GltfReader {
    // The meshes of the scene's nodes with their world transforms, in node
    // order, read after the walk.
    struct MeshInstance {
        int mesh;
        glm::dmat4 world;
        const std::vector<double> *weights;  // the node's morph weights
        uint8_t mount;                       // mountOf
        int node;
    };

public:
    GltfReader(const std::string &path, const tinygltf::Model &model, SceneFile &out)
        : path_(path), model_(model), out_(out) {}

    void read() {
        for (const std::string &extension : model_.extensionsRequired)
            if (!kReadExtensions.count(extension))
                failAt("extensionsRequired names ", extension,
                       ", which lightopt does not read (it reads KHR_lights_punctual only)");
        if (model_.scenes.empty()) failAt("the file has no scene");
        const int scene = model_.defaultScene >= 0 ? model_.defaultScene : 0;
        if (scene >= int(model_.scenes.size()))
            failAt("scene = ", scene, " is out of range (", model_.scenes.size(), " scenes)");
        if (model_.nodes.size() > kMaxNodes)
            failAt(model_.nodes.size(), " nodes is more than the ", kMaxNodes, " lightopt reads");
        visited_.assign(model_.nodes.size(), false);
        for (const int node : model_.scenes[size_t(scene)].nodes)
            visitNode(node, glm::dmat4(1.0), 0);
        // Counted before anything is read: meshes, primitives and nodes may
        // share accessors, so a small file can name millions of vertices.
        checkVertexBudget();
        for (const MeshInstance &instance : instances_) readInstance(instance);
        for (NamedTriangles &named : named_)
            if (!named.name.empty() && named.count > 0) out_.named.push_back(std::move(named));
        if (std::find(out_.mounting.begin(), out_.mounting.end(), uint8_t(1)) == out_.mounting.end() &&
            std::find(out_.mounting.begin(), out_.mounting.end(), uint8_t(2)) == out_.mounting.end())
            out_.mounting.clear();
        if (out_.triangles.empty()) failAt(sceneName(scene), " holds no triangles");
        if (model_.scenes.size() > 1)
            out_.warnings.push_back(path_ + ": " + sceneName(scene) + " is read, the other scenes are not");
    }

private:
    // "scenes[1] ('Lit', the default of 3)": which scene of the file is read.
    std::string sceneName(int scene) const {
        return "scenes[" + std::to_string(scene) + "] ('" + model_.scenes[size_t(scene)].name + "', the " +
               (model_.defaultScene >= 0 ? "default" : "first") + " of " + std::to_string(model_.scenes.size()) + ")";
    }

    template <typename... Parts>
    [[noreturn]] void failAt(const Parts &...parts) const {
        fail(LO_ERROR_IO, path_, ": ", parts...);
    }

    void visitNode(int index, const glm::dmat4 &parent, int depth) {
        if (index < 0 || index >= int(model_.nodes.size()))
            failAt("node index ", index, " is out of range (", model_.nodes.size(), " nodes)");
        if (depth > kMaxNodeDepth)
            failAt("nodes[", index, "] is nested more than ", kMaxNodeDepth, " deep");
        // Each node once: a node with two parents (or a cycle) would be
        // walked once per path to it, 2^40 times in a 40-level diamond.
        if (visited_[size_t(index)])
            failAt("nodes[", index, "] is reached twice (it has two parents, is in a cycle or is listed twice); "
                   "glTF nodes form trees");
        visited_[size_t(index)] = true;
        const tinygltf::Node &node = model_.nodes[size_t(index)];
        const glm::dmat4 world = parent * localTransform(node, index);
        if (node.mesh >= 0) instances_.push_back({node.mesh, world, &node.weights, mountOf(node, index), index});
        readLight(node, index, world);
        for (const int child : node.children) visitNode(child, world, depth + 1);
    }

    // What a node's extras say about mounting: 0 none, 1 ceiling, 2 wall, 3 region.
    uint8_t mountOf(const tinygltf::Node &node, int index) const {
        if (!node.extras.IsObject() || !node.extras.Has("lightopt_mount")) return 0;
        const tinygltf::Value &value = node.extras.Get("lightopt_mount");
        const std::string kind = value.IsString() ? value.Get<std::string>() : "";
        for (uint8_t k = 0; k < 3; ++k)
            if (kind == kMountNames[k]) return uint8_t(k + 1);
        failAt("nodes[", index, "] ('", node.name, "').extras.lightopt_mount is '", kind,
               "', not ceiling, wall or region");
    }

    // Reads the instance's mesh; a mounting surface marks its triangles, a
    // region keeps only its box.
    void readInstance(const MeshInstance &instance) {
        const size_t first_vertex = out_.vertexCount(), first_triangle = out_.triangles.size() / 3;
        const size_t named_before = named_.size();
        readMesh(instance.mesh, instance.world, *instance.weights);
        const size_t triangles = out_.triangles.size() / 3 - first_triangle;
        const tinygltf::Node &node = model_.nodes[size_t(instance.node)];
        if (instance.mount != 0 && triangles == 0)
            failAt("nodes[", instance.node, "] ('", node.name, "') is marked lightopt_mount = ",
                   kMountNames[instance.mount - 1], " but its mesh has no triangles");
        if (instance.mount == 3) {
            named_.resize(named_before);
            return keepRegion(first_vertex, first_triangle);
        }
        out_.mounting.insert(out_.mounting.end(), triangles, instance.mount);
        named_.push_back({node.name, first_triangle, triangles});
    }

    // The vertices from first_vertex on as a region's box, taken out of the mesh.
    void keepRegion(size_t first_vertex, size_t first_triangle) {
        glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
        for (size_t i = 3 * first_vertex; i < out_.positions.size(); i += 3)
            for (int k = 0; k < 3; ++k) {
                lo[k] = std::min(lo[k], double(out_.positions[i + size_t(k)]));
                hi[k] = std::max(hi[k], double(out_.positions[i + size_t(k)]));
            }
        out_.regions.insert(out_.regions.end(), {lo.x, lo.y, lo.z, hi.x, hi.y, hi.z});
        for (std::vector<float> *array : {&out_.positions, &out_.albedo, &out_.target})
            array->resize(3 * first_vertex);
        if (!out_.normals.empty()) out_.normals.resize(3 * first_vertex);
        out_.weight.resize(first_vertex);
        out_.triangles.resize(3 * first_triangle);
        while (!out_.sources.empty() && out_.sources.back().first_vertex >= first_vertex) out_.sources.pop_back();
    }

    glm::dmat4 localTransform(const tinygltf::Node &node, int index) const {
        if (node.matrix.size() == 16) {
            glm::dmat4 m = glm::make_mat4(node.matrix.data());
            checkFinite(glm::value_ptr(m), 16, "nodes[", index, "].matrix");
            return m;
        }
        if (!node.matrix.empty()) failAt("nodes[", index, "].matrix does not have 16 numbers");
        glm::dvec3 t(0.0), s(1.0);
        glm::dquat r(1.0, 0.0, 0.0, 0.0);
        if (node.translation.size() == 3) t = glm::make_vec3(node.translation.data());
        if (node.scale.size() == 3) s = glm::make_vec3(node.scale.data());
        if (node.rotation.size() == 4)  // glTF stores x, y, z, w
            r = glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
        checkFinite(&t.x, 3, "nodes[", index, "].translation");
        checkFinite(&s.x, 3, "nodes[", index, "].scale");
        checkFinite(&r.x, 4, "nodes[", index, "].rotation");
        return glm::translate(glm::dmat4(1.0), t) * glm::mat4_cast(glm::normalize(r)) *
               glm::scale(glm::dmat4(1.0), s);
    }

    template <typename... Parts>
    void checkFinite(const double *values, int count, const Parts &...what) const {
        for (int i = 0; i < count; ++i)
            if (!std::isfinite(values[i])) failAt(what..., "[", i, "] is not finite");
    }

    // Reads an accessor into elements of N doubles, with int types
    // normalised as glTF defines them for colours.
    // min_components < N: fewer are allowed, the rest default to 1 (RGB
    // colours are opaque).
    template <int N>
    std::vector<Element<N>> readAccessor(int index, const std::string &what, Use use, int min_components = N) {
        if (index < 0 || index >= int(model_.accessors.size()))
            failAt(what, ": accessor ", index, " is out of range");
        const tinygltf::Accessor &accessor = model_.accessors[size_t(index)];
        if (accessor.sparse.isSparse) failAt(what, ": sparse accessors are not supported");
        const int components = tinygltf::GetNumComponentsInType(uint32_t(accessor.type));
        if (components < min_components || components > N)
            failAt(what, ": has ", components, " components per element, expected ",
                   min_components == N ? std::to_string(N) : std::to_string(min_components) + " or " + std::to_string(N));
        checkComponentType(accessor, what, use);
        const int component_size = tinygltf::GetComponentSizeInBytes(uint32_t(accessor.componentType));
        const unsigned char *base = accessorBytes(accessor, what, size_t(components * component_size));
        const size_t stride = byteStride(accessor, size_t(components * component_size));
        std::vector<Element<N>> out(accessor.count);
        for (size_t i = 0; i < accessor.count; ++i) {
            Element<N> element{};
            for (int k = 0; k < std::min(N, components); ++k)
                element[size_t(k)] = component(base + i * stride, k, accessor, what);
            for (int k = components; k < N; ++k) element[size_t(k)] = 1.0;
            for (int k = 0; k < N; ++k)
                if (!std::isfinite(element[size_t(k)]))
                    failAt(what, "[", i, "][", k, "] is not finite");
            out[i] = element;
        }
        return out;
    }

    void checkComponentType(const tinygltf::Accessor &accessor, const std::string &what, Use use) const {
        const int type = accessor.componentType;
        const bool small_unsigned =
            type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE || type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
        switch (use) {
        case Use::kFloats:
            if (type != TINYGLTF_COMPONENT_TYPE_FLOAT)
                failAt(what, ": component type ", componentTypeName(type),
                       " is not FLOAT (quantized attributes need KHR_mesh_quantization, which lightopt does not read)");
            return;
        case Use::kColours:
            if (small_unsigned && !accessor.normalized)
                failAt(what, ": ", componentTypeName(type),
                       " colours must be normalized (glTF 2.0 requires it); 0-255 is no radiance");
            if (type != TINYGLTF_COMPONENT_TYPE_FLOAT && !small_unsigned)
                failAt(what, ": component type ", componentTypeName(type),
                       " is not a colour type (FLOAT, or normalized UNSIGNED_BYTE or UNSIGNED_SHORT)");
            return;
        case Use::kIndices:
            // A float or signed value would not cast to a vertex index (the
            // fuzzer sent -8.4e21 as a float index).
            if (!small_unsigned && type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
                failAt(what, ": component type ", componentTypeName(type),
                       " is not an index type (UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT)");
            return;
        }
    }

    size_t byteStride(const tinygltf::Accessor &accessor, size_t element_size) const {
        const tinygltf::BufferView &view = model_.bufferViews[size_t(accessor.bufferView)];
        return view.byteStride ? view.byteStride : element_size;
    }

    // The first byte of the accessor's data, after checking that every
    // element lies inside its buffer view and buffer.
    const unsigned char *accessorBytes(const tinygltf::Accessor &accessor, const std::string &what,
                                       size_t element_size) {
        if (accessor.bufferView < 0 || accessor.bufferView >= int(model_.bufferViews.size()))
            failAt(what, ": bufferView ", accessor.bufferView, " is out of range");
        const tinygltf::BufferView &view = model_.bufferViews[size_t(accessor.bufferView)];
        if (view.buffer < 0 || view.buffer >= int(model_.buffers.size()))
            failAt(what, ": buffer ", view.buffer, " is out of range");
        const std::vector<unsigned char> &data = model_.buffers[size_t(view.buffer)].data;
        const size_t stride = view.byteStride ? view.byteStride : element_size;
        if (stride < element_size)
            failAt(what, ": byteStride ", stride, " is smaller than an element (", element_size, ")");
        if (accessor.count == 0) return data.data();
        size_t span = 0, end = 0;
        if (__builtin_mul_overflow(stride, accessor.count - 1, &span) ||
            __builtin_add_overflow(span, element_size, &span) ||
            __builtin_add_overflow(span, accessor.byteOffset, &end) || end > view.byteLength)
            failAt(what, ": ", accessor.count, " elements do not fit in bufferView ",
                   accessor.bufferView, " (", view.byteLength, " bytes)");
        size_t buffer_end = 0;
        if (__builtin_add_overflow(view.byteOffset, view.byteLength, &buffer_end) ||
            buffer_end > data.size())
            failAt(what, ": bufferView ", accessor.bufferView, " runs past the end of buffer ",
                   view.buffer, " (", data.size(), " bytes)");
        return data.data() + view.byteOffset + accessor.byteOffset;
    }

    double component(const unsigned char *element, int k, const tinygltf::Accessor &accessor,
                     const std::string &what) const {
        const bool normalized = accessor.normalized;
        switch (accessor.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float value;
            std::memcpy(&value, element + 4 * k, 4);
            return value;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return normalized ? element[k] / 255.0 : element[k];
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t value;
            std::memcpy(&value, element + 2 * k, 2);
            return normalized ? value / 65535.0 : value;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            uint32_t value;
            std::memcpy(&value, element + 4 * k, 4);
            return value;
        }
        default:  // checkComponentType let no other through
            failAt(what, ": component type ", componentTypeName(accessor.componentType), " is not supported here");
        }
    }

    // Morph targets at weight zero leave the base shape, which is what
    // lightopt reads; any other weight shows a shape lightopt would not see.
    void checkMorphWeights(int mesh_index, const std::vector<double> &mesh_weights,
                           const std::vector<double> &node_weights) const {
        const std::vector<double> &weights = node_weights.empty() ? mesh_weights : node_weights;
        for (size_t i = 0; i < weights.size(); ++i)
            if (weights[i] != 0.0)
                failAt("meshes[", mesh_index, "]: morph target ", i, " has weight ", weights[i],
                       "; lightopt reads the base shape only (morph weights 0)");
    }

    void checkVertexBudget() const {
        size_t total = 0;
        for (const MeshInstance &instance : instances_) {
            if (instance.mesh < 0 || instance.mesh >= int(model_.meshes.size())) continue;  // readMesh says so
            const auto &primitives = model_.meshes[size_t(instance.mesh)].primitives;
            for (size_t p = 0; p < primitives.size(); ++p) {
                const int index = attribute(primitives[p], "POSITION");
                if (index < 0 || index >= int(model_.accessors.size())) continue;  // readPrimitive says so
                const size_t count = model_.accessors[size_t(index)].count;
                if (count > kMaxFileVertices - total)
                    failAt("meshes[", instance.mesh, "].primitives[", p, "].attributes.POSITION: ", count,
                           " more vertices would make ", total + count, ", more than the ", kMaxFileVertices,
                           " one file may have");
                total += count;
            }
        }
    }

    void readMesh(int mesh_index, const glm::dmat4 &world, const std::vector<double> &node_weights) {
        if (mesh_index >= int(model_.meshes.size()))
            failAt("mesh index ", mesh_index, " is out of range (", model_.meshes.size(), " meshes)");
        const tinygltf::Mesh &mesh = model_.meshes[size_t(mesh_index)];
        checkMorphWeights(mesh_index, mesh.weights, node_weights);
        for (size_t p = 0; p < mesh.primitives.size(); ++p) {
            std::ostringstream name;
            name << "meshes[" << mesh_index << "].primitives[" << p << "]";
            const size_t first = out_.triangles.size() / 3;
            readPrimitive(mesh.primitives[p], name.str(), world);
            const int material = mesh.primitives[p].material;
            if (material >= 0 && material < int(model_.materials.size()))
                named_.push_back({model_.materials[size_t(material)].name, first, out_.triangles.size() / 3 - first});
        }
    }

    const char *modeName(int mode) const {
        static const char *const names[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
        return mode >= 0 && mode < 4 ? names[mode] : "unknown";
    }

    int attribute(const tinygltf::Primitive &primitive, const char *name) const {
        const auto it = primitive.attributes.find(name);
        return it == primitive.attributes.end() ? -1 : it->second;
    }

    void readPrimitive(const tinygltf::Primitive &primitive, const std::string &name,
                       const glm::dmat4 &world) {
        const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
            mode != TINYGLTF_MODE_TRIANGLE_FAN)
            failAt(name, ": mode ", mode, " (", modeName(mode),
                   ") is not supported; lightopt needs triangles");
        const int position_index = attribute(primitive, "POSITION");
        if (position_index < 0) failAt(name, " has no POSITION attribute");
        const auto positions = readAccessor<3>(position_index, name + ".attributes.POSITION", Use::kFloats);
        const size_t count = positions.size();
        const auto normals = optionalAttribute<3>(primitive, "NORMAL", name, count, Use::kFloats);
        const auto colors = optionalAttribute<4>(primitive, "COLOR_0", name, count, Use::kColours, 3);
        const auto albedos = optionalAttribute<3>(primitive, "_ALBEDO", name, count, Use::kFloats);
        const glm::dvec3 material_albedo = albedos.empty() ? materialAlbedo(primitive.material) : glm::dvec3(0.0);

        const size_t first = out_.vertexCount();
        out_.sources.push_back({first, name});
        const glm::dmat3 normal_matrix = glm::inverseTranspose(glm::dmat3(world));
        for (size_t i = 0; i < count; ++i) {
            const glm::dvec3 x = world * glm::dvec4(positions[i][0], positions[i][1], positions[i][2], 1.0);
            append(out_.positions, x);
            glm::dvec3 n(0.0);  // zero: the scene derives it from the faces
            if (!normals.empty()) {
                n = normal_matrix * glm::dvec3(normals[i][0], normals[i][1], normals[i][2]);
                const double length = glm::length(n);
                n = length > 0.0 ? n / length : glm::dvec3(0.0);
            }
            append(out_.normals, n);
            if (colors.empty()) {
                append(out_.target, glm::dvec3(0.0));
                out_.weight.push_back(0.0f);
            } else {
                append(out_.target, glm::dvec3(colors[i][0], colors[i][1], colors[i][2]));
                out_.weight.push_back(float(colors[i][3]));
            }
            append(out_.albedo, albedos.empty() ? material_albedo
                                                : glm::dvec3(albedos[i][0], albedos[i][1], albedos[i][2]));
        }
        readTriangles(primitive, name, mode, count, first, glm::determinant(glm::dmat3(world)) < 0.0);
    }

    template <int N>
    std::vector<Element<N>> optionalAttribute(const tinygltf::Primitive &primitive, const char *attr,
                                              const std::string &name, size_t count, Use use,
                                              int min_components = N) {
        const int index = attribute(primitive, attr);
        if (index < 0) return {};
        auto values = readAccessor<N>(index, name + ".attributes." + attr, use, min_components);
        if (values.size() != count)
            failAt(name, ".attributes.", attr, " has ", values.size(), " elements, but POSITION has ", count);
        return values;
    }

    // Before the indices are read: primitives may share one index accessor.
    void checkTriangleBudget(size_t index_count, int mode, const std::string &name) const {
        const size_t triangles = mode == TINYGLTF_MODE_TRIANGLES ? index_count / 3 : index_count;  // an upper bound
        if (triangles > kMaxFileTriangles - out_.triangles.size() / 3)
            failAt(name, ": its triangles would make more than the ", kMaxFileTriangles, " one file may have");
    }

    void readTriangles(const tinygltf::Primitive &primitive, const std::string &name, int mode,
                       size_t count, size_t first, bool mirrored) {
        const bool indexed = primitive.indices >= 0 && primitive.indices < int(model_.accessors.size());
        checkTriangleBudget(indexed ? model_.accessors[size_t(primitive.indices)].count : count, mode, name);
        std::vector<uint32_t> indices;
        if (primitive.indices >= 0) {
            const auto raw = readAccessor<1>(primitive.indices, name + ".indices", Use::kIndices);
            indices.reserve(raw.size());
            for (size_t i = 0; i < raw.size(); ++i) {
                if (raw[i][0] >= double(count))
                    failAt(name, ".indices[", i, "] = ", raw[i][0], " is out of range (", count, " vertices)");
                indices.push_back(uint32_t(raw[i][0]));
            }
        } else {
            for (size_t i = 0; i < count; ++i) indices.push_back(uint32_t(i));
        }
        auto emit = [&](uint32_t a, uint32_t b, uint32_t c) {
            if (mirrored) std::swap(b, c);  // a mirroring transform flips the winding
            out_.triangles.insert(out_.triangles.end(),
                                  {uint32_t(first + a), uint32_t(first + b), uint32_t(first + c)});
        };
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            if (indices.size() % 3 != 0)
                failAt(name, ": ", indices.size(), " indices is not a multiple of 3");
            for (size_t i = 0; i + 2 < indices.size(); i += 3) emit(indices[i], indices[i + 1], indices[i + 2]);
        } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            for (size_t i = 0; i + 2 < indices.size(); ++i)
                if (i % 2 == 0) emit(indices[i], indices[i + 1], indices[i + 2]);
                else emit(indices[i + 1], indices[i], indices[i + 2]);
        } else {
            for (size_t i = 1; i + 1 < indices.size(); ++i) emit(indices[0], indices[i], indices[i + 1]);
        }
    }

    glm::dvec3 materialAlbedo(int index) {
        if (index < 0) return glm::dvec3(1.0);  // glTF's default material is white
        if (index >= int(model_.materials.size()))
            failAt("material index ", index, " is out of range (", model_.materials.size(), " materials)");
        const tinygltf::Material &material = model_.materials[size_t(index)];
        const std::vector<double> &factor = material.pbrMetallicRoughness.baseColorFactor;
        if (factor.size() < 3) failAt("materials[", index, "].baseColorFactor has fewer than 3 numbers");
        glm::dvec3 albedo(factor[0], factor[1], factor[2]);
        for (int k = 0; k < 3; ++k)
            if (!std::isfinite(albedo[k]) || albedo[k] < 0.0 || albedo[k] > 1.0)
                failAt("materials[", index, "].pbrMetallicRoughness.baseColorFactor[", k, "] = ",
                       albedo[k], " is outside [0, 1]");
        if (material.pbrMetallicRoughness.baseColorTexture.index >= 0 && warned_textures_.insert(index).second)
            out_.warnings.push_back(path_ + ": materials[" + std::to_string(index) + "] ('" + material.name +
                                    "') has a base colour texture; lightopt uses its baseColorFactor alone");
        return albedo;
    }

    // The rotation of a node's world transform (its scale taken out), for a
    // light's orientation; a mirroring transform has none.
    glm::dquat orientationOf(const glm::dmat4 &world, int node_index) {
        glm::dmat3 axes(world);
        for (int k = 0; k < 3; ++k) {
            const double length = glm::length(axes[k]);
            if (!(length > 0.0) || !std::isfinite(length))
                failAt("nodes[", node_index, "]: the light's world transform has a zero or non-finite scale");
            axes[k] /= length;
        }
        if (glm::determinant(axes) < 0.0)
            failAt("nodes[", node_index, "]: the light's world transform mirrors (a negative scale); a lamp has no mirror image");
        return glm::normalize(glm::quat_cast(axes));
    }

    // An area light (lightopt's own: glTF has none), in the node's extras:
    // {"lightopt_light": {"type": "area", "shape": "rectangle" | "disk",
    // "size": [x, y] (m), "power": W, "color": [r, g, b]}}; README.
    bool readAreaLight(const tinygltf::Node &node, int node_index, const glm::dmat4 &world) {
        if (!node.extras.IsObject() || !node.extras.Has("lightopt_light")) return false;
        const tinygltf::Value &in = node.extras.Get("lightopt_light");
        const std::string where = "nodes[" + std::to_string(node_index) + "].extras.lightopt_light";
        auto number = [&](const tinygltf::Value &value, const std::string &what) {
            if (!value.IsNumber()) failAt(where, ".", what, " is not a number");
            return value.GetNumberAsDouble();
        };
        if (!in.IsObject() || !in.Get("type").IsString() || in.Get("type").Get<std::string>() != "area")
            failAt(where, " is not an area light ({\"type\": \"area\", ...})");
        Light light = defaultLight(LightType::Area);
        const std::string shape = in.Get("shape").IsString() ? in.Get("shape").Get<std::string>() : "";
        if (shape != "rectangle" && shape != "disk") failAt(where, ".shape is neither \"rectangle\" nor \"disk\"");
        light.area.shape = shape == "disk" ? AreaShape::Disk : AreaShape::Rectangle;
        const tinygltf::Value &size = in.Get("size");
        if (!size.IsArray() || size.ArrayLen() != 2) failAt(where, ".size is not [x, y]");
        for (int k = 0; k < 2; ++k) light.area.size[k] = number(size.Get(k), "size[" + std::to_string(k) + "]");
        light.power = number(in.Get("power"), "power");
        const tinygltf::Value &color = in.Get("color");
        if (color.IsArray() && color.ArrayLen() == 3)
            for (int k = 0; k < 3; ++k) light.color[k] = number(color.Get(k), "color[" + std::to_string(k) + "]");
        light.position = glm::dvec3(world[3]);
        checkFinite(&light.position.x, 3, "nodes[", node_index, "]: the light's position (its world transform)");
        light.orientation = orientationOf(world, node_index);
        out_.lights.push_back(light);
        return true;
    }

    // KHR's cones as Blender's glTF importer reads them: spot_size = 2 outer,
    // spot_blend = 1 - inner / outer.
    Spot spotOf(const tinygltf::SpotLight &cone, int index) {
        const double inner = cone.innerConeAngle, outer = cone.outerConeAngle;
        if (!(outer > 0.0 && outer <= M_PI / 2.0) || !(inner >= 0.0 && inner < outer))
            failAt("lights[", index, "].spot: innerConeAngle = ", inner, ", outerConeAngle = ", outer,
                   " are not 0 <= inner < outer <= pi/2");
        return {2.0 * outer, 1.0 - inner / outer};
    }

    void readLight(const tinygltf::Node &node, int node_index, const glm::dmat4 &world) {
        if (readAreaLight(node, node_index, world)) return;
        const auto extension = node.extensions.find("KHR_lights_punctual");
        if (extension == node.extensions.end()) return;
        const tinygltf::Value &light_ref = extension->second.Get("light");
        if (!light_ref.IsInt()) failAt("nodes[", node_index, "].extensions.KHR_lights_punctual has no light index");
        const int index = light_ref.GetNumberAsInt();
        if (index < 0 || index >= int(model_.lights.size()))
            failAt("nodes[", node_index, "] refers to light ", index, ", out of range (", model_.lights.size(), " lights)");
        const tinygltf::Light &source = model_.lights[size_t(index)];
        if (source.type != "point" && source.type != "spot")
            failAt("lights[", index, "] ('", source.name, "') is a ", source.type,
                   " light; lightopt models point and spot lights (and area lights in extras)");
        if (!std::isfinite(source.intensity) || source.intensity < 0.0)
            failAt("lights[", index, "].intensity = ", source.intensity, " is not a finite, non-negative number");
        const double max_candela = kMaxLightPower * kLumensPerWatt / (4.0 * M_PI);
        if (source.intensity > max_candela)
            failAt("lights[", index, "].intensity = ", source.intensity, " cd is above the ", max_candela,
                   " cd (", kMaxLightPower, " W) lightopt evaluates");
        // A range cuts the light off in viewers that honour it; lightopt's
        // light reaches everywhere, so it would optimise another scene.
        if (source.range > 0.0)
            failAt("lights[", index, "].range = ", source.range,
                   " m: lightopt's point lights have no range (inverse square everywhere); remove it");
        Light light = defaultLight(source.type == "spot" ? LightType::Spot : LightType::Point);
        if (light.type == LightType::Spot) light.spot = spotOf(source.spot, index);
        light.position = glm::dvec3(world[3]);
        checkFinite(&light.position.x, 3, "nodes[", node_index, "]: the light's position (its world transform)");
        light.orientation = orientationOf(world, node_index);
        light.power = source.intensity * 4.0 * M_PI / kLumensPerWatt;
        if (source.color.size() >= 3) light.color = glm::dvec3(source.color[0], source.color[1], source.color[2]);
        for (int k = 0; k < 3; ++k)
            if (!(light.color[k] >= 0.0 && light.color[k] <= 1.0))
                failAt("lights[", index, "].color[", k, "] = ", light.color[k], " is outside [0, 1]");
        light.ies = iesProfileOf(node, node_index);
        out_.lights.push_back(light);
    }

    // A point or spot light's IES profile, lightopt's own (glTF has none):
    // the node's extras {"lightopt_ies": "<LM-63 text>"}; README. The same
    // text on several nodes is one profile.
    uint32_t iesProfileOf(const tinygltf::Node &node, int node_index) {
        if (!node.extras.IsObject() || !node.extras.Has("lightopt_ies")) return 0;
        const tinygltf::Value &text = node.extras.Get("lightopt_ies");
        const std::string where = "nodes[" + std::to_string(node_index) + "].extras.lightopt_ies";
        if (!text.IsString()) failAt(where, " is not a string (the IES file's text)");
        auto &profiles = out_.ies_profiles;
        for (size_t i = 0; i < profiles.size(); ++i)
            if (profiles[i]->text() == text.Get<std::string>()) return uint32_t(i + 1);
        try {
            profiles.push_back(std::make_shared<const IesProfile>(text.Get<std::string>()));
        } catch (const Error &error) {
            failAt(where, ": ", error.what());
        }
        return uint32_t(profiles.size());
    }

    static void append(std::vector<float> &array, const glm::dvec3 &v) {
        array.insert(array.end(), {float(v.x), float(v.y), float(v.z)});
    }

    std::string path_;
    const tinygltf::Model &model_;
    SceneFile &out_;
    std::set<int> warned_textures_;
    std::vector<bool> visited_;  // per node
    std::vector<MeshInstance> instances_;
    std::vector<NamedTriangles> named_;
};

// Images are never needed: albedo comes from baseColorFactor.
bool skipImage(tinygltf::Image *, const int, std::string *, std::string *, int, int,
               const unsigned char *, int, void *) {
    return true;
}

bool noFile(const std::string &, void *) { return false; }

bool refuseRead(std::vector<unsigned char> *, std::string *error, const std::string &path, void *) {
    if (error) *error += "external file '" + path + "' is not read from bytes in memory";
    return false;
}

// Parses data (.glb by its magic "glTF", else JSON text) and reads the model;
// name is what error messages call the input. External buffers come from
// files, or from nowhere when it is null.
SceneFile readGltfFrom(const uint8_t *data, size_t size, const std::string &name, ConfinedFolder *files) {
    if (size > kMaxInputFileBytes) fail(LO_ERROR_IO, name, ": ", size, " bytes is more than glTF allows");
    const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    const std::string_view json =
        binary ? glbJsonChunk(data, size) : std::string_view(reinterpret_cast<const char *>(data), size);
    checkJsonNesting(json.data(), json.size(), name);
    auto document = std::make_shared<GltfDocument>();
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(skipImage, nullptr);
    loader.SetFsCallbacks(files ? files->callbacks()
                                : tinygltf::FsCallbacks{&noFile, &tinygltf::ExpandFilePath, &refuseRead,
                                                        &tinygltf::WriteWholeFile, nullptr});
    const std::string folder = files ? files->folder() : "";
    std::string error, warning;
    const bool loaded =
        binary ? loader.LoadBinaryFromMemory(&document->model, &error, &warning, data, unsigned(size), folder)
               : loader.LoadASCIIFromString(&document->model, &error, &warning,
                                            reinterpret_cast<const char *>(data), unsigned(size), folder);
    if (!loaded) {
        std::string first_line = error.substr(0, error.find('\n'));
        if (first_line.empty()) first_line = "not a readable glTF file";
        fail(LO_ERROR_IO, name, ": ", first_line);
    }
    SceneFile scene;
    GltfReader(name, document->model, scene).read();
    scene.document = std::move(document);
    return scene;
}

}  // namespace

SceneFile readGltf(const std::string &path) {
    std::vector<uint8_t> bytes;
    const std::string refusal = readInputFile(path, kMaxInputFileBytes, bytes);
    if (!refusal.empty()) fail(LO_ERROR_IO, path, ": ", refusal);
    ConfinedFolder folder(std::filesystem::path(path).parent_path().string());
    return readGltfFrom(bytes.data(), bytes.size(), path, &folder);
}

SceneFile readGltfBytes(const uint8_t *data, size_t size, const std::string &name) {
    if (!data && size > 0) fail(LO_ERROR_INVALID_ARGUMENT, name, ": the bytes are NULL");
    static const uint8_t kEmpty = 0;
    // Bytes stand alone: a buffer that names an external file is an error,
    // not a read of whatever file the name finds.
    return readGltfFrom(data ? data : &kEmpty, size, name, nullptr);
}

}  // namespace lightopt
