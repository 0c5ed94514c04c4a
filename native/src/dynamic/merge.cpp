#include "dynamic/merge.h"

#include <limits>

#include <glm/geometric.hpp>

#include "free_space.h"
#include "lamp_limits.h"
#include "mounting.h"

namespace lightopt {

namespace {

bool mergeable(const Light &light) { return !held(light); }

// The nearest bright, mergeable light within range; lights.size() if none.
size_t nearestBright(const LightSet &lights, size_t dim, const Settings &settings) {
    const double range = settings.merge_range > 0.0 ? settings.merge_range
                                                    : std::numeric_limits<double>::infinity();
    size_t best = lights.size();
    double best_distance = range;
    for (size_t j = 0; j < lights.size(); ++j) {
        if (j == dim || !mergeable(lights[j]) || lights[j].type != lights[dim].type ||
            lights[j].power < settings.merge_threshold)
            continue;
        const double distance = glm::distance(lights[j].position, lights[dim].position);
        if (distance <= best_distance) {
            best_distance = distance;
            best = j;
        }
    }
    return best;
}

// The merged light moves from the bright light toward the weighted mean and
// stops at a surface between (free_space.h): the mean of two lights on either
// side of a pillar is inside it. It lands on the mounting and within the
// bright light's power limits.
void absorb(Light &bright, const Light &dim, const FreeSpace &space, const Mounting &mounting,
            const Settings &settings) {
    const double total = bright.power + dim.power;
    const double r = bright.power / total;
    const glm::dvec3 mean = mounting.project(r * bright.position + (1.0 - r) * dim.position);
    bright.position = mounting.project(space.stopAtSurface(bright.position, mean));
    bright.color = r * bright.color + (1.0 - r) * dim.color;
    bright.power = powerRange(bright, settings).clamp(total);
}

}  // namespace

size_t mergeDimLights(LightSet &lights, const Scene &scene, const Settings &settings) {
    const FreeSpace space(scene, settings);
    const Mounting mounting = mountingFor(scene, settings);
    size_t merged = 0;
    for (size_t i = 0; i < lights.size();) {
        const bool dim = mergeable(lights[i]) && lights[i].power < settings.merge_threshold;
        const size_t target = dim ? nearestBright(lights, i, settings) : lights.size();
        if (target == lights.size()) {
            ++i;
            continue;
        }
        absorb(lights[target], lights[i], space, mounting, settings);
        lights.erase(lights.begin() + std::ptrdiff_t(i));
        ++merged;
    }
    return merged;
}

}  // namespace lightopt
