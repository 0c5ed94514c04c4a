// Free space: where a light may be. The one place that answers "is this point
// in free space", "does this segment cross a surface" and "can any point of
// free space light this vertex"; candidates, every optimiser step, the
// starting grids, the result check and the unlightable-target report ask it.
//
// A point is in free space when it lies inside the scene's enclosure (its
// bounding box grown by a tenth of the scene's size, so that in an open scene
// a light may sit a little beyond the geometry's edge; along an axis where
// the scene is flat, within one scene size of its plane) and, of 26 rays from it
// (to the faces, edges and corners of a cube), no more hit the back of a
// surface than its front. Inside a closed mesh (a crate, a wall's solid, the
// void outside a game level, below a ground plane) the rays that hit meet
// back faces; under a table made of one plane a few rays do and most meet
// the floor's and walls' fronts; in an open scene most rays escape and those
// that hit meet fronts.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "scene.h"
#include "settings.h"

namespace lightopt {

// Why a weighted target vertex cannot be lit (the C ABI's
// lo_scene_unlit_targets).
enum class Unlit : uint8_t {
    Lightable = 0,  // or unweighted
    TooClose = 1,   // faces a surface nearer than any light may come
    Enclosed = 2,   // inside a closed mesh: sees no free space
};

struct UnlitTargets {
    std::vector<Unlit> reason;  // per vertex
    std::vector<float> gap;     // per vertex: for TooClose, the surface's distance along the normal
    size_t count() const;       // of vertices that are not Lightable
};

class FreeSpace;

// The scene with the weight of every unlit vertex set to 0: what a run
// optimises when unlit targets are left out (targets.keep_unlit).
std::unique_ptr<Scene> withoutTargets(const Scene &scene, const UnlitTargets &unlit);

// The goal a run optimises for these settings: the scene's targets without
// those no light can reach (unless targets.keep_unlit), so that the run, an
// evaluation and a plan weigh the same vertices; null when that is the scene.
std::unique_ptr<Scene> reachableGoal(const Scene &scene, const Settings &settings);

class FreeSpace {
public:
    // Free space with the least clearance (float rounding's); with settings,
    // lights.clearance's, resolved on the scene's length unit.
    explicit FreeSpace(const Scene &scene);
    FreeSpace(const Scene &scene, const Settings &settings);

    bool contains(const glm::dvec3 &p) const;
    // Whether p is at least the clearance from every surface, as far as the
    // 26 probe directions see (they measure a plane's distance to within
    // 13%): a light nearer than that lights a slot or the back of a sofa.
    bool clear(const glm::dvec3 &p) const;
    // The point where a light moving from `from` to `to` stops: `to` when
    // the segment crosses no surface, stays in the enclosure and ends clear,
    // else the clearance (at least one ray offset) from the plane of the
    // first surface it meets, one ray offset before where it leaves, or the
    // farthest clear point of the step (from a clear start).
    glm::dvec3 stopAtSurface(const glm::dvec3 &from, const glm::dvec3 &to) const;
    // p is in front of vertex v and nothing lies between them.
    bool lights(const glm::dvec3 &p, uint32_t v) const;
    // p lights some vertex of non-zero weight.
    bool lightsAnyTarget(const glm::dvec3 &p) const;
    // The closest a light may come to a surface (and candidates keep this
    // far): at least where its light on the surface becomes a matter of float
    // rounding; with settings, lights.clearance, so that no lamp goes into a
    // slot an artist would never put one in.
    double clearance() const { return clearance_; }
    // For every weighted vertex, whether any point of free space with the
    // clearance lights it: tried along its normal and 16 further directions
    // of its hemisphere, at half the distance to the first surface each meets
    // (as eq. 3.6 places a candidate). One that none lights is TooClose when
    // the surface its face looks at is nearer than twice the clearance (the
    // gap: a face in a slot narrower than that), else Enclosed.
    UnlitTargets unlitTargets() const;

private:
    static constexpr double kEnclosureMargin = 0.1;  // of the scene's size

    enum class Ray { Escapes, Free, Solid };
    Ray walk(const glm::dvec3 &p, const glm::vec3 &direction) const;
    glm::dvec3 keepClear(const glm::dvec3 &from, const glm::dvec3 &to) const;
    Bounds enclosure() const;
    bool insideEnclosure(const glm::dvec3 &p) const;
    // How far from `from` along the unit direction the enclosure reaches,
    // at most length (all of it when `from` is already outside).
    double leaveEnclosure(const glm::dvec3 &from, const glm::dvec3 &direction, double length) const;
    Unlit judgeVertex(uint32_t v, float &gap) const;
    // Distance along v's normal to the surface its face looks at.
    double faceGap(uint32_t v) const;

    const Scene &scene_;
    double clearance_;
};

}  // namespace lightopt
