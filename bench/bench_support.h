// What the benchmarks share: timing, the machine's load, the report that is
// printed and written to docs/RESULTS.md, and the scenes they measure.
#pragma once

#include <cstdio>
#include <functional>
#include <initializer_list>
#include <sstream>
#include <string>
#include <utility>

#include "light.h"
#include "mesh_builder.h"
#include "settings.h"

namespace lightopt::bench {

double secondsOf(const std::function<void()> &work);
// The median of a few runs: steadier than one on a shared machine.
double medianSeconds(int runs, const std::function<void()> &work);
// The 1, 5 and 15 minute load averages, as /proc/loadavg gives them.
std::string loadAverage();
std::string fixed(double value, int digits);

// Lines printed as they come and kept as the markdown of a results section.
struct Report {
    std::ostringstream markdown;
    template <typename... Parts>
    void line(const Parts &...parts) {
        std::ostringstream text;
        (text << ... << parts);
        std::printf("%s\n", text.str().c_str());
        markdown << text.str() << "\n";
    }
};

// A benchmark's command line: [RESULTS.md] [--quick] (small scenes, one
// run: to try the program, not to record).
struct Arguments {
    std::string results = "docs/RESULTS.md";
    bool quick = false;
};
Arguments parseArguments(int argc, char **argv);
// A benchmark's main: run(results, quick) with the parsed command line; an
// exception is printed and exits 1.
int benchmarkMain(int argc, char **argv, int (*run)(const std::string &results, bool quick));
// Writes the report as the named section of the results file.
void writeReport(const Report &report, const std::string &results, const std::string &section);

// The defaults with the given options set.
Settings with(std::initializer_list<std::pair<const char *, const char *>> options);

// A 6 x 3 x 4 m room (y up) with walls of albedo 0.7 and `boxes` pieces of
// furniture of albedo (0.6, 0.45, 0.3); a desk-sized patch of the floor and
// the top of every box carry the target.
test::Mesh furnishedRoom(int wall_subdivisions, int boxes, int box_subdivisions);
// Eight 40 W lamps under the furnished room's ceiling.
LightSet ceilingLights();

}  // namespace lightopt::bench
