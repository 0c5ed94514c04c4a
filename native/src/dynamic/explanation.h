// Why a run ended as it did, in words an artist understands: per effective
// iteration the lights inserted, merged and removed (and why: dim, stuck,
// outside free space, dead), why L-BFGS stopped, and for a run that ends with
// no light the reason ("every light it tried was removed as too dim: ...").
// The report (io/report.h), the CLI and lo_run_explanation give this text.
#pragma once

#include <string>
#include <vector>

#include "dynamic/loop.h"

namespace lightopt {

// One line per effective iteration.
std::vector<std::string> iterationLines(const RunResult &result);

// The outcome in a sentence or two; settings: the run's resolved ones.
std::string outcome(const RunResult &result, const Settings &settings);

// outcome, then the iteration lines, one per line.
std::string explanation(const RunResult &result, const Settings &settings);

}  // namespace lightopt
