// tinygltf is header-only upstream; its code is compiled here, once.
#define TINYGLTF_IMPLEMENTATION
#include "io/gltf_document.h"
