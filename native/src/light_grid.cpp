#include "light_grid.h"

#include <cmath>

#include "error.h"

namespace lightopt {

LightSet gridLights(const Scene &scene, Axis up, int nx, int ny, double power) {
    if (nx < 1 || ny < 1) fail(LO_ERROR_INVALID_ARGUMENT, "grid ", nx, " x ", ny, " needs at least 1 x 1 lights");
    if (!(power >= 0.0) || !std::isfinite(power))
        fail(LO_ERROR_INVALID_ARGUMENT, "grid power ", power, " W is not a finite, non-negative number");
    const int u = int(up);
    const int a = (u + 1) % 3, b = (u + 2) % 3;  // the horizontal axes, in cyclic order
    const Bounds &box = scene.bounds();
    LightSet lights;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            Light light;
            light.position[a] = box.min[a] + (box.max[a] - box.min[a]) * (i + 0.5) / nx;
            light.position[b] = box.min[b] + (box.max[b] - box.min[b]) * (j + 0.5) / ny;
            light.position[u] = box.min[u] + 0.75 * (box.max[u] - box.min[u]);
            light.power = power;
            lights.push_back(light);
        }
    return lights;
}

}  // namespace lightopt
