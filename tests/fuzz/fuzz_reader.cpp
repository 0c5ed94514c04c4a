// libFuzzer target: a scene-file reader on arbitrary bytes, and the scene
// built from whatever it accepts. A malformed file must end in
// lightopt::Error, never in a crash, a sanitizer report or a hang.
//
// One source for every reader with a bytes entry point: CMake builds it once
// per reader with LIGHTOPT_FUZZ_READER naming the function (readGltfBytes,
// readBspBytes) and LIGHTOPT_FUZZ_HEADER its header.
#include <cstddef>
#include <cstdint>

#include LIGHTOPT_FUZZ_HEADER
#include "error.h"
#include "io/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    try {
        const lightopt::SceneFile file = lightopt::LIGHTOPT_FUZZ_READER(data, size, "fuzz input");
        lightopt::sceneFromFile(file, "fuzz input");
    } catch (const lightopt::Error &) {
        // A clear error is the right answer to a bad file.
    }
    return 0;
}
