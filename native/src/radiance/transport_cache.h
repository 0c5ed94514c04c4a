// The transport operator of one geometry, traced on first use and kept: a
// second run, search or plan on the same geometry (a second press in the
// add-on) traces nothing. One operator is kept, for the samples last asked
// for; other samples replace it.
#pragma once

#include <functional>
#include <memory>
#include <mutex>

namespace lightopt {

class Geometry;
struct Transport;

// Called on the building thread between parts of a build with the fraction
// done (0..1); it may throw to abandon the build (a cancelled run).
using BuildProgress = std::function<void(double fraction)>;

class TransportCache {
public:
    // The operator with these samples: the kept one, or one traced now (and
    // kept). Callers on other threads wait for a build in progress.
    std::shared_ptr<const Transport> get(const Geometry &geometry, int gather_samples, int bounce_samples,
                                         const BuildProgress &progress = {});
    // The kept operator when it has these samples, else null; traces nothing.
    std::shared_ptr<const Transport> find(int gather_samples, int bounce_samples) const;

private:
    mutable std::mutex mutex_;
    std::shared_ptr<const Transport> kept_;
};

}  // namespace lightopt
