#include "io/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include "error.h"

namespace lightopt {

void writeFileAtomically(const std::string &path,
                         const std::function<void(const std::string &)> &write) {
    std::vector<char> name(path.begin(), path.end());
    const std::string suffix = ".partial-XXXXXX";
    name.insert(name.end(), suffix.begin(), suffix.end());
    name.push_back('\0');
    const int fd = mkstemp(name.data());
    if (fd < 0)
        fail(LO_ERROR_IO, "cannot write '", path, "': ", std::strerror(errno));
    fchmod(fd, 0644);  // mkstemp's 0600 would hide the result from others
    close(fd);
    const std::string temporary(name.data());
    try {
        write(temporary);
    } catch (...) {
        std::remove(temporary.c_str());
        throw;
    }
    if (std::rename(temporary.c_str(), path.c_str()) != 0) {
        const int error = errno;
        std::remove(temporary.c_str());
        fail(LO_ERROR_IO, "cannot write '", path, "': ", std::strerror(error));
    }
}

void writeTextAtomically(const std::string &path, const std::string &text) {
    writeFileAtomically(path, [&](const std::string &temporary) {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        out << text;
        out.flush();
        if (!out) fail(LO_ERROR_IO, "cannot write '", path, "': the write failed");
    });
}

}  // namespace lightopt
