// Gaits, styles, feature groups and the tags read from clip names.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "marionette/motion_matching/motion_database.hpp"

namespace marionette {

std::string_view gait_name(Gait gait) {
  switch (gait) {
    case Gait::Stand: return "stand";
    case Gait::Walk: return "walk";
    case Gait::Run: return "run";
    case Gait::Dash: return "dash";
    case Gait::Back: return "back";
    case Gait::SideLeft: return "side-left";
    case Gait::SideRight: return "side-right";
  }
  return "stand";
}

std::uint32_t gait_bit(Gait gait) { return 1u << static_cast<int>(gait); }
std::uint32_t style_tag(int style) { return 1u << (kGaitCount + style); }

std::string_view feature_group_name(FeatureGroup group) {
  switch (group) {
    case FeatureGroup::FootPosition: return "foot_position";
    case FeatureGroup::FootVelocity: return "foot_velocity";
    case FeatureGroup::HipsVelocity: return "hips_velocity";
    case FeatureGroup::TrajectoryPosition: return "trajectory_position";
    case FeatureGroup::TrajectoryDirection: return "trajectory_direction";
  }
  return "foot_position";
}

namespace {
constexpr std::array<int, kFeatureGroupCount> kGroupSizes = {6, 6, 3, 6, 6};

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  return s;
}

std::string group_names() {
  std::string out;
  for (int g = 0; g < kFeatureGroupCount; ++g)
    out += (g ? ", " : "") + std::string(feature_group_name(static_cast<FeatureGroup>(g)));
  return out;
}
}  // namespace

FeatureWeights parse_feature_weights(std::string_view text, FeatureWeights base) {
  std::array<bool, kFeatureGroupCount> seen{};
  std::size_t start = 0;
  do {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string_view item = trimmed(text.substr(start, comma - start));
    start = comma + 1;
    const std::size_t equals = item.find('=');
    const std::string_view name = trimmed(item.substr(0, equals));
    int group = 0;
    while (group < kFeatureGroupCount && feature_group_name(static_cast<FeatureGroup>(group)) != name) ++group;
    if (equals == std::string_view::npos || group == kFeatureGroupCount)
      throw std::invalid_argument(
          fmt::format("expected GROUP=VALUE with GROUP one of {}, found \"{}\"", group_names(), item));
    if (seen[group]) throw std::invalid_argument(fmt::format("expected each group once, found {} twice", name));
    seen[group] = true;
    const std::string_view number = trimmed(item.substr(equals + 1));
    double value = NAN;
    const auto [end, error] = std::from_chars(number.data(), number.data() + number.size(), value);
    if (error != std::errc() || end != number.data() + number.size() || !(value >= 0.0 && value <= kMaxFeatureWeight))
      throw std::invalid_argument(
          fmt::format("{}: expected a weight from 0 to {}, found \"{}\"", name, kMaxFeatureWeight, number));
    base.weights[group] = value;
  } while (start <= text.size());
  if (std::all_of(base.weights.begin(), base.weights.end(), [](double w) { return w == 0.0; }))
    throw std::invalid_argument(fmt::format("expected a weight above 0, found all {} at 0", kFeatureGroupCount));
  return base;
}

std::string format_feature_weights(const FeatureWeights& weights) {
  std::string out;
  for (int g = 0; g < kFeatureGroupCount; ++g)
    out += fmt::format("{}{}={}", g ? "," : "", feature_group_name(static_cast<FeatureGroup>(g)), weights.weights[g]);
  return out;
}

int feature_group_size(FeatureGroup group) { return kGroupSizes[static_cast<int>(group)]; }
int feature_group_begin(FeatureGroup group) {
  int begin = 0;
  for (int g = 0; g < static_cast<int>(group); ++g) begin += kGroupSizes[g];
  return begin;
}

const MotionRange& MotionDatabase::range_of(int frame) const {
  const auto it =
      std::upper_bound(ranges.begin(), ranges.end(), frame, [](int f, const MotionRange& r) { return f < r.end; });
  if (it == ranges.end() || frame < it->begin) throw std::out_of_range("range_of: frame outside the database");
  return *it;
}

int MotionDatabase::find_style(std::string_view name) const {
  const auto it = std::find(styles.begin(), styles.end(), name);
  return it == styles.end() ? -1 : static_cast<int>(it - styles.begin());
}

NameTags tags_from_name(std::string_view name) {
  // Words are separated by '_'; a gait word may carry a direction after '-' (walk-back, walk-left).
  std::vector<std::string> words;
  std::string word;
  for (char c : name) {
    if (c == '_' || c == ' ') {
      if (!word.empty()) words.push_back(word);
      word.clear();
    } else {
      word += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
  }
  if (!word.empty()) words.push_back(word);
  NameTags tags;
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string& w = words[i];
    std::optional<Gait> gait;
    if (w == "walk-back" || w == "back" || w == "walk-backward")
      gait = Gait::Back;
    else if (w == "walk-left" || w == "side-left" || w == "strafe-left")
      gait = Gait::SideLeft;
    else if (w == "walk-right" || w == "side-right" || w == "strafe-right")
      gait = Gait::SideRight;
    else if (w == "dash" || w == "sprint")
      gait = Gait::Dash;
    else if (w == "run" || w == "jog")
      gait = Gait::Run;
    else if (w == "walk" || w.starts_with("walk-turn"))
      gait = Gait::Walk;
    else if (w == "idle" || w == "stand")
      gait = Gait::Stand;
    if (!gait) continue;
    tags.gait = gait;
    // The word after the gait names the style unless it is a take number.
    if (i + 1 < words.size() && !std::all_of(words[i + 1].begin(), words[i + 1].end(),
                                             [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
      tags.style = words[i + 1];
    break;
  }
  return tags;
}

}  // namespace marionette
