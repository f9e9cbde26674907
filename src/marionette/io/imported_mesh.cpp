#include "marionette/io/imported_mesh.hpp"

#include <fmt/format.h>

#include "marionette/io/input_error.hpp"

namespace marionette {

void finish_imported_mesh(SkinnedMesh& mesh, std::span<const std::vector<Influence>> influences, std::string_view file,
                          std::vector<std::string>& warnings) {
  std::vector<std::string> own;
  MeshProblem problem = set_influences(mesh, influences, own);
  if (!problem) problem = validate_skinned_mesh(mesh, own);
  if (problem) throw InputError(fmt::format("{}: {}", file, *problem));
  for (const std::string& w : own) warnings.push_back(fmt::format("{}: {}", file, w));
}

}  // namespace marionette
