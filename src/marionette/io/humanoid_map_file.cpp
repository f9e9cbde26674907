#include "marionette/io/humanoid_map_file.hpp"

#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/io/json_input.hpp"
#include "marionette/io/text_cursor.hpp"

namespace marionette {
namespace {

using json = nlohmann::json;

// Where each string token (keys and values) starts and ends, in document order, in text that parses: the
// order in which the SAX reader below meets them, so that its errors can name a line and column.
struct StringToken {
  std::size_t begin = 0, end = 0;  // the opening quote; just past the closing one
};
std::vector<StringToken> string_tokens(std::string_view text) {
  std::vector<StringToken> tokens;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '"') continue;
    StringToken token{i, i};
    for (++i; i < text.size() && text[i] != '"'; ++i)
      if (text[i] == '\\') ++i;
    token.end = i + 1;
    tokens.push_back(token);
  }
  return tokens;
}

std::string all_role_names() {
  std::vector<std::string_view> names;
  for (int r = 0; r < kHumanoidRoleCount; ++r) names.push_back(humanoid_role_name(static_cast<HumanoidRole>(r)));
  return fmt::format("{}", fmt::join(names, ", "));
}

// Reads {"roles": {ROLE: NAME | [NAME, ...] | null}} as nlohmann meets it, tracking where it is in the text.
class MapReader : public nlohmann::json_sax<json> {
 public:
  MapReader(const Skeleton& skeleton, std::string_view text, std::string_view file)
      : skeleton_(skeleton),
        text_(text),
        cursor_(text, file),
        tokens_(string_tokens(text)),
        role_of_joint_(static_cast<std::size_t>(skeleton.joint_count()), -1) {}

  HumanoidMap map;

  bool null() override { return scalar(json()); }
  bool boolean(bool value) override { return scalar(json(value)); }
  bool number_integer(number_integer_t value) override { return scalar(json(value)); }
  bool number_unsigned(number_unsigned_t value) override { return scalar(json(value)); }
  bool number_float(number_float_t value, const string_t&) override { return scalar(json(value)); }
  bool binary(binary_t&) override { return scalar(json()); }
  bool string(string_t& value) override {
    const StringToken token = next_token();
    array_opened_ = false;
    if (level_ == Level::Other) return skipped_value();
    if (level_ == Level::Role || level_ == Level::Chain) {
      add_joint(value, token);
      return true;
    }
    fail_at(token.begin, expected_here(), fmt::format("the string {}", quoted(token)));
  }
  bool key(string_t& name) override {
    const StringToken token = next_token();
    if (level_ == Level::Other) return true;
    if (level_ == Level::Root) {
      level_ = name == "roles" ? Level::RootKey : Level::Other;
      return true;
    }
    const std::optional<HumanoidRole> role = parse_humanoid_role(name);
    if (!role) fail_at(token.begin, fmt::format("a role ({})", all_role_names()), quoted(token));
    if (seen_[static_cast<int>(*role)]) fail_at(token.begin, "a role not given before", quoted(token));
    seen_[static_cast<int>(*role)] = true;
    role_ = *role;
    level_ = Level::Role;
    return true;
  }
  bool start_object(std::size_t) override {
    if (level_ == Level::Other)
      ++other_depth_;
    else if (level_ == Level::Document)
      level_ = Level::Root;
    else if (level_ == Level::RootKey)
      level_ = Level::Roles;
    else
      fail_at(value_start(), expected_here(), "an object");
    return true;
  }
  bool end_object() override {
    if (level_ == Level::Other) return skipped_end();
    level_ = level_ == Level::Roles ? Level::Root : Level::Done;
    return true;
  }
  bool start_array(std::size_t) override {
    if (level_ == Level::Other) return ++other_depth_, true;
    if (level_ != Level::Role || !is_chain_role(role_)) fail_at(value_start(), expected_here(), "an array");
    level_ = Level::Chain;
    array_opened_ = true;
    return true;
  }
  bool end_array() override {
    if (level_ == Level::Other) return skipped_end();
    level_ = Level::Roles;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;  // parse_json_text has already read the text: it parses
  }

 private:
  // Other: the value of a top-level field other than "roles" (what info --humanoid --json adds), skipped.
  enum class Level { Document, Root, RootKey, Roles, Role, Chain, Other, Done };

