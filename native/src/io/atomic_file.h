// Output files are written whole or not at all: to a temporary file beside
// the destination, then renamed over it. A crash, a full disk or a failed
// writer leaves the old file (or none) in place, never half a file.
#pragma once

#include <functional>
#include <string>

namespace lightopt {

// Calls write(temporary_path); on success renames the temporary file to path.
void writeFileAtomically(const std::string &path,
                         const std::function<void(const std::string &)> &write);

void writeTextAtomically(const std::string &path, const std::string &text);

}  // namespace lightopt
