#include "bench_support.h"

#include "results_file.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <exception>
#include <vector>

namespace lightopt::bench {

double secondsOf(const std::function<void()> &work) {
    const auto start = std::chrono::steady_clock::now();
    work();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double medianSeconds(int runs, const std::function<void()> &work) {
    std::vector<double> times;
    for (int i = 0; i < runs; ++i) times.push_back(secondsOf(work));
    std::sort(times.begin(), times.end());
    return times[times.size() / 2];
}

std::string loadAverage() {
    std::ifstream in("/proc/loadavg");
    std::string one, five, fifteen;
    in >> one >> five >> fifteen;
    return one + " " + five + " " + fifteen;
}

std::string fixed(double value, int digits) {
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", digits, value);
    return text;
}

Arguments parseArguments(int argc, char **argv) {
    Arguments arguments;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--quick") == 0) arguments.quick = true;
        else arguments.results = argv[i];
    }
    return arguments;
}

int benchmarkMain(int argc, char **argv, int (*run)(const std::string &results, bool quick)) {
    const Arguments arguments = parseArguments(argc, argv);
    try {
        return run(arguments.results, arguments.quick);
    } catch (const std::exception &error) {
        std::fprintf(stderr, "%s: %s\n", argv[0], error.what());
        return 1;
    }
}

void writeReport(const Report &report, const std::string &results, const std::string &section) {
    writeResultsSection(results, section, report.markdown.str());
    std::printf("written: %s\n", results.c_str());
}

Settings with(std::initializer_list<std::pair<const char *, const char *>> options) {
    Settings settings;
    for (const auto &[name, value] : options) setOption(settings, name, value);
    return settings;
}

test::Mesh furnishedRoom(int wall_subdivisions, int boxes, int box_subdivisions) {
    test::Mesh mesh;
    mesh.addBox({0, 0, 0}, {6, 3, 4}, wall_subdivisions, true, glm::vec3(0.7f));
    for (int i = 0; i < boxes; ++i) {
        const float x = 0.4f + 1.3f * float(i % 4), z = 0.5f + 1.2f * float(i / 4);
        const float h = 0.4f + 0.15f * float(i % 3);
        mesh.addBox({x, 0.0f, z}, {x + 0.8f, h, z + 0.6f}, box_subdivisions, false,
                    {0.6f, 0.45f, 0.3f});
    }
    mesh.paintTarget({1.5f, -0.01f, 1.0f}, {4.5f, 0.01f, 3.0f}, glm::vec3(0.15f));
    mesh.paintTarget({0.0f, 0.39f, 0.0f}, {6.0f, 0.71f, 4.0f}, glm::vec3(0.25f));
    return mesh;
}

LightSet ceilingLights() {
    LightSet lights;
    for (int i = 0; i < 8; ++i)
        lights.push_back(Light{{0.75 + 1.5 * (i % 4), 2.6, 1.0 + 2.0 * (i / 4)}, 40.0, {1, 1, 1}});
    return lights;
}

}  // namespace lightopt::bench
