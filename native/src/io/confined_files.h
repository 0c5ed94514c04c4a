// The files a glTF's buffer URIs may name: regular files inside the scene's
// own folder (after resolving "..", symlinks and percent-escapes), nothing
// else. Neither the current directory nor an absolute path is searched; a
// FIFO, a device or a directory is refused before it is opened (a FIFO would
// block the read forever).
#pragma once

#include <string>

#include "io/gltf_document.h"

namespace lightopt {

class ConfinedFolder {
public:
    // folder: the directory of the .gltf or .glb file.
    explicit ConfinedFolder(const std::string &folder);
    // tinygltf's file callbacks, reading through this object (which must
    // outlive the load).
    tinygltf::FsCallbacks callbacks();
    const std::string &folder() const { return folder_; }

private:
    static bool exists(const std::string &path, void *self);
    static bool read(std::vector<unsigned char> *out, std::string *error, const std::string &path, void *self);
    std::string whyNot(const std::string &path) const;

    std::string folder_;  // canonical, with a trailing '/'
};

}  // namespace lightopt
