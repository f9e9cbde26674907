#pragma once
// The last step of every mesh importer: packing the influences a file lists and validating the mesh, with
// the skinning module's messages ("mesh \"NAME\": ...") prefixed by the file they came from.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "marionette/skinning/skinned_mesh.hpp"

namespace marionette {

// set_influences, then validate_skinned_mesh. Their warnings go to `warnings` as "FILE: mesh ...: warning:
// ..."; their problem is thrown as InputError "FILE: mesh ...".
void finish_imported_mesh(SkinnedMesh& mesh, std::span<const std::vector<Influence>> influences, std::string_view file,
                          std::vector<std::string>& warnings);

}  // namespace marionette
