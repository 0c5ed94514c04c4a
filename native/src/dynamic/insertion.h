// Insertion (thesis 3.1.3): a selected candidate becomes a white light of low
// power (the candidate's, candidates.h): bright enough for a non-vanishing
// gradient, dim enough not to jolt the objective. Phase 1 then finds its power.
#pragma once

#include "dynamic/candidates.h"
#include "light.h"

namespace lightopt {

inline Light lightFromCandidate(const Candidate &candidate, uint64_t id) {
    Light light;
    light.position = candidate.light_position;
    light.power = candidate.power;
    light.color = glm::dvec3(1.0);
    light.flags = LO_LIGHT_FREE_ALL;
    light.id = id;
    return light;
}

}  // namespace lightopt
