#pragma once
// tinygltf as the glTF reader uses it, the same in every translation unit that includes it (its class
// layout depends on these macros). Images are never decoded: the reader needs geometry, skins and
// animation only, so neither stb_image nor stb_image_write is compiled in.
#define TINYGLTF_USE_CPP14
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>
