// What a run leaves behind: the log of every evaluation as CSV (thesis 4.2.1)
// and the report as JSON (lights in watts, objective, checkpoints, the last
// candidates, the effects plan, every setting, and what each effective
// iteration inserted, merged and removed, with the run's explanation).
#pragma once

#include <string>
#include <vector>

#include "dynamic/loop.h"
#include "dynamic/run_context.h"
#include "scene.h"
#include "settings.h"

namespace lightopt {

std::string logCsv(const std::vector<LogRow> &log);
// options: the settings as given; resolved: as the run used them (setting_units.h).
std::string reportJson(const RunResult &result, const std::vector<LogRow> &log, const Scene &scene,
                       const Settings &options, const Settings &resolved);

}  // namespace lightopt
