#include "io/confined_files.h"

#include <filesystem>

#include "io/input_file.h"
#include "io/input_limits.h"

namespace lightopt {

namespace fs = std::filesystem;

ConfinedFolder::ConfinedFolder(const std::string &folder) {
    std::error_code error;
    const fs::path canonical = fs::canonical(folder.empty() ? "." : folder, error);
    folder_ = (error ? fs::path(folder) : canonical).string();
    if (folder_.empty() || folder_.back() != '/') folder_ += '/';
}

tinygltf::FsCallbacks ConfinedFolder::callbacks() {
    return {&ConfinedFolder::exists, &tinygltf::ExpandFilePath, &ConfinedFolder::read, &tinygltf::WriteWholeFile,
            this};
}

// tinygltf tries the folder joined with the URI first, then "./" joined with
// it: only the first is ours. Saying it exists lets read() give the reason
// it cannot be read rather than tinygltf's "File not found".
bool ConfinedFolder::exists(const std::string &path, void *self) {
    const auto &folder = static_cast<const ConfinedFolder *>(self)->folder_;
    return path.compare(0, folder.size(), folder) == 0;
}

// Empty when path lies inside the folder, else why not.
std::string ConfinedFolder::whyNot(const std::string &path) const {
    std::error_code error;
    const fs::path resolved = fs::weakly_canonical(path, error);
    if (error) return std::string("cannot resolve the path: ") + error.message();
    if (resolved.string().compare(0, folder_.size(), folder_) != 0)
        return "the file is outside the scene's folder " + folder_ + " (lightopt reads buffers from there only)";
    return "";
}

bool ConfinedFolder::read(std::vector<unsigned char> *out, std::string *error, const std::string &path,
                          void *self) {
    std::string refusal = static_cast<const ConfinedFolder *>(self)->whyNot(path);
    if (refusal.empty()) refusal = readInputFile(path, kMaxInputFileBytes, *out);
    if (!refusal.empty() && error) *error += refusal;
    return refusal.empty();
}

}  // namespace lightopt
