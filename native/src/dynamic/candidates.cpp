#include "dynamic/candidates.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <queue>

#include <glm/geometric.hpp>

#include "free_space.h"
#include "mounting.h"
#include "setting_units.h"

namespace lightopt {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Ranked {
    double delta;
    uint32_t vertex;
};

// A larger difference ranks higher; among equal ones, the lower vertex index.
bool ranksAbove(const Ranked &a, const Ranked &b) {
    return a.delta > b.delta || (a.delta == b.delta && a.vertex < b.vertex);
}

// The top `count` vertices by weighted radiance difference above the
// threshold, best first. The min-heap's top is the lowest-ranked kept vertex,
// so each vertex costs O(log K) (thesis 4.1).
std::vector<Ranked> topDifferences(const Scene &scene, const std::vector<glm::dvec3> &radiance,
                                   double threshold, size_t count) {
    std::priority_queue<Ranked, std::vector<Ranked>, decltype(&ranksAbove)> heap(&ranksAbove);
    for (size_t v = 0; v < scene.vertexCount(); ++v) {
        const glm::dvec3 missing = glm::dvec3(scene.target()[v]) - radiance[v];
        const Ranked ranked{scene.weight()[v] * (missing.x + missing.y + missing.z) / 3.0, uint32_t(v)};
        if (!(ranked.delta > threshold)) continue;
        if (heap.size() < count) heap.push(ranked);
        else if (ranksAbove(ranked, heap.top())) {
            heap.pop();
            heap.push(ranked);
        }
    }
    std::vector<Ranked> best;
    for (; !heap.empty(); heap.pop()) best.push_back(heap.top());
    std::reverse(best.begin(), best.end());
    return best;
}

struct Placement {
    glm::dvec3 position;
    double power;
};

// Eq. 3.4 and 3.6: r from the insertion power and what the vertex misses,
// or half the distance to the surface the normal meets if that is nearer;
// and at least the clearance short of that surface.
// The thesis preset inserts every light at the insertion power; the relative
// one at the power eq. 3.4 asks for at the distance the light was placed (so
// a light placed nearer than r is dimmer, giving the vertex the same
// 1/C of what it misses). Nothing for a vertex without a normal to place
// along, a black one (no light changes its radiance), or a placement outside
// free space or not lighting the vertex.
std::optional<Placement> placeAlongNormal(const Scene &scene, const FreeSpace &space,
                                          const Mounting &mounting, uint32_t v, double missing,
                                          const Settings &settings) {
    const glm::dvec3 n(scene.normals()[v]);
    const glm::vec3 rho = scene.albedo()[v];
    const double mean_albedo = (rho.x + rho.y + rho.z) / 3.0;
    if (n == glm::dvec3(0.0) || !(mean_albedo > 0.0)) return std::nullopt;
    const glm::dvec3 x(scene.positions()[v]);
    const double factor = settings.candidate_distance_factor / (4.0 * kPi * kPi);
    double r = std::sqrt(mean_albedo * settings.insert_power * factor / missing);
    // A nearly met vertex would put the light at infinity: keep r within the scene.
    const double offset = scene.rayOffset(), clearance = space.clearance();
    r = std::clamp(r, clearance, scene.lengthScale());
    const Hit hit = scene.rays().intersect(glm::vec3(x + offset * n), glm::vec3(n), 0.0f, float(r + clearance));
    if (hit.found) {
        const double surface = offset + hit.distance;  // from the vertex
        if (surface < r) r = 0.5 * surface;
        // A surface just past r (a ceiling above a desk) would leave the
        // light nearer it than the clearance, outside free space.
        r = std::min(r, surface - clearance);
    }
    if (r < clearance) return std::nullopt;  // it faces a surface too close for any light
    // On a mounting, the point of it nearest the placement, at its distance.
    const glm::dvec3 position = mounting.project(x + n * r);
    r = glm::distance(position, x);
    const Placement placement{position, settings.preset == Preset::Thesis
                                             ? settings.insert_power
                                             : missing * r * r / (mean_albedo * factor)};
    if (!space.contains(placement.position) || !space.clear(placement.position) ||
        !space.lights(placement.position, v))
        return std::nullopt;
    return placement;
}

// Among the candidates `eligible` names (ascending, so by decreasing delta):
// the first (best selection) or one by roulette wheel. Returns its position
// in eligible.
size_t selectAmong(const std::vector<Candidate> &candidates, const std::vector<size_t> &eligible,
                   Selection selection, Random &random) {
    if (selection == Selection::Best) return 0;  // sorted, ties by vertex index
    double total = 0.0;
    for (const size_t i : eligible) total += candidates[i].delta;
    const double ball = random.uniform() * total;
    double cumulative = 0.0;
    for (size_t k = 0; k < eligible.size(); ++k) {
        cumulative += candidates[eligible[k]].delta;
        if (ball < cumulative) return k;
    }
    return eligible.size() - 1;  // rounding at the wheel's end
}

int selectCandidate(const std::vector<Candidate> &candidates, Selection selection, Random &random) {
    if (candidates.empty()) return -1;
    std::vector<size_t> all(candidates.size());
    for (size_t i = 0; i < all.size(); ++i) all[i] = i;
    return int(selectAmong(candidates, all, selection, random));
}

// A uniform sample (the first k of a random permutation, 3.2.1) plus the
// selected candidate.
std::vector<size_t> displaySample(size_t count, size_t k, int selected, Random &random) {
    std::vector<size_t> order(count);
    for (size_t i = 0; i < count; ++i) order[i] = i;
    k = std::min(k, count);
    for (size_t i = 0; i < k; ++i) std::swap(order[i], order[i + random.below(count - i)]);
    order.resize(k);
    if (selected >= 0 && std::find(order.begin(), order.end(), size_t(selected)) == order.end())
        order.push_back(size_t(selected));
    return order;
}

}  // namespace

