// The room with one table at other scales and light levels, for the tests of
// the relative preset (setting_units.h): the same normalised result and the
// same lights, scaled, at every variant.
#pragma once

#include "scenes.h"

namespace lightopt::test {

struct Variant {
    double length;  // the scene's positions times this
    double level;   // its targets times this
};

inline constexpr Variant kVariants[] = {{1e-4, 1.0}, {1e5, 1.0}, {1.0, 1e-6}, {1.0, 1e6}, {1e-4, 1e6}};

inline Mesh scaledRoom(const Variant &variant) {
    Mesh mesh = roomWithOneTable();
    mesh.scale(float(variant.length));
    for (float &t : mesh.target) t *= float(variant.level);
    return mesh;
}

}  // namespace lightopt::test
