#include "radiance/transport.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include "error.h"

namespace lightopt {

namespace {

constexpr double kPi = 3.14159265358979323846;
// The directions' sequence is part of the model: a fixed seed, not a setting.
constexpr uint64_t kSequenceSeed = 0x6c696768746f7074ull;  // "lightopt"

uint64_t splitmix64(uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

double unitInterval(uint64_t bits) { return double(bits >> 11) * 0x1.0p-53; }

double fraction(double x) { return x - std::floor(x); }

// Shirley and Chiu's concentric map of the unit square onto the unit disk
// (as pbrt-v4's SampleUniformDiskConcentric): it keeps strata compact.
glm::dvec2 concentricDisk(double a, double b) {
    const double x = 2.0 * a - 1.0, y = 2.0 * b - 1.0;
    if (x == 0.0 && y == 0.0) return {0.0, 0.0};
    if (std::abs(x) > std::abs(y)) {
        const double phi = kPi / 4.0 * (y / x);
        return {x * std::cos(phi), x * std::sin(phi)};
    }
    const double phi = kPi / 2.0 - kPi / 4.0 * (x / y);
    return {y * std::cos(phi), y * std::sin(phi)};
}

// Duff et al.'s branchless orthonormal basis around a unit vector.
void duffFrame(const glm::dvec3 &n, glm::dvec3 &s, glm::dvec3 &t) {
    const double sign = std::copysign(1.0, n.z);
    const double a = -1.0 / (sign + n.z);
    const double b = n.x * n.y * a;
    s = {1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x};
    t = {b, sign + n.y * n.y * a, -n.y};
}

// For every vertex, the vertex after it in the first triangle that holds it
// (or itself when none does): the mesh's own direction at the vertex.
std::vector<uint32_t> firstEdges(const Geometry &scene) {
    std::vector<uint32_t> next(scene.vertexCount());
    std::vector<bool> seen(scene.vertexCount(), false);
    for (uint32_t v = 0; v < next.size(); ++v) next[v] = v;
    for (const glm::uvec3 &tri : scene.triangles())
        for (int k = 0; k < 3; ++k)
            if (!seen[tri[k]]) {
                seen[tri[k]] = true;
                next[tri[k]] = tri[(k + 1) % 3];
            }
    return next;
}

// Sample i of N over the cosine-weighted hemisphere around n: a Fibonacci
// lattice point, shifted (Cranley-Patterson) by the vertex's own offset.
glm::dvec3 cosineDirection(int i, int count, const glm::dvec2 &shift, const glm::dvec3 &n,
                           const glm::dvec3 &s, const glm::dvec3 &t) {
    constexpr double kGoldenFraction = 0.61803398874989484820;
    const double a = fraction((i + 0.5) / count + shift.x);
    const double b = fraction(i * kGoldenFraction + shift.y);
    const glm::dvec2 disk = concentricDisk(a, b);
    const double z = std::sqrt(std::max(0.0, 1.0 - glm::dot(disk, disk)));
    return disk.x * s + disk.y * t + z * n;
}

struct Entry {
    int32_t column;
    float value;
};

// The rows of one block of vertices.
struct RowBlock {
    std::vector<int32_t> counts;  // entries per row
    std::vector<Entry> entries;   // row after row, columns ascending
    uint64_t rays = 0;
};

class RowTracer {
public:
    // covered (per vertex, may be null): the vertices a hit's blend leaves out.
    RowTracer(const Geometry &scene, int samples, const std::vector<uint8_t> *covered = nullptr)
        : scene_(scene), samples_(samples), first_edges_(firstEdges(scene)), covered_(covered) {}

    // Whether nearly all of v's rays meet the back of a surface: v lies inside
    // a solid, or under an object resting on its face (the ray offset puts the
    // rays' origin inside that object).
    bool covered(size_t v) const {
        const glm::dvec3 n = scene_.normals()[v];
        if (n == glm::dvec3(0.0)) return false;
        glm::dvec3 s, t;
        tangentFrame(v, n, s, t);
        const glm::vec3 origin(glm::dvec3(scene_.positions()[v]) + scene_.rayOffset() * n);
        int back = 0;
        for (int i = 0; i < samples_; ++i) {
            const glm::vec3 d(cosineDirection(i, samples_, glm::dvec2(0.5), n, s, t));
            const Hit hit = scene_.rays().intersect(origin, d, 0.0f, std::numeric_limits<float>::infinity());
            back += hit.found && glm::dot(scene_.rays().faceNormal(hit.triangle), d) >= 0.0f;
        }
        return 8 * back >= 7 * samples_;
    }

    // Appends row v's entries to block.entries and returns how many;
    // touching, when given, counts the rays that hit a surface at the
    // vertex itself (within a few ray offsets: the other face of a concave
    // edge the vertex lies on).
    int32_t traceRow(size_t v, RowBlock &block, int *touching = nullptr) const {
        const glm::dvec3 n = scene_.normals()[v];
        if (n == glm::dvec3(0.0) || scene_.albedo()[v] == glm::vec3(0.0f)) return 0;
        glm::dvec3 s, t;
        tangentFrame(v, n, s, t);
        // The vertex and the sample count pick the shift: the two estimates
        // of a scene see different directions.
        const uint64_t hash = splitmix64(kSequenceSeed ^ splitmix64(v) ^ uint64_t(samples_));
        const glm::dvec2 shift(unitInterval(hash), unitInterval(splitmix64(hash)));
        const glm::vec3 origin(glm::dvec3(scene_.positions()[v]) + scene_.rayOffset() * n);
        const size_t first = block.entries.size();
        const float share = float(1.0 / samples_);
        for (int i = 0; i < samples_; ++i) {
            const glm::vec3 d(cosineDirection(i, samples_, shift, n, s, t));
            const Hit hit = scene_.rays().intersect(origin, d, 0.0f, std::numeric_limits<float>::infinity());
            // A ray that reaches the back of a surface brings nothing (the
            // ray tracer already looks past the surface it starts on, see
            // ray_tracer.h).
            if (!hit.found || glm::dot(scene_.rays().faceNormal(hit.triangle), d) >= 0.0f) continue;
            if (touching && double(hit.distance) <= kTouchingOffsets * scene_.rayOffset()) ++*touching;
            const glm::uvec3 &tri = scene_.triangles()[hit.triangle];
            const double u = std::clamp(double(hit.u), 0.0, 1.0);
            const double w = std::clamp(double(hit.v), 0.0, 1.0 - u);
            const double pick = unitInterval(splitmix64(hash ^ uint64_t(i + 1)));
            block.entries.push_back({int32_t(pickCorner(tri, u, w, pick)), share});
        }
        block.rays += uint64_t(samples_);
        return mergeColumns(block.entries, first);
    }

private:
    static constexpr double kTouchingOffsets = 4.0;

    // The corner of tri a hit at barycentrics (u, w) of its second and third
    // corners gives its sample to, picked with probability its weight among
    // the corners not covered (all three when every one is): a covered
    // corner's radiance is that of a surface no ray reaches, so the visible
    // part of the triangle is read from its visible corners.
    uint32_t pickCorner(const glm::uvec3 &tri, double u, double w, double pick) const {
        glm::dvec3 weight(1.0 - u - w, u, w);
        if (covered_) {
            glm::dvec3 visible = weight;
            for (int k = 0; k < 3; ++k)
                if ((*covered_)[tri[k]]) visible[k] = 0.0;
            const double sum = visible.x + visible.y + visible.z;
            if (sum > 0.0) weight = visible / sum;
        }
        return pick < weight.y ? tri.y : pick < weight.y + weight.z ? tri.z : tri.x;
    }

    // The frame of v's directions: its first edge, projected onto the
    // tangent plane, so that the directions turn with the scene (a z-up
    // model and its y-up glTF see the same rays); Duff's frame where that
    // edge is missing or along the normal.
    void tangentFrame(size_t v, const glm::dvec3 &n, glm::dvec3 &s, glm::dvec3 &t) const {
        const glm::dvec3 edge =
            glm::dvec3(scene_.positions()[first_edges_[v]]) - glm::dvec3(scene_.positions()[v]);
        const glm::dvec3 along = edge - glm::dot(edge, n) * n;
        const double length = glm::length(along);
        if (!(length > 1e-6 * glm::length(edge))) return duffFrame(n, s, t);
        s = along / length;
        t = glm::cross(n, s);
    }

    // Sorts the entries from first on by column, sums duplicates and drops
    // zeros; returns how many remain.
    static int32_t mergeColumns(std::vector<Entry> &entries, size_t first) {
        std::sort(entries.begin() + first, entries.end(),
                  [](const Entry &a, const Entry &b) { return a.column < b.column; });
        size_t out = first;
        for (size_t i = first; i < entries.size();) {
            double sum = 0.0;
            const int32_t column = entries[i].column;
            for (; i < entries.size() && entries[i].column == column; ++i) sum += entries[i].value;
            if (sum > 0.0) entries[out++] = {column, float(sum)};
        }
        entries.resize(out);
        return int32_t(out - first);
    }

    const Geometry &scene_;
    int samples_;
    std::vector<uint32_t> first_edges_;
    const std::vector<uint8_t> *covered_;
};

}  // namespace

std::vector<uint8_t> coveredVertices(const Geometry &geometry, int rays) {
    const RowTracer tracer(geometry, rays);
    std::vector<uint8_t> covered(geometry.vertexCount(), 0);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, covered.size(), 1024), [&](const auto &range) {
        for (size_t v = range.begin(); v != range.end(); ++v) covered[v] = tracer.covered(v);
    });
    return covered;
}

