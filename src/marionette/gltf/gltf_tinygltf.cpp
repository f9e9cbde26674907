// The one translation unit that compiles tinygltf's implementation (Debian ships it as a header and as a
// shared library built without draco; compiling it here keeps it under the project's sanitizers).
#define TINYGLTF_IMPLEMENTATION
#include "marionette/gltf/gltf_tinygltf.hpp"
