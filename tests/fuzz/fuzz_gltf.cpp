// libFuzzer target: the glTF reader on arbitrary bytes (.glb or .gltf JSON),
// and the scene built from whatever it accepts. A malformed file must end in
// lightopt::Error, never in a crash, a sanitizer report or a hang.
#include <cstddef>
#include <cstdint>

#include "error.h"
#include "io/gltf.h"
#include "scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    try {
        const lightopt::SceneFile file = lightopt::readGltfBytes(data, size, "fuzz input");
        const lightopt::Scene scene(file.arrays());
        (void)scene;
    } catch (const lightopt::Error &) {
        // A clear error is the right answer to a bad file.
    }
    return 0;
}