namespace {

// Appends row v of m, already traced, to block.entries; returns how many.
template <typename Matrix>
int32_t copyRow(const Matrix &m, size_t v, RowBlock &block) {
    for (typename Matrix::InnerIterator it(m, Eigen::Index(v)); it; ++it)
        block.entries.push_back({int32_t(it.index()), it.value()});
    return int32_t(m.outerIndexPtr()[v + 1] - m.outerIndexPtr()[v]);
}

// Row blocks traced between two progress reports: enough to keep every
// thread busy, few enough that a cancel is seen within about 1/64 of the build.
size_t blocksPerStep(size_t blocks) { return std::max<size_t>(16, blocks / 64); }

// progress for the part [from, to] of a build.
BuildProgress partOf(const BuildProgress &progress, double from, double to) {
    if (!progress) return {};
    return [progress, from, to](double fraction) { progress(from + (to - from) * fraction); };
}

// Both sets' rows (every row when either is every row).
RowSet unionOf(const RowSet &a, const RowSet &b) {
    if (a.empty() || b.empty()) return {};
    RowSet rows(a);
    for (size_t v = 0; v < rows.size(); ++v) rows[v] |= b[v];
    return rows;
}

// Whether the bounce needs its own estimate: the gather's directions serve
// it where they are no fewer and trace the same rows (the vertices).
bool ownBounce(int gather_samples, int bounce_samples, int gather_cuts) {
    return bounce_samples < gather_samples || gather_cuts > 1;
}

double gatherShare(int gather_samples, int bounce_samples, int gather_cuts) {
    if (!ownBounce(gather_samples, bounce_samples, gather_cuts)) return 1.0;
    bounce_samples = std::min(bounce_samples, gather_samples);
    return double(gather_samples) / double(gather_samples + bounce_samples);
}

std::shared_ptr<const TargetSampling> gatherPoints(const Geometry &geometry, int gather_cuts) {
    if (gather_cuts < 1)
        fail(LO_ERROR_INVALID_ARGUMENT, "indirect.gather_cuts must be at least 1, not ", gather_cuts);
    if (gather_cuts == 1) return nullptr;
    return std::make_shared<const TargetSampling>(cutTriangles(geometry, size_t(gather_cuts)));
}

// Rows of the mesh (empty: every vertex) as rows of the gather's points:
// the same vertices, none of the new points.
RowSet pointRows(const RowSet &rows, size_t vertices, const TargetSampling *points) {
    if (!points) return rows;
    RowSet out(points->corners.size(), 0);
    for (size_t v = 0; v < vertices; ++v) out[v] = rows.empty() || rows[v];
    return out;
}

}  // namespace

