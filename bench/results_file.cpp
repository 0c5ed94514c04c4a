#include "results_file.h"

#include <fstream>
#include <sstream>
#include <thread>

#include "io/atomic_file.h"

namespace lightopt::bench {

namespace {

std::string readFile(const std::string &path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// The value after "key:" on the first line of a /proc file that starts with key.
std::string procField(const std::string &path, const std::string &key) {
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);)
        if (line.rfind(key, 0) == 0) {
            const size_t colon = line.find(':');
            size_t start = line.find_first_not_of(" \t", colon + 1);
            return start == std::string::npos ? "" : line.substr(start);
        }
    return "";
}

}  // namespace

void writeResultsSection(const std::string &path, const std::string &name, const std::string &markdown) {
    const std::string begin = "<!-- " + name + ":begin -->", end = "<!-- " + name + ":end -->";
    std::string text = readFile(path);
    if (text.empty()) text = "# lightopt results\n\nFigures written by the benchmarks; each section says how to regenerate it.\n";
    const std::string section = begin + "\n" + markdown + end;
    const size_t from = text.find(begin), to = text.find(end);
    if (from != std::string::npos && to != std::string::npos && to > from)
        text.replace(from, to + end.size() - from, section);
    else
        text += "\n" + section + "\n";
    writeTextAtomically(path, text);
}

std::string machineDescription() {
    std::ostringstream out;
    const double kib = std::stod("0" + procField("/proc/meminfo", "MemTotal"));
    out << procField("/proc/cpuinfo", "model name") << ", " << std::thread::hardware_concurrency()
        << " cores, " << std::fixed;
    out.precision(1);
    out << kib / (1024.0 * 1024.0) << " GiB";
    return out.str();
}

size_t peakResidentBytes() {
    return size_t(std::stod("0" + procField("/proc/self/status", "VmHWM"))) * 1024;
}

}  // namespace lightopt::bench
