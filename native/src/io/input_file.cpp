#include "io/input_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include <sys/stat.h>

namespace lightopt {

std::string readInputFile(const std::string &path, uint64_t max_bytes, std::vector<unsigned char> &out) {
    struct stat info {};
    if (stat(path.c_str(), &info) != 0) return std::strerror(errno);
    if (!S_ISREG(info.st_mode)) return "not a regular file (a directory, a FIFO or a device)";
    if (uint64_t(info.st_size) > max_bytes)
        return std::to_string(info.st_size) + " bytes is more than the " + std::to_string(max_bytes) +
               " this kind of file may have";
    std::ifstream file(path, std::ios::binary);
    if (!file) return std::string("cannot open: ") + std::strerror(errno);
    out.assign(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
    if (file.bad()) return "cannot read the file";
    return "";
}

}  // namespace lightopt