TransportMatrix::TransportMatrix(const Geometry &scene, int samples, RowSet rows, const BuildProgress &progress,
                                 const TransportMatrix *kept, int edge_samples, const std::vector<uint8_t> *covered)
    : samples_(samples), edge_samples_(std::max(samples, edge_samples)), rows_(std::move(rows)) {
    if (samples < 1)
        fail(LO_ERROR_INVALID_ARGUMENT, "a transport estimate needs at least 1 sample, not ", samples);
    if (std::all_of(rows_.begin(), rows_.end(), [](uint8_t row) { return row != 0; })) rows_.clear();  // every row
    const size_t count = scene.vertexCount();
    const RowTracer tracer(scene, samples, covered), edge_tracer(scene, edge_samples_, covered);
    // A vertex on a concave edge: at least an eighth of its rays touch the
    // other face (half of them, at a right angle).
    const int touching_rays = std::max(1, samples / 8);
    auto traceRow = [&](size_t v, RowBlock &block) {
        if (edge_samples_ == samples_) return tracer.traceRow(v, block);
        const size_t first = block.entries.size();
        int touching = 0;
        const int32_t entries = tracer.traceRow(v, block, &touching);
        if (touching < touching_rays) return entries;
        block.entries.resize(first);
        return edge_tracer.traceRow(v, block);
    };
    std::vector<RowBlock> blocks((count + kGrainRows - 1) / kGrainRows);
    const size_t step = blocksPerStep(blocks.size());
    for (size_t first = 0; first < blocks.size(); first += step) {
        const size_t last = std::min(blocks.size(), first + step);
        tbb::parallel_for(tbb::blocked_range<size_t>(first, last, 1), [&](const auto &range) {
            for (size_t b = range.begin(); b != range.end(); ++b) {
                RowBlock &block = blocks[b];
                const size_t end = std::min(count, (b + 1) * kGrainRows);
                for (size_t v = b * kGrainRows; v < end; ++v)
                    block.counts.push_back(!traced(v)                       ? 0
                                           : kept && kept->traced(v) ? copyRow(kept->forward_, v, block)
                                                                     : traceRow(v, block));
            }
        });
        if (progress) progress(double(last) / double(blocks.size()));
    }

    // Fill the Eigen matrix's compressed arrays in place, rows offsets first,
    // then every block its own range, in parallel: setFromTriplets would sort
    // on one thread and hold three times the entries on the way.
    std::vector<size_t> block_start(blocks.size() + 1, 0);
    for (size_t b = 0; b < blocks.size(); ++b) {
        block_start[b + 1] = block_start[b] + blocks[b].entries.size();
        rays_traced_ += blocks[b].rays;
    }
    const size_t nnz = block_start.back();
    if (nnz > size_t(std::numeric_limits<int32_t>::max()))
        fail(LO_ERROR_OUT_OF_MEMORY, "the transport operator would hold ", nnz,
             " entries, more than 2^31: lower the samples (", samples, ")");
    forward_.resize(Eigen::Index(count), Eigen::Index(count));
    forward_.resizeNonZeros(Eigen::Index(nnz));
    int32_t *outer = forward_.outerIndexPtr();
    outer[0] = 0;
    size_t row = 0;
    for (const RowBlock &block : blocks)
        for (const int32_t c : block.counts) {
            outer[row + 1] = outer[row] + c;
            ++row;
        }
    tbb::parallel_for(tbb::blocked_range<size_t>(0, blocks.size(), 1), [&](const auto &range) {
        for (size_t b = range.begin(); b != range.end(); ++b) {
            for (size_t i = 0; i < blocks[b].entries.size(); ++i) {
                forward_.innerIndexPtr()[block_start[b] + i] = blocks[b].entries[i].column;
                forward_.valuePtr()[block_start[b] + i] = blocks[b].entries[i].value;
            }
            blocks[b] = RowBlock{};  // freed once copied: the peak stays near two copies of T
        }
    });
    transposed_ = forward_.transpose();
}

