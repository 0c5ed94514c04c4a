#include "dynamic/explanation.h"

#include <sstream>

#include "constraints.h"

namespace lightopt {

namespace {

std::string removedText(const RemovalCounts &r) {
    std::ostringstream text;
    text << "removed " << r.total();
    if (r.total() > 0)
        text << " (" << r.dim << " dim, " << r.stuck << " stuck, " << r.outside << " outside free space, "
             << r.dead << " lighting nothing)";
    return text.str();
}

// The dim rule's numbers in the unit it compared (removal.h).
std::string dimText(const RemovalCounts &r, const Settings &settings) {
    std::ostringstream text;
    text.precision(3);
    if (settings.preset == Preset::Thesis)
        text << "it needed at most " << r.dim_largest << " W, the limit was " << r.dim_limit << " W";
    else
        text << "the brightest gave a target " << r.dim_largest << " W/(m² sr), the limit (the insertion "
             << "threshold) was " << r.dim_limit << " W/(m² sr)";
    return text.str();
}

RemovalCounts totalRemoved(const RunResult &result) {
    RemovalCounts total = result.removed_at_start;
    for (const IterationEvents &e : result.events) total += e.removed;
    return total;
}

}  // namespace

std::vector<std::string> iterationLines(const RunResult &result) {
    std::vector<std::string> lines;
    for (const IterationEvents &e : result.events) {
        std::ostringstream line;
        line.precision(4);
        line << "iteration " << e.iteration << ": inserted " << e.inserted;
        if (e.inserted > 0) line << " (" << e.inserted_power << " W, " << e.phase1_power << " W after phase 1)";
        line << ", merged " << e.merged << ", " << removedText(e.removed);
        if (!e.lbfgs_stop.empty()) line << "; L-BFGS " << e.lbfgs_stop;
        lines.push_back(line.str());
    }
    if (result.polish) {
        std::ostringstream line;
        line.precision(4);
        line << "polish: L-BFGS-B on every light, normalized objective " << 100.0 * result.polish->before
             << "% -> " << 100.0 * result.polish->after << "%; L-BFGS " << result.polish->lbfgs_stop;
        lines.push_back(line.str());
    }
    if (result.level) {
        std::ostringstream line;
        line.precision(3);
        line << "level: every lamp's power x" << result.level->factor << ", so that the targets get "
             << 100.0 * result.level->mean_after << "% of the light painted on them in all (least squares left "
             << 100.0 * result.level->mean_before << "%; normalized objective " << 100.0 * result.level->normalized_before
             << "% -> " << 100.0 * result.best.normalized << "%)";
        lines.push_back(line.str());
    }
    return lines;
}

std::string outcome(const RunResult &result, const Settings &settings) {
    std::ostringstream text;
    text.precision(4);
    const size_t lights = result.best.lights.size();
    int inserted = 0;
    for (const IterationEvents &e : result.events) inserted += e.inserted;
    const RemovalCounts removed = totalRemoved(result);
    text << lights << (lights == 1 ? " light" : " lights") << ", normalized objective "
         << 100.0 * result.best.normalized << "%";
    if (result.cancelled) text << " (cancelled: the best lights so far)";
    text << ".";
    if (result.removed_at_start.outside > 0)
        text << " " << result.removed_at_start.outside << " of the starting lights were outside free space "
             << "(inside an object or outside the scene) and were left out.";
    if (lights > 0) return text.str();
    text << " ";
    if (settings.method == Method::Dynamic && inserted == 0) {
        text << "No light was inserted: no target vertex misses more light than the insertion threshold, "
             << settings.insert_threshold << " W/(m² sr), where a light in free space could reach it.";
    } else if (removed.total() > 0 && removed.dim == removed.total()) {
        text << "Every light it tried was removed as too dim: " << dimText(removed, settings) << ".";
    } else if (removed.total() > 0) {
        text << "Every light was removed: " << removedText(removed) << ".";
        if (removed.dim > 0) text << " Of the dim ones, " << dimText(removed, settings) << ".";
    } else {
        text << "No light is left that lights a target from free space.";
    }
    return text.str();
}

std::string explanation(const RunResult &result, const Settings &settings) {
    std::string text = outcome(result, settings);
    if (settings.uniformity_goal > 0.0) {
        std::ostringstream line;
        line.precision(2);
        line << std::fixed << "\nUniformity U0 = Emin/Emean " << result.best.uniformity << " against the goal "
             << settings.uniformity_goal << (result.best.uniformity >= settings.uniformity_goal ? ": met" : ": missed");
        text += line.str();
    }
    for (const std::string &line : result.plan.constraints) text += "\n" + line;
    if (const std::string locks = lockedLine(result.best.lights); !locks.empty()) text += "\n" + locks;
    for (const std::string &line : iterationLines(result)) text += "\n" + line;
    return text;
}

}  // namespace lightopt
