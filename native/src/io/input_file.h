// Reading a scene file or an external buffer whole. Only a regular file is
// opened: a directory would pass for a file of its size and a FIFO would
// block the read forever.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lightopt {

// Reads path into out; returns "" on success, else why not (without the path,
// which the caller's message names).
std::string readInputFile(const std::string &path, uint64_t max_bytes, std::vector<unsigned char> &out);

}  // namespace lightopt
