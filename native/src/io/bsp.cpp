// Reading Quake 3 BSP maps (IBSP version 46) into flat arrays. Every offset,
// length and index in the file is checked before it is used: the reader is
// fuzzed, and a malformed file must end in an Error that names the lump, the
// face or the index, never in a crash, a hang or an unbounded allocation.
//
// The file (little-endian): "IBSP", version 46, then 17 lumps as (offset,
// length) pairs. The records read here:
//   textures   72 B: name[64], surface flags, content flags
//   models     40 B: mins[3], maxs[3], first face, face count, brushes[2]
//   vertices   44 B: position[3], uv[2], lightmap uv[2], normal[3], rgba[4] bytes
//   meshverts   4 B: a vertex offset from the face's first vertex
//   faces     104 B: texture, effect, type, first vertex, vertex count, first
//                    meshvert, meshvert count, 5 lightmap ints, 12 lightmap
//                    and normal floats, patch width, patch height
//
// Choices, and why:
//  - World model only (models[0]). The other models are movers (doors,
//    platforms, trains) whose place depends on game state and, where they
//    have an origin brush, on their entity's origin.
//  - Faces dropped: billboards (type 4: flares and sprites are points, not
//    surfaces); textures with SURF_NODRAW (the game's renderer skips them:
//    clip patches that exist for collision only); SURF_SKY (the sky box is a
//    background picture at the map's edge, not a lit surface); and fog
//    volumes (CONTENTS_FOG without a liquid: the boundary of a medium, not a
//    surface light falls on, and as triangles it would block the solver's
//    shadow rays in mid-room). Lava and other fogged liquids stay.
//    Other translucent surfaces (glass, water, beams) stay: they are seen and
//    carry baked light, though the solver treats them as opaque.
//    Faces that reach outside the world model's bounds (which enclose the
//    map's brushes, and so every place a player can be) are dropped too:
//    they are background scenery seen from afar. Of the 50 maps in
//    openarena-081-maps only oa_dm3 has such faces (114, up to 375 m out, all
//    wholly outside but two ground planes); kept, they would stretch its
//    scene's bounding-box diagonal from 106 m to 740 m.
//  - Target: the vertex colour is what the game displays, so its bytes are
//    decoded as sRGB to linear RGB. Scale 1: the map's light has no absolute
//    unit (q3map2 clamps to bytes with an overbright shift), and the best
//    powers scale with the target, so any factor changes the watts only.
//    Alpha (a blend factor for terrain shaders) is ignored; weight 1.
//  - Albedo kBspAlbedo (mid grey) everywhere: textures are not sampled, and
//    direct radiance is linear in albedo, so a constant albedo only scales
//    the powers found (by 1/albedo), never where the lights go.
//  - Winding: counter-clockwise seen from the side the vertex normals point
//    to (Quake stores front faces clockwise); the BSP's normals are kept.
//  - No lights: compilers strip light entities from most maps (46 of the 50
//    in openarena-081-maps have none), and q3map2's light values (with their
//    own falloff rules) have no definition in watts.
#include "io/bsp.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "error.h"
#include "io/input_file.h"
#include "scene.h"

