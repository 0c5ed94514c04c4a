#include "io/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "error.h"

namespace lightopt {

namespace {

[[noreturn]] void failToWrite(const std::string &path, int error) {
    fail(LO_ERROR_IO, "cannot write '", path, "': ", std::strerror(error));
}

// The file that path's bytes replace: path, or what the symlinks at it name.
std::string destination(const std::string &path) {
    std::error_code error;
    const std::filesystem::path resolved = std::filesystem::weakly_canonical(path, error);
    if (error) fail(LO_ERROR_IO, "cannot write '", path, "': ", error.message());
    struct stat info {};
    if (stat(resolved.c_str(), &info) == 0 && !S_ISREG(info.st_mode))
        fail(LO_ERROR_IO, "cannot write '", path,
             "': it is not a regular file (a device, a FIFO or a directory); lightopt replaces regular files only");
    return resolved.string();
}

// Writes all of text to fd and flushes it to disk; returns 0 or errno.
int writeAll(int fd, const std::string &text) {
    for (size_t done = 0; done < text.size();) {
        const ssize_t written = write(fd, text.data() + done, text.size() - done);
        if (written < 0 && errno == EINTR) continue;
        if (written <= 0) return written < 0 ? errno : EIO;
        done += size_t(written);
    }
    return fsync(fd) == 0 ? 0 : errno;
}

}  // namespace

void writeTextAtomically(const std::string &path, const std::string &text) {
    const std::string target = destination(path);
    std::vector<char> name(target.begin(), target.end());
    const std::string suffix = ".partial-XXXXXX";
    name.insert(name.end(), suffix.begin(), suffix.end());
    name.push_back('\0');
    const int fd = mkstemp(name.data());
    if (fd < 0) failToWrite(path, errno);
    fchmod(fd, 0644);  // mkstemp's 0600 would hide the result from others
    int error = writeAll(fd, text);
    if (close(fd) != 0 && error == 0) error = errno;
    if (error == 0 && std::rename(name.data(), target.c_str()) != 0) error = errno;
    if (error != 0) {
        std::remove(name.data());
        failToWrite(path, error);
    }
}

}  // namespace lightopt
