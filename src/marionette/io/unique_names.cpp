#include "marionette/io/unique_names.hpp"

#include <fmt/format.h>

namespace marionette {

std::string UniqueNames::take(std::string_view name) {
  std::string wanted(name);
  if (taken_.insert(wanted).second) return wanted;
  int& suffix = next_suffix_.try_emplace(wanted, 2).first->second;
  for (;; ++suffix) {
    std::string candidate = fmt::format("{}_{}", wanted, suffix);
    if (taken_.insert(candidate).second) {
      ++suffix;
      return candidate;
    }
  }
}

}  // namespace marionette
