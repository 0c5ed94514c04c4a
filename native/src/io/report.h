// What a run leaves behind: the log of every evaluation as CSV (thesis 4.2.1)
// and the report as JSON (lights in watts, objective, checkpoints, the last
// candidates, the effects plan, every setting).
#pragma once

#include <string>
#include <vector>

#include "dynamic/loop.h"
#include "dynamic/run_context.h"
#include "scene.h"
#include "settings.h"

namespace lightopt {

std::string logCsv(const std::vector<LogRow> &log);
std::string reportJson(const RunResult &result, const std::vector<LogRow> &log, const Scene &scene,
                       const Settings &settings);

}  // namespace lightopt