  bool skipped_value() {
    if (other_depth_ == 0) level_ = Level::Root;
    return true;
  }
  bool skipped_end() {
    --other_depth_;
    return skipped_value();
  }
  bool scalar(const json& value) {
    if (level_ == Level::Other) return skipped_value();
    if (level_ == Level::Role && value.is_null()) {  // explicitly unmapped
      level_ = Level::Roles;
      return true;
    }
    fail_at(value_start(), expected_here(), describe_json(value));
  }
  void add_joint(const std::string& text, const StringToken& token) {
    const std::optional<std::string> name = unescape_bytes(text);
    const std::optional<int> joint = name ? skeleton_.find(*name) : std::nullopt;
    if (!joint) fail_at(token.begin, "the name of a joint of the skeleton", quoted(token));
    int& owner = role_of_joint_[static_cast<std::size_t>(*joint)];
    if (owner >= 0)
      fail_at(token.begin,
              fmt::format("a joint in no other role (it is {})", humanoid_role_name(static_cast<HumanoidRole>(owner))),
              quoted(token));
    owner = static_cast<int>(role_);
    map.roles[static_cast<int>(role_)].push_back(*joint);
    if (level_ == Level::Role) level_ = Level::Roles;
  }
  std::string expected_here() const {
    switch (level_) {
      case Level::Document: return "an object {\"roles\": {...}}";
      case Level::RootKey: return "an object of roles";
      case Level::Role:
        return is_chain_role(role_) ? "a joint name, an array of joint names or null" : "a joint name or null";
      case Level::Chain: return "a joint name";
      default: return "the end of the file";
    }
  }
  StringToken next_token() { return last_ = tokens_[next_++]; }
  // A value that is not a string starts after the last string token and the punctuation that follows it
  // (the bracket of the array it is first in included).
  std::size_t value_start() const {
    std::size_t i = next_ == 0 ? 0 : last_.end;
    bool bracket = level_ == Level::Chain && array_opened_;
    while (i < text_.size() &&
           (TextCursor::is_space(text_[i]) || text_[i] == ':' || text_[i] == ',' || (bracket && text_[i] == '['))) {
      if (text_[i] == '[') bracket = false;
      ++i;
    }
    return i;
  }
  std::string quoted(const StringToken& token) const {
    std::string_view shown = text_.substr(token.begin, token.end - token.begin);
    return shown.size() > 40 ? fmt::format("{}...\"", shown.substr(0, 36)) : std::string(shown);
  }
  [[noreturn]] void fail_at(std::size_t offset, std::string_view expected, std::string_view found) const {
    cursor_.fail(cursor_.location_at(offset), expected, found);
  }

  const Skeleton& skeleton_;
  std::string_view text_;
  TextCursor cursor_;
  std::vector<StringToken> tokens_;
  std::size_t next_ = 0;
  StringToken last_;
  std::vector<int> role_of_joint_;
  std::array<bool, kHumanoidRoleCount> seen_{};
  Level level_ = Level::Document;
  bool array_opened_ = false;  // no element of the current chain read yet
  int other_depth_ = 0;        // arrays and objects open inside a skipped field
  HumanoidRole role_ = HumanoidRole::Hips;
};

}  // namespace

std::string format_humanoid_map(const Skeleton& skeleton, const HumanoidMap& map) {
  nlohmann::ordered_json roles = nlohmann::ordered_json::object();
  for (int r = 0; r < kHumanoidRoleCount; ++r) {
    const HumanoidRole role = static_cast<HumanoidRole>(r);
    if (map.roles[r].empty()) continue;
    std::vector<std::string> names;
    for (int j : map.roles[r]) names.push_back(escape_bytes(skeleton.joint(j).name));
    const std::string key(humanoid_role_name(role));
    if (is_chain_role(role))
      roles[key] = names;
    else
      roles[key] = names.front();
  }
  const nlohmann::ordered_json out = {{"roles", roles}};
  return out.dump(2) + "\n";
}

HumanoidMap parse_humanoid_map(const Skeleton& skeleton, std::string_view text, std::string_view file) {
  const std::string name(file);
  parse_json_text(text, name);  // syntax and nesting, with their own messages
  MapReader reader(skeleton, text, file);
  json::sax_parse(text, &reader);
  return std::move(reader.map);
}

HumanoidMap read_humanoid_map(const Skeleton& skeleton, const std::filesystem::path& path) {
  return parse_humanoid_map(skeleton, read_file(path, std::size_t{1} << 20), path.string());
}

void write_humanoid_map(const std::filesystem::path& path, const Skeleton& skeleton, const HumanoidMap& map) {
  write_file_atomically(path, format_humanoid_map(skeleton, map));
}

std::filesystem::path humanoid_map_path(std::string_view character_source) {
  return character_settings_path(character_source, ".humanoid.json");
}

MappedHumanoid map_humanoid(const Skeleton& skeleton, const Clip* clip, std::optional<double> time,
                            const std::filesystem::path& map_file, std::string_view name) {
  MappedHumanoid out{find_humanoid_reference(skeleton, clip, time), {}};
  out.map = map_file.empty() ? out.reference.detection.map : read_humanoid_map(skeleton, map_file);
  std::vector<std::string_view> missing;
  for (HumanoidRole role : out.map.missing_core_roles()) missing.push_back(humanoid_role_name(role));
  if (missing.empty()) return out;
  std::string why;
  for (const std::string& note : out.reference.detection.notes) why += fmt::format("; {}", note);
  throw InputError(fmt::format("{}: expected a humanoid skeleton, found no {}{}{}",
                               map_file.empty() ? std::string(name) : map_file.string(), fmt::join(missing, ", "),
                               map_file.empty() ? "" : " in the map", why));
}

}  // namespace marionette
