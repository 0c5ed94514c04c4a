// docs/RESULTS.md is shared by every benchmark: each owns one section between
// <!-- NAME:begin --> and <!-- NAME:end --> and rewrites only that.
#pragma once

#include <string>

namespace lightopt::bench {

void writeResultsSection(const std::string &path, const std::string &name, const std::string &markdown);

// "AMD EPYC, 2 cores, 23.4 GiB" from /proc.
std::string machineDescription();

// The process's peak resident memory so far (VmHWM), in bytes.
size_t peakResidentBytes();

}  // namespace lightopt::bench