bool TransportMatrix::holds(const RowSet &rows) const {
    if (rows_.empty()) return true;
    if (rows.empty()) return false;
    for (size_t v = 0; v < rows.size(); ++v)
        if (rows[v] && !rows_[v]) return false;
    return true;
}

size_t TransportMatrix::memoryBytes() const {
    auto bytes = [](const Matrix &m) {
        return size_t(m.nonZeros()) * (sizeof(float) + sizeof(int32_t)) +
               size_t(m.outerSize() + 1) * sizeof(int32_t);
    };
    return bytes(forward_) + bytes(transposed_);
}

// Through the transposed rows, so each column is decided by one task (no
// shared writes): column c is flagged when a flagged row holds it.
std::vector<uint8_t> TransportMatrix::columnsOf(const std::vector<uint8_t> &rows) const {
    std::vector<uint8_t> columns(size_t(transposed_.rows()), 0);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, columns.size(), kGrainRows), [&](const auto &range) {
        for (size_t c = range.begin(); c != range.end(); ++c)
            for (Matrix::InnerIterator it(transposed_, Eigen::Index(c)); it; ++it)
                if (rows[size_t(it.index())]) {
                    columns[c] = 1;
                    break;
                }
    });
    return columns;
}

void TransportMatrix::apply(const std::vector<glm::dvec3> &x, std::vector<glm::dvec3> &out) const {
    out.resize(size_t(forward_.rows()));
    applyEach(x, [&](size_t v, const glm::dvec3 &gathered) { out[v] = gathered; });
}