std::vector<size_t> separatedCandidates(const CandidateSearch &search, int count, double separation,
                                        Selection selection, Random &random) {
    std::vector<size_t> chosen;
    if (search.empty()) return chosen;
    chosen.push_back(size_t(search.selected));
    const auto farFromChosen = [&](size_t i) {
        for (const size_t c : chosen)
            if (c == i || glm::distance(search.candidates[c].light_position, search.candidates[i].light_position) <
                              separation)
                return false;
        return true;
    };
    while (chosen.size() < size_t(count)) {
        std::vector<size_t> eligible;
        for (size_t i = 0; i < search.candidates.size(); ++i)
            if (farFromChosen(i)) eligible.push_back(i);
        if (eligible.empty()) break;
        chosen.push_back(eligible[selectAmong(search.candidates, eligible, selection, random)]);
    }
    return chosen;
}

glm::vec4 candidateRampColor(double t) {
    // HSV with S = V = 1 and H in [0, 120] degrees: red -> yellow -> green.
    const double h = 2.0 * std::clamp(t, 0.0, 1.0);  // in units of 60 degrees
    return h <= 1.0 ? glm::vec4(1.0f, float(h), 0.0f, 1.0f) : glm::vec4(float(2.0 - h), 1.0f, 0.0f, 1.0f);
}

CandidateSearch findCandidates(const Scene &scene, const std::vector<glm::dvec3> &radiance,
                               const Settings &options, Random &random) {
    const Settings settings = resolveUnits(scene, options);
    CandidateSearch search;
    const FreeSpace space(scene, settings);
    const Mounting mounting = mountingFor(scene, settings);
    for (const Ranked &ranked : topDifferences(scene, radiance, settings.insert_threshold,
                                               size_t(settings.candidate_count))) {
        const double missing = ranked.delta / scene.weight()[ranked.vertex];
        const auto placement = placeAlongNormal(scene, space, mounting, ranked.vertex, missing, settings);
        if (!placement) continue;
        Candidate c;
        c.vertex = ranked.vertex;
        c.delta = ranked.delta;
        c.vertex_position = glm::dvec3(scene.positions()[ranked.vertex]);
        c.light_position = placement->position;
        c.power = placement->power;
        search.candidates.push_back(c);
    }
    if (search.empty()) return search;
    double total = 0.0;
    for (const Candidate &c : search.candidates) total += c.delta;
    const double lo = search.candidates.back().delta, hi = search.candidates.front().delta;
    for (Candidate &c : search.candidates) {
        c.probability = c.delta / total;
        c.color = candidateRampColor(hi > lo ? (c.delta - lo) / (hi - lo) : 1.0);
    }
    search.selected = selectCandidate(search.candidates, settings.selection, random);
    search.shown = displaySample(search.candidates.size(), size_t(settings.candidates_shown),
                                 search.selected, random);
    return search;
}

}  // namespace lightopt