namespace lightopt {

namespace {

static_assert(std::endian::native == std::endian::little,
              "the BSP reader takes the file's little-endian numbers as they are");

// The lump table, in the header's order.
enum LumpIndex : int {
    kTexturesLump = 1,
    kModelsLump = 7,
    kVerticesLump = 10,
    kMeshVertsLump = 11,
    kFacesLump = 13,
    kLumpCount = 17
};
constexpr const char *kLumpNames[kLumpCount] = {
    "entities", "textures", "planes",   "nodes",     "leafs",   "leaffaces",
    "leafbrushes", "models", "brushes", "brushsides", "vertices", "meshverts",
    "effects",  "faces",    "lightmaps", "lightvols", "visdata"};
constexpr size_t kRecordSize[kLumpCount] = {1, 72, 16, 36, 48, 4, 4, 40, 12, 8, 44, 4, 72, 104,
                                            128 * 128 * 3, 8, 1};

constexpr int32_t kVersion = 46;
constexpr size_t kHeaderSize = 8 + 8 * kLumpCount;
// Lumps are addressed by 32-bit offsets and lengths: no valid file is longer.
constexpr uint64_t kMaxFileSize = uint64_t(2) * INT32_MAX;

enum FaceType : int32_t { kPolygon = 1, kPatch = 2, kMesh = 3, kBillboard = 4 };

// Flags of Quake 3's surfaceflags.h.
constexpr int32_t kSurfSky = 0x4;
constexpr int32_t kSurfNoDraw = 0x80;
constexpr int32_t kContentsLiquid = 0x8 | 0x10 | 0x20;  // lava, slime, water
constexpr int32_t kContentsFog = 0x40;

// Slack around the world model's bounds for rounding: one unit (an inch).
constexpr double kWorldBoundsMargin = 1.0;

// The game's renderer rejects patches wider or taller than this
// (MAX_PATCH_SIZE); sides are odd, so 31 is the largest.
constexpr int32_t kMaxPatchSide = 32;

int32_t int32At(const uint8_t *p) {
    int32_t value;
    std::memcpy(&value, p, sizeof value);
    return value;
}

float floatAt(const uint8_t *p) {
    float value;
    std::memcpy(&value, p, sizeof value);
    return value;
}

struct Texture {
    int32_t flags, contents;
};

struct Vertex {
    glm::vec3 position, normal;
    std::array<uint8_t, 4> color;
};

struct Face {
    int32_t texture, type, first_vertex, vertex_count, first_meshvert, meshvert_count;
    int32_t patch_width, patch_height;
};

// What a vertex carries while patches are evaluated: Quake units, the
// normal, and the colour in byte units (the renderer interpolates those).
struct Attributes {
    glm::dvec3 position, normal;
    glm::dvec4 color;