void TransportMatrix::applyTransposed(const std::vector<glm::dvec3> &y, std::vector<glm::dvec3> &out) const {
    out.resize(size_t(transposed_.rows()));
    applyTransposedEach(y, [&](size_t v, const glm::dvec3 &gathered) { out[v] = gathered; });
}

// The gather's share of the build is its share of the rays.
Transport::Transport(const Geometry &geometry, int gather_samples, int bounce_samples, const RowSet &gather_rows,
                     const BuildProgress &progress, int gather_cuts, int edge_samples)
    : vertices_(geometry.vertexCount()),
      gather_cuts_(gather_cuts),
      points_(gatherPoints(geometry, gather_cuts)),
      covered_(std::make_shared<const std::vector<uint8_t>>(coveredVertices(geometry))),
      gather_(points_ ? *points_->geometry : geometry, gather_samples,
              ownBounce(gather_samples, bounce_samples, gather_cuts)
                  ? pointRows(gather_rows, vertices_, points_.get())
                  : RowSet{},
              partOf(progress, 0.0, gatherShare(gather_samples, bounce_samples, gather_cuts)), nullptr, 0,
              gatherCovered()) {
    if (ownBounce(gather_samples, bounce_samples, gather_cuts))
        bounce_ = std::make_shared<const TransportMatrix>(
            geometry, std::min(bounce_samples, gather_samples), RowSet{},
            partOf(progress, gatherShare(gather_samples, bounce_samples, gather_cuts), 1.0), nullptr,
            std::min(edge_samples, gather_samples), covered_.get());
}

Transport::Transport(const Transport &kept, const Geometry &geometry, const RowSet &gather_rows,
                     const BuildProgress &progress)
    : vertices_(kept.vertices_),
      gather_cuts_(kept.gather_cuts_),
      points_(kept.points_),
      covered_(kept.covered_),
      gather_(points_ ? *points_->geometry : geometry, kept.gather().samples(),
              unionOf(kept.gather().rows(), pointRows(gather_rows, vertices_, points_.get())), progress,
              &kept.gather(), 0, gatherCovered()),
      bounce_(kept.bounce_) {}

bool Transport::gathers(const RowSet &rows) const {
    return gather_.holds(pointRows(rows, vertices_, points_.get()));
}

size_t Transport::memoryBytes() const {
    return gather_.memoryBytes() + (bounce_ ? bounce_->memoryBytes() : 0);
}

uint64_t Transport::raysTraced() const {
    return gather_.raysTraced() + (bounce_ ? bounce_->raysTraced() : 0);
}

}  // namespace lightopt
