// Refuses JSON nested deeper than kMaxJsonNesting (input_limits.h) before
// tinygltf, whose conversion of nested values recurses, parses it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace lightopt {

// text: a .gltf file or the JSON chunk of a .glb; name: the file in messages.
// Malformed JSON passes: tinygltf's parser reports it.
void checkJsonNesting(const char *text, size_t size, const std::string &name);

// The JSON chunk of a .glb (empty when the header is malformed: tinygltf
// reports that).
std::string_view glbJsonChunk(const uint8_t *data, size_t size);

}  // namespace lightopt