    explicit Attributes(const Vertex &v)
        : position(v.position), normal(v.normal),
          color(v.color[0], v.color[1], v.color[2], v.color[3]) {}
    Attributes(const glm::dvec3 &p, const glm::dvec3 &n, const glm::dvec4 &c)
        : position(p), normal(n), color(c) {}
    friend Attributes operator*(double w, const Attributes &a) {
        return {w * a.position, w * a.normal, w * a.color};
    }
    friend Attributes operator+(const Attributes &a, const Attributes &b) {
        return {a.position + b.position, a.normal + b.normal, a.color + b.color};
    }
};

// The quadratic Bezier curve at t. The end terms are summed first and the
// weights are products that read the same from either end, so evaluating
// (p2, p1, p0) at 1 - t gives the bit-identical point whenever 1 - t is
// exact (t = k / kBspPatchSegments): two patches sharing an edge in opposite
// directions then share its points exactly, and the map has no cracks.
Attributes bezier(const Attributes &p0, const Attributes &p1, const Attributes &p2, double t) {
    const double s = 1.0 - t;
    return ((s * s) * p0 + (t * t) * p2) + (2.0 * s * t) * p1;
}

double srgbToLinear(double encoded) {
    return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

void append(std::vector<float> &array, const glm::dvec3 &v) {
    array.insert(array.end(), {float(v.x), float(v.y), float(v.z)});
}

// Grid points along a side of a patch with this many control points: the
// side's (n - 1) / 2 sub-patches, kBspPatchSegments each, and the end point.
int patchGridSide(int32_t control_points) {
    return (control_points - 1) / 2 * kBspPatchSegments + 1;
}

class BspReader {
public:
    BspReader(const uint8_t *data, size_t size, const std::string &name)
        : data_(data), size_(size), name_(name) {}

    SceneFile read() {
        readHeader();
        readTextures();
        readVertices();
        readMeshVerts();
        readFaces();
        const std::vector<size_t> drawn = drawnWorldFaces();
        reserveOutput(drawn);
        for (const size_t f : drawn) {
            if (faces_[f].type == kPatch) emitPatch(faces_[f]);
            else emitTriangleList(faces_[f]);
        }
        return std::move(out_);
    }

private:
    struct LumpBytes {
        const uint8_t *data = nullptr;
        size_t size = 0;
    };

    template <typename... Parts>
    [[noreturn]] void failAt(const Parts &...parts) const {
        fail(LO_ERROR_IO, name_, ": ", parts...);
    }

    std::string lumpName(int index) const {
        return "lump " + std::to_string(index) + " (" + kLumpNames[index] + ")";
    }

    // ---- header and lump table ----------------------------------------------

    void readHeader() {
        if (size_ < kHeaderSize)
            failAt("the file is ", size_, " bytes, shorter than the ", kHeaderSize,
                   "-byte BSP header");
        if (std::memcmp(data_, "IBSP", 4) != 0)
            failAt("not a Quake 3 BSP map: the magic is '", printable(data_, 4),
                   "', expected 'IBSP'");
        const int32_t version = int32At(data_ + 4);
        if (version != kVersion)
            failAt("BSP version ", version, " is not supported (expected ", kVersion,
                   ", Quake 3)");
        for (int i = 0; i < kLumpCount; ++i) readLumpEntry(i);
    }

    void readLumpEntry(int index) {
        const int32_t offset = int32At(data_ + 8 + 8 * index);
        const int32_t length = int32At(data_ + 12 + 8 * index);
        if (offset < 0) failAt(lumpName(index), " has a negative offset ", offset);
        if (length < 0) failAt(lumpName(index), " has a negative length ", length);
        if (uint64_t(offset) + uint64_t(length) > size_)
            failAt(lumpName(index), " at offset ", offset, " with ", length,
                   " bytes runs past the end of the file (", size_, " bytes)");
        lumps_[index] = {data_ + offset, size_t(length)};
    }

    static std::string printable(const uint8_t *bytes, size_t count) {
        std::string text;
        for (size_t i = 0; i < count; ++i)
            text += bytes[i] >= 0x20 && bytes[i] < 0x7f ? char(bytes[i]) : '?';
        return text;
    }

    // The lump's records, after checking that they fill it exactly.
    size_t recordCount(int index) const {
        if (lumps_[index].size % kRecordSize[index] != 0)
            failAt(lumpName(index), " is ", lumps_[index].size, " bytes, not a multiple of its ",
                   kRecordSize[index], "-byte records");
        return lumps_[index].size / kRecordSize[index];
    }

    const uint8_t *record(int index, size_t i) const {
        return lumps_[index].data + i * kRecordSize[index];
    }

    // ---- one function per lump ------------------------------------------------

    void readTextures() {
        textures_.resize(recordCount(kTexturesLump));
        for (size_t i = 0; i < textures_.size(); ++i) {
            const uint8_t *r = record(kTexturesLump, i);
            textures_[i] = {int32At(r + 64), int32At(r + 68)};
        }
    }

    void readVertices() {
        vertices_.resize(recordCount(kVerticesLump));
        for (size_t i = 0; i < vertices_.size(); ++i) {
            const uint8_t *r = record(kVerticesLump, i);
            Vertex &v = vertices_[i];
            v.position = readVec3(r, i, "position");
            v.normal = readVec3(r + 28, i, "normal");
            std::memcpy(v.color.data(), r + 40, 4);
        }
    }

    glm::vec3 readVec3(const uint8_t *p, size_t vertex, const char *what) const {
        static const char *const kXyz[3] = {"x", "y", "z"};
        glm::vec3 v;
        for (int k = 0; k < 3; ++k) {
            v[k] = floatAt(p + 4 * k);
            if (!std::isfinite(v[k]))
                failAt("vertices[", vertex, "].", what, ".", kXyz[k], " is ",
                       std::isnan(v[k]) ? "NaN" : "infinite");
        }
        return v;
    }

    void readMeshVerts() {
        meshverts_.resize(recordCount(kMeshVertsLump));
        for (size_t i = 0; i < meshverts_.size(); ++i)
            meshverts_[i] = int32At(record(kMeshVertsLump, i));
    }

    void readFaces() {
        faces_.resize(recordCount(kFacesLump));
        for (size_t i = 0; i < faces_.size(); ++i) {
            const uint8_t *r = record(kFacesLump, i);
            faces_[i] = {int32At(r),      int32At(r + 8),  int32At(r + 12), int32At(r + 16),
                         int32At(r + 20), int32At(r + 24), int32At(r + 96), int32At(r + 100)};
            checkFace(i);
        }
    }

    // The world model's faces that become triangles (see "Faces dropped").
    std::vector<size_t> drawnWorldFaces() const {
        const size_t model_count = recordCount(kModelsLump);
        if (model_count == 0) failAt(lumpName(kModelsLump), " is empty: the map has no world model");
        const uint8_t *world = record(kModelsLump, 0);
        const int32_t first = int32At(world + 24), count = int32At(world + 28);
        if (first < 0 || count < 0 || uint64_t(first) + uint64_t(count) > faces_.size())
            failAt("models[0] (the world): faces ", first, " + ", count,
                   " run past the faces lump (", faces_.size(), " faces)");
        const Bounds bounds = worldBounds(world);
        std::vector<size_t> drawn;
        for (size_t f = size_t(first); f < size_t(first) + size_t(count); ++f)
            if (isDrawn(faces_[f]) && isInside(faces_[f], bounds)) drawn.push_back(f);
        return drawn;
    }

    Bounds worldBounds(const uint8_t *world) const {
        Bounds bounds;
        for (int k = 0; k < 3; ++k) {
            bounds.min[k] = floatAt(world + 4 * k);
            bounds.max[k] = floatAt(world + 12 + 4 * k);
            if (!std::isfinite(bounds.min[k]) || !std::isfinite(bounds.max[k]))
                failAt("models[0] (the world) has non-finite bounds");
        }
        return bounds;
    }

    // Whether the face's vertices (for a patch its control points, whose
    // hull holds the surface) lie inside the world's bounds.
    bool isInside(const Face &face, const Bounds &world) const {
        for (int32_t v = 0; v < face.vertex_count; ++v) {
            const glm::dvec3 p(vertices_[size_t(face.first_vertex + v)].position);
            if (!world.contains(p, kWorldBoundsMargin)) return false;
        }
        return true;
    }

    bool isDrawn(const Face &face) const {
        if (face.type == kBillboard) return false;
        const Texture &texture = textures_[size_t(face.texture)];
        if (texture.flags & (kSurfNoDraw | kSurfSky)) return false;
        const bool fog_volume = (texture.contents & kContentsFog) && !(texture.contents & kContentsLiquid);
        return !fog_volume;
    }

    // ---- face checks: every index a face holds, before anything uses it ------

    void checkFace(size_t index) const {
        const Face &face = faces_[index];
        if (face.texture < 0 || size_t(face.texture) >= textures_.size())
            failAt("faces[", index, "].texture = ", face.texture, " is out of range (",
                   textures_.size(), " textures)");
        switch (face.type) {
        case kPolygon:
        case kMesh:
            checkVertexRange(face, index);
            checkMeshVerts(face, index);
            return;
        case kPatch:
            checkPatchSize(face, index);
            checkVertexRange(face, index);
            return;
        case kBillboard:
            return;  // dropped: nothing of it is read
        default:
            failAt("faces[", index, "].type = ", face.type,
                   " is unknown (1 polygon, 2 patch, 3 mesh, 4 billboard)");
        }
    }

    void checkVertexRange(const Face &face, size_t index) const {
        if (face.first_vertex < 0 || face.vertex_count < 0 ||
            uint64_t(face.first_vertex) + uint64_t(face.vertex_count) > vertices_.size())
            failAt("faces[", index, "]: vertices ", face.first_vertex, " + ", face.vertex_count,
                   " run past the vertices lump (", vertices_.size(), " vertices)");
    }

    void checkMeshVerts(const Face &face, size_t index) const {
        if (face.first_meshvert < 0 || face.meshvert_count < 0 ||
            uint64_t(face.first_meshvert) + uint64_t(face.meshvert_count) > meshverts_.size())
            failAt("faces[", index, "]: meshverts ", face.first_meshvert, " + ",
                   face.meshvert_count, " run past the meshverts lump (", meshverts_.size(),
                   " meshverts)");
        if (face.meshvert_count % 3 != 0)
            failAt("faces[", index, "].meshvert count ", face.meshvert_count,
                   " is not a multiple of 3");
        for (int32_t m = 0; m < face.meshvert_count; ++m) {
            const int32_t v = meshverts_[size_t(face.first_meshvert + m)];
            if (v < 0 || v >= face.vertex_count)
                failAt("faces[", index, "].meshverts[", m, "] = ", v, " is out of range (the face has ",
                       face.vertex_count, " vertices)");
        }
    }

    void checkPatchSize(const Face &face, size_t index) const {
        for (const int32_t side : {face.patch_width, face.patch_height})
            if (side < 3 || side > kMaxPatchSide || side % 2 == 0)
                failAt("faces[", index, "]: patch size ", face.patch_width, " x ", face.patch_height,
                       " is not odd sides from 3 to ", kMaxPatchSide - 1);
        if (int64_t(face.patch_width) * face.patch_height != face.vertex_count)
            failAt("faces[", index, "]: a ", face.patch_width, " x ", face.patch_height,
                   " patch needs ", face.patch_width * face.patch_height, " control points, the face has ",
                   face.vertex_count);
    }

    // ---- output ---------------------------------------------------------------

    // Counts first, so that a file asking for too much fails before anything
    // is allocated.
    void reserveOutput(const std::vector<size_t> &drawn) {
        size_t vertex_count = 0, triangle_count = 0;
        for (const size_t f : drawn) {
            const Face &face = faces_[f];
            if (face.type == kPatch) {
                const size_t columns = size_t(patchGridSide(face.patch_width));
                const size_t rows = size_t(patchGridSide(face.patch_height));
                vertex_count += columns * rows;
                triangle_count += 2 * (columns - 1) * (rows - 1);
            } else {
                vertex_count += size_t(face.vertex_count);
                triangle_count += size_t(face.meshvert_count) / 3;
            }
            if (vertex_count > kBspMaxVertices || triangle_count > kBspMaxTriangles)
                failAt("the world would have more than ", kBspMaxVertices, " vertices or ",
                       kBspMaxTriangles, " triangles (at faces[", f, "])");
        }
        if (triangle_count == 0) failAt("the world model has no drawn triangles");
        for (std::vector<float> *array : {&out_.positions, &out_.normals, &out_.albedo, &out_.target})
            array->reserve(3 * vertex_count);
        out_.weight.reserve(vertex_count);
        out_.triangles.reserve(3 * triangle_count);
    }

    uint32_t outputVertexCount() const { return uint32_t(out_.weight.size()); }

    void appendVertex(const Attributes &a) {
        append(out_.positions, a.position * kBspMetresPerUnit);
        const double length = glm::length(a.normal);
        append(out_.normals, length > 0.0 ? a.normal / length : glm::dvec3(0.0));
        append(out_.albedo, glm::dvec3(kBspAlbedo));
        const glm::dvec3 encoded = glm::dvec3(a.color) / 255.0;
        append(out_.target, {srgbToLinear(encoded.x), srgbToLinear(encoded.y), srgbToLinear(encoded.z)});
        out_.weight.push_back(1.0f);
    }

    // Counter-clockwise seen from the side the vertex normals point to. Where
    // they cannot tell (zero normals, a zero-area triangle), Quake's order is
    // taken as clockwise-front and reversed.
    void emitTriangle(uint32_t a, uint32_t b, uint32_t c) {
        const auto at = [](const std::vector<float> &array, uint32_t v) {
            return glm::dvec3(array[3 * v], array[3 * v + 1], array[3 * v + 2]);
        };
        const glm::dvec3 pa = at(out_.positions, a);
        const glm::dvec3 face_normal = glm::cross(at(out_.positions, b) - pa, at(out_.positions, c) - pa);
        const glm::dvec3 vertex_normals = at(out_.normals, a) + at(out_.normals, b) + at(out_.normals, c);
        if (!(glm::dot(face_normal, vertex_normals) > 0.0)) std::swap(b, c);
        out_.triangles.insert(out_.triangles.end(), {a, b, c});
    }

    // Polygons and meshes: the face's vertices, triangles from its meshverts.
    void emitTriangleList(const Face &face) {
        const uint32_t first = outputVertexCount();
        for (int32_t v = 0; v < face.vertex_count; ++v)
            appendVertex(Attributes(vertices_[size_t(face.first_vertex + v)]));
        const int32_t *meshverts = meshverts_.data() + face.first_meshvert;
        for (int32_t m = 0; m < face.meshvert_count; m += 3)
            emitTriangle(first + uint32_t(meshverts[m]), first + uint32_t(meshverts[m + 1]),
                         first + uint32_t(meshverts[m + 2]));
    }

    // A patch of w x h control points is (w-1)/2 x (h-1)/2 biquadratic 3x3
    // sub-patches sharing their border rows; it becomes one grid of points,
    // kBspPatchSegments quads per sub-patch side.
    void emitPatch(const Face &face) {
        const int columns = patchGridSide(face.patch_width), rows = patchGridSide(face.patch_height);
        const uint32_t first = outputVertexCount();
        for (int row = 0; row < rows; ++row)
            for (int column = 0; column < columns; ++column) appendVertex(patchPoint(face, column, row));
        for (int row = 0; row + 1 < rows; ++row)
            for (int column = 0; column + 1 < columns; ++column) {
                const uint32_t corner = first + uint32_t(row * columns + column);
                const uint32_t right = corner + 1, up = corner + uint32_t(columns), diagonal = up + 1;
                emitTriangle(corner, right, diagonal);
                emitTriangle(corner, diagonal, up);
            }
    }

    // Grid point (column, row) of a patch: on the sub-patch that holds it (the
    // last one holds the far edge), rows of control points first, then across.
    Attributes patchPoint(const Face &face, int column, int row) const {
        // Pairs, not structured bindings: clang 14 (the fuzz and sanitizer
        // build) cannot capture bindings in a lambda.
        const std::pair<int, double> u = subPatch(column, (face.patch_width - 1) / 2);
        const std::pair<int, double> v = subPatch(row, (face.patch_height - 1) / 2);
        auto control = [&](int i, int j) {
            const int index = face.first_vertex + (2 * v.first + j) * face.patch_width + 2 * u.first + i;
            return Attributes(vertices_[size_t(index)]);
        };
        auto alongRow = [&](int j) { return bezier(control(0, j), control(1, j), control(2, j), u.second); };
        return bezier(alongRow(0), alongRow(1), alongRow(2), v.second);
    }

    // Which of `count` sub-patches grid index `g` lies on, and where on it.
    static std::pair<int, double> subPatch(int g, int count) {
        const int sub = std::min(g / kBspPatchSegments, count - 1);
        return {sub, double(g - sub * kBspPatchSegments) / kBspPatchSegments};
    }

    const uint8_t *data_;
    size_t size_;
    std::string name_;
    std::array<LumpBytes, kLumpCount> lumps_{};
    std::vector<Texture> textures_;
    std::vector<Vertex> vertices_;
    std::vector<int32_t> meshverts_;
    std::vector<Face> faces_;
    SceneFile out_;
};

}  // namespace

SceneFile readBspBytes(const uint8_t *data, size_t size, const std::string &name) {
    return BspReader(data, size, name).read();
}

SceneFile readBsp(const std::string &path) {
    std::vector<uint8_t> bytes;
    const std::string refusal = readInputFile(path, kMaxFileSize, bytes);
    if (!refusal.empty()) fail(LO_ERROR_IO, path, ": ", refusal);
    return readBspBytes(bytes.data(), bytes.size(), path);
}

}  // namespace lightopt
