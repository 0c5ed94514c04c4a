// How a long build (the BVH, the indirect-light transport) tells its caller
// how far it is, and how the caller stops it.
#pragma once

#include <functional>

namespace lightopt {

// Called between parts of a build with the fraction done (0..1); it may
// throw to abandon the build (a cancelled run or press).
using BuildProgress = std::function<void(double fraction)>;

}  // namespace lightopt
