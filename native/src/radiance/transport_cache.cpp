#include "radiance/transport_cache.h"

#include <algorithm>

#include "radiance/transport.h"

namespace lightopt {

namespace {

// Transport serves the gather's directions to the bounces where they are no
// more than these (Transport's constructor).
bool hasSamples(const Transport &transport, int gather_samples, int bounce_samples, int gather_cuts,
                int edge_samples) {
    const int bounce = std::min(gather_samples, bounce_samples);
    return transport.gather().samples() == gather_samples && transport.gatherCuts() == gather_cuts &&
           transport.bounce().samples() == bounce &&
           transport.bounce().edgeSamples() == std::max(bounce, std::min(edge_samples, gather_samples));
}

}  // namespace

std::shared_ptr<const Transport> TransportCache::get(const Geometry &geometry, int gather_samples,
                                                     int bounce_samples, int gather_cuts, int edge_samples,
                                                     const RowSet &gather_rows, const BuildProgress &progress) {
    // Held through the build: a second caller waits for it rather than
    // tracing the same operator twice.
    std::lock_guard<std::mutex> lock(mutex_);
    if (kept_ && hasSamples(*kept_, gather_samples, bounce_samples, gather_cuts, edge_samples)) {
        if (!kept_->gathers(gather_rows))
            kept_ = std::make_shared<const Transport>(*kept_, geometry, gather_rows, progress);
        return kept_;
    }
    kept_.reset();  // before the build: the old operator's memory is free for the new one
    kept_ = std::make_shared<const Transport>(geometry, gather_samples, bounce_samples, gather_rows, progress,
                                              gather_cuts, edge_samples);
    return kept_;
}

std::shared_ptr<const Transport> TransportCache::find(int gather_samples, int bounce_samples, int gather_cuts,
                                                      int edge_samples) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return kept_ && hasSamples(*kept_, gather_samples, bounce_samples, gather_cuts, edge_samples) ? kept_
                                                                                                  : nullptr;
}

}  // namespace lightopt
