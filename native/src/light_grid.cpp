#include "light_grid.h"

#include <cmath>

#include "error.h"
#include "free_space.h"

namespace lightopt {

namespace {

// Heights to try at one grid position, as fractions of the box's height:
// three quarters up first (the thesis's), then alternately lower and higher.
constexpr double kHeights[] = {0.75, 0.625, 0.875, 0.5, 0.375, 0.25, 0.95, 0.125, 0.05};
// Where to try inside one grid cell, as fractions of its sides: its centre
// first, then the centres of its quarters, then of its edges' halves. A cell
// whose centre lies in a pillar or a wall at every height still gets a light
// in free space (a map's grid otherwise loses most of its cells to solid).
constexpr double kCellPoints[][2] = {{0.5, 0.5},   {0.25, 0.25}, {0.75, 0.25}, {0.25, 0.75}, {0.75, 0.75},
                                     {0.5, 0.25},  {0.5, 0.75},  {0.25, 0.5},  {0.75, 0.5},  {0.125, 0.125},
                                     {0.875, 0.125}, {0.125, 0.875}, {0.875, 0.875}};

}  // namespace

LightSet gridLights(const Scene &scene, Axis up, int nx, int ny, double power,
                    const Mounting *mounting) {
    if (nx < 1 || ny < 1) fail(LO_ERROR_INVALID_ARGUMENT, "grid ", nx, " x ", ny, " needs at least 1 x 1 lights");
    if (!(power >= 0.0) || !std::isfinite(power))
        fail(LO_ERROR_INVALID_ARGUMENT, "grid power ", power, " is not a finite, non-negative number");
    const int u = int(up);
    const int a = (u + 1) % 3, b = (u + 2) % 3;  // the horizontal axes, in cyclic order
    const Bounds &box = scene.bounds();
    const FreeSpace space(scene);
    // A flat scene (a floor alone) has no height to be three quarters up:
    // there the grid spans half the scene's size above its plane.
    const double extent = box.max[u] - box.min[u];
    const double height_span = extent > 1e-3 * scene.lengthScale() ? extent : 0.5 * scene.lengthScale();
    // The first point of the cell, in kCellPoints' order and then kHeights'
    // (projected onto the mounting, when there is one), in free space and
    // lighting a target.
    const auto place = [&](int i, int j, Light &light) {
        for (const auto &point : kCellPoints)
            for (const double height : kHeights) {
                light.position[a] = box.min[a] + (box.max[a] - box.min[a]) * (i + point[0]) / nx;
                light.position[b] = box.min[b] + (box.max[b] - box.min[b]) * (j + point[1]) / ny;
                light.position[u] = box.min[u] + height * height_span;
                if (mounting) light.position = mounting->project(light.position);
                if (space.contains(light.position) && space.lightsAnyTarget(light.position)) return true;
            }
        return false;
    };
    LightSet lights;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            Light light;
            light.power = power;
            if (place(i, j, light)) lights.push_back(light);
        }
    return lights;
}

}  // namespace lightopt
