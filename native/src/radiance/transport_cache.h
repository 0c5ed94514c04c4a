// The transport operator of one geometry, traced on first use and kept: a
// second run, search or plan on the same geometry (a second press in the
// add-on) traces nothing. One operator is kept, for the samples last asked
// for; other samples replace it. Its gather holds the rows asked for so far:
// a goal with other weighted vertices extends it (transport.h).
#pragma once

#include <memory>
#include <mutex>
#include <vector>

#include "build_progress.h"

namespace lightopt {

class Geometry;
struct Transport;

// Flags per vertex (the rows of a transport estimate); empty: every vertex.
using RowSet = std::vector<uint8_t>;

class TransportCache {
public:
    // The operator with these samples and a gather for (at least) these
    // rows: the kept one, the kept one extended to the rows, or one traced
    // now (and kept). Callers on other threads wait for a build in progress.
    std::shared_ptr<const Transport> get(const Geometry &geometry, int gather_samples, int bounce_samples,
                                         int gather_cuts, int edge_samples, const RowSet &gather_rows = {},
                                         const BuildProgress &progress = {});
    // The kept operator when it has these samples and cuts, else null;
    // traces nothing.
    std::shared_ptr<const Transport> find(int gather_samples, int bounce_samples, int gather_cuts,
                                          int edge_samples) const;

private:
    mutable std::mutex mutex_;
    std::shared_ptr<const Transport> kept_;
};

}  // namespace lightopt
