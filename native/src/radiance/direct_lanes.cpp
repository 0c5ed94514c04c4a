#include "radiance/direct_lanes.h"

#include <algorithm>
#include <cmath>

// GCC and Clang build a function marked so once per target and pick the
// best the CPU has when the library loads.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define LIGHTOPT_LANE_TARGETS __attribute__((target_clones("avx2", "default")))
#else
#define LIGHTOPT_LANE_TARGETS
#endif

namespace lightopt {

namespace {

// Each byte of a visibility word as eight 0/1 lanes: a lookup rather than
// a shift and a conversion per vertex.
struct ByteLanes {
    double lanes[256][8];
    constexpr ByteLanes() : lanes() {
        for (int byte = 0; byte < 256; ++byte)
            for (int bit = 0; bit < 8; ++bit) lanes[byte][bit] = double((byte >> bit) & 1);
    }
};
constexpr ByteLanes kByteLanes;

}  // namespace

LIGHTOPT_LANE_TARGETS
void packetShadowRays(const VertexLanes &vertices, size_t first, const glm::dvec3 &p, double eps2, double offset,
                      const glm::dvec3 &emitted, RTCRay16 &rays, double kernel[kPacketLanes],
                      double brightest[kPacketLanes], double reach[kPacketLanes]) {
    const float *x = vertices.position(0) + first, *y = vertices.position(1) + first,
                *z = vertices.position(2) + first;
    const float *nx = vertices.normal(0) + first, *ny = vertices.normal(1) + first, *nz = vertices.normal(2) + first;
    const float *r = vertices.albedo(0) + first, *g = vertices.albedo(1) + first, *b = vertices.albedo(2) + first;
    // Copies: the stores below could otherwise alias them, and the compiler
    // would reload them lane by lane.
    const double px = p.x, py = p.y, pz = p.z, er = emitted.x, eg = emitted.y, eb = emitted.z;
    double origin[3][kPacketLanes], direction[3][kPacketLanes];
    for (int i = 0; i < kPacketLanes; ++i) {
        const double dx = px - double(x[i]), dy = py - double(y[i]), dz = pz - double(z[i]);
        const double cosine = double(nx[i]) * dx + double(ny[i]) * dy + double(nz[i]) * dz;
        const double inv_s = 1.0 / (dx * dx + dy * dy + dz * dz + eps2);
        const double k = cosine * inv_s * std::sqrt(inv_s);
        kernel[i] = k > 0.0 ? k : 0.0;
        const double red = double(r[i]) * er, green = double(g[i]) * eg, blue = double(b[i]) * eb;
        const double most = red > green ? red : green;
        brightest[i] = kernel[i] * (most > blue ? most : blue);
        origin[0][i] = double(x[i]) + offset * double(nx[i]);
        origin[1][i] = double(y[i]) + offset * double(ny[i]);
        origin[2][i] = double(z[i]) + offset * double(nz[i]);
        direction[0][i] = px - origin[0][i];
        direction[1][i] = py - origin[1][i];
        direction[2][i] = pz - origin[2][i];
        reach[i] = std::sqrt(direction[0][i] * direction[0][i] + direction[1][i] * direction[1][i] +
                             direction[2][i] * direction[2][i]);
    }
    for (int i = 0; i < kPacketLanes; ++i) {
        rays.org_x[i] = float(origin[0][i]), rays.org_y[i] = float(origin[1][i]), rays.org_z[i] = float(origin[2][i]);
        rays.dir_x[i] = float(direction[0][i]), rays.dir_y[i] = float(direction[1][i]);
        rays.dir_z[i] = float(direction[2][i]);
        rays.tnear[i] = 0.0f;
        rays.tfar[i] = float(1.0 - offset / reach[i]);
        rays.time[i] = 0.0f;
        rays.mask[i] = 0xFFFFFFFFu;
        rays.id[i] = unsigned(i);
        rays.flags[i] = 0;
    }
}

// Eight running sums per quantity, one per lane of a group of eight
// vertices (one byte of the word), added in a fixed order at the end: the
// loop over a group needs no reassociation to run in SIMD registers. A
// group that sees nothing is skipped.
LIGHTOPT_LANE_TARGETS
IsotropicWordSums isotropicWordSums(const VertexLanes &vertices, const ReceiverWeights &h, size_t first, uint64_t bits,
                                    const glm::dvec3 &p, const glm::dvec3 &color, double eps2) {
    constexpr int kGroup = 8;
    const float *x = vertices.position(0) + first, *y = vertices.position(1) + first,
                *z = vertices.position(2) + first;
    const float *nx = vertices.normal(0) + first, *ny = vertices.normal(1) + first, *nz = vertices.normal(2) + first;
    const double *hr = h[0].data() + first, *hg = h[1].data() + first, *hb = h[2].data() + first;
    const double px = p.x, py = p.y, pz = p.z, cr = color.x, cg = color.y, cb = color.z;
    double sums[6][kGroup] = {};
    for (int group = 0; group < kWordLanes; group += kGroup) {
        const unsigned byte = unsigned(bits >> group) & 0xFFu;
        if (byte == 0) continue;
        const double *seen = kByteLanes.lanes[byte];
        for (int j = 0; j < kGroup; ++j) {
            const int i = group + j;
            const double dx = px - double(x[i]), dy = py - double(y[i]), dz = pz - double(z[i]);
            const double cosine = double(nx[i]) * dx + double(ny[i]) * dy + double(nz[i]) * dz;
            const double inv_s = 1.0 / (dx * dx + dy * dy + dz * dz + eps2);
            const double inv_s32 = seen[j] * inv_s * std::sqrt(inv_s);
            const double kernel = cosine * inv_s32;
            const double hc = hr[i] * cr + hg[i] * cg + hb[i] * cb;
            const double along_normal = hc * inv_s32, along_d = 3.0 * along_normal * cosine * inv_s;
            sums[0][j] += hr[i] * kernel;
            sums[1][j] += hg[i] * kernel;
            sums[2][j] += hb[i] * kernel;
            sums[3][j] += along_normal * double(nx[i]) - along_d * dx;
            sums[4][j] += along_normal * double(ny[i]) - along_d * dy;
            sums[5][j] += along_normal * double(nz[i]) - along_d * dz;
        }
    }
    double total[6] = {};
    for (int q = 0; q < 6; ++q)
        for (int j = 0; j < kGroup; ++j) total[q] += sums[q][j];
    return {{total[0], total[1], total[2]}, {total[3], total[4], total[5]}};
}

LIGHTOPT_LANE_TARGETS
void addWordRadiance(const VertexLanes &vertices, size_t first, uint64_t bits, const double kernel[kWordLanes],
                     const glm::dvec3 &emitted, glm::dvec3 *out) {
    const float *r = vertices.albedo(0) + first, *g = vertices.albedo(1) + first, *b = vertices.albedo(2) + first;
    const double er = emitted.x, eg = emitted.y, eb = emitted.z;
    for (int group = 0; group < kWordLanes; group += 8) {
        const unsigned byte = unsigned(bits >> group) & 0xFFu;
        if (byte == 0) continue;
        const double *seen = kByteLanes.lanes[byte];
        for (int j = 0; j < 8; ++j) {
            const int i = group + j;
            const double k = seen[j] * kernel[i];
            out[i].x += double(r[i]) * er * k;
            out[i].y += double(g[i]) * eg * k;
            out[i].z += double(b[i]) * eb * k;
        }
    }
}

}  // namespace lightopt
