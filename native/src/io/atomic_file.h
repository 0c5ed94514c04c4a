// Output files are written whole or not at all: to a temporary file beside
// the destination, flushed to disk, then renamed over it. A crash, a full
// disk, a file-size limit or a failed writer leaves the old file (or none) in
// place, never half a file.
//
// A symlink as the destination is written through: the file it names is
// replaced and the link stays. A destination that exists but is not a
// regular file (a device such as /dev/null, a FIFO, a directory) is refused:
// replacing it would destroy it, and writing into it could not be undone.
#pragma once

#include <string>

namespace lightopt {

void writeTextAtomically(const std::string &path, const std::string &text);

}  // namespace lightopt
