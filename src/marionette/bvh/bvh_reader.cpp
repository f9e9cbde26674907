#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "marionette/animation/limits.hpp"
#include "marionette/bvh/bvh.hpp"
#include "marionette/bvh/bvh_motion.hpp"
#include "marionette/io/file.hpp"
#include "marionette/io/number.hpp"
#include "marionette/io/text_cursor.hpp"
#include "marionette/io/unique_names.hpp"

namespace marionette {
namespace {

constexpr std::string_view kChannelList =
    "a channel name (Xposition, Yposition, Zposition, Xrotation, "
    "Yrotation or Zrotation)";

class BvhParser {
 public:
  BvhParser(std::string_view text, std::string_view file) : in_(text, file) {}

  BvhFile parse() {
    expect_word("HIERARCHY");
    parse_hierarchy();
    build_skeleton();
    parse_motion();
    return std::move(out_);
  }

 private:
  // An open joint while its body is read: the hierarchy is kept on this explicit stack, never the call
  // stack, so any depth that fits in memory parses.
  struct OpenJoint {
    int index;
    int children = 0;
    int end_sites = 0;
  };
  // A joint as the hierarchy lists it, before it is known whether it is one: a childless "JOINT Site" without
  // channels turns out to be a bone tip when it closes.
  struct ParsedJoint {
    Joint joint;
    std::vector<Channel> channels;
  };

  void expect_word(std::string_view expected) {
    if (in_.peek_word() != expected) in_.fail_expected(fmt::format("\"{}\"", expected));
    in_.word();
  }

  std::string joint_name(bool& brace_on_same_line) {
    in_.skip_blanks();
    const TextLocation at = in_.location();
    std::string_view name = in_.rest_of_line();
    brace_on_same_line = false;
    if (!name.empty() && name.back() == '{') {
      brace_on_same_line = true;
      name.remove_suffix(1);
      while (!name.empty() && TextCursor::is_blank(name.back())) name.remove_suffix(1);
    }
    if (name.empty())
      in_.fail(at, "a joint name", brace_on_same_line ? "\"{\"" : in_.at_end() ? "end of file" : "end of line");
    std::string unique = names_.take(name);
    if (unique != name)
      out_.warnings.push_back(in_.warning(at, fmt::format("joint name \"{}\" repeats; renamed \"{}\"", name, unique)));
    return unique;
  }

  Eigen::Vector3d offset() {
    expect_word("OFFSET");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = in_.number("an OFFSET coordinate");
    return v;
  }

  std::vector<Channel> channels() {
    std::vector<Channel> result;
    if (in_.peek_word() != "CHANNELS") return result;
    in_.word();
    const auto count = static_cast<int>(in_.integer("a channel count from 0 to 6", 0, 6));
    for (int i = 0; i < count; ++i) {
      in_.skip_whitespace();
      const TextLocation at = in_.location();
      const std::string_view name = in_.word();
      const std::optional<Channel> c = parse_channel(name);
      if (!c) in_.fail(at, kChannelList, name.empty() ? "end of file" : TextCursor::quote(name));
      if (!is_rotation(*c) && std::find(result.begin(), result.end(), *c) != result.end())
        in_.fail(at, "a channel not already listed", TextCursor::quote(name));
      result.push_back(*c);
    }
    return result;
  }

  void open_joint(int parent) {
    bool brace = false;
    Joint joint;
    joint.name = joint_name(brace);
    joint.parent = parent;
    if (!brace) expect_word("{");
    joint.offset = offset();
    std::vector<Channel> listed = channels();
    stack_.push_back({static_cast<int>(joints_.size())});
    joints_.push_back({std::move(joint), std::move(listed)});
  }

  void end_site(int parent) {
    in_.skip_blanks();
    if (in_.peek_word() != "Site") in_.fail_expected("\"Site\" after \"End\"");
    in_.word();
    expect_word("{");
    EndSite site{parent, offset()};
    if (in_.peek_word() == "CHANNELS") {
      in_.word();
      in_.integer("no channels (\"CHANNELS 0\") in an End Site", 0, 0);
    }
    expect_word("}");
    end_sites_.push_back(site);
  }

  void close_joint() {
    const OpenJoint done = stack_.back();
    stack_.pop_back();
    const ParsedJoint& parsed = joints_[static_cast<std::size_t>(done.index)];
    const Joint& joint = parsed.joint;
    // A root named Site stays a joint: an End Site needs a parent. Being childless, it is the last joint.
    if (joint.name == "Site" && joint.parent >= 0 && parsed.channels.empty() && done.children == 0 &&
        done.end_sites == 0) {
      const EndSite site{joint.parent, joint.offset};
      names_.release(joint.name);
      joints_.pop_back();
      end_sites_.push_back(site);
      if (!stack_.empty()) {
        --stack_.back().children;
        ++stack_.back().end_sites;
      }
    }
  }

  void parse_hierarchy() {
    for (;;) {
      const std::string_view w = in_.peek_word();
      if (w == "ROOT" || w == "JOINT") {
        in_.word();
        open_joint(-1);
        parse_joint_body();
      } else if (w == "MOTION" && !joints_.empty()) {
        in_.word();
        return;
      } else {
        in_.fail_expected(!joints_.empty() ? "\"ROOT\" or \"MOTION\"" : "\"ROOT\"");
      }
    }
  }

  // The skeleton and the motion's channel layout from the joints and end sites parsed.
  void build_skeleton() {
    for (ParsedJoint& parsed : joints_) {
      out_.skeleton.add_joint(std::move(parsed.joint));
      out_.motion.layout.add_joint(std::move(parsed.channels));
    }
    for (const EndSite& site : end_sites_) out_.skeleton.add_end_site(site);
    joints_.clear();
    end_sites_.clear();
  }

  void parse_joint_body() {
    while (!stack_.empty()) {
      const std::string_view w = in_.peek_word();
      if (w == "JOINT") {
        in_.word();
        ++stack_.back().children;
        open_joint(stack_.back().index);
      } else if (w == "End") {
        in_.word();
        ++stack_.back().end_sites;
        end_site(stack_.back().index);
      } else if (w == "}") {
        in_.word();
        close_joint();
      } else {
        in_.fail_expected("\"JOINT\", \"End Site\" or \"}\"");
      }
    }
  }

  // The value of "Frames:" or "Frame Time:" must be on the keyword's line: otherwise a missing one would be
  // taken from the next line (the first motion value).
  void expect_value_on_this_line(std::string_view what) {
    in_.skip_blanks();
    if (in_.at_line_end()) in_.fail(in_.location(), what, in_.describe_next());
  }

  void parse_motion() {
    const std::string expected_frames = fmt::format("a frame count (a whole number from 0 to {})", kMaxFrames);
    expect_word("Frames:");
    expect_value_on_this_line(expected_frames);
    const TextLocation frames_at = in_.location();
    const std::string_view frames_token = in_.peek_word();
    const long long frames = in_.integer(expected_frames, 0, kMaxFrames);
    expect_word("Frame");
    expect_word("Time:");
    expect_value_on_this_line("a frame time in seconds");
    const TextLocation time_at = in_.location();
    const std::string_view time_token = in_.peek_word();
    const double frame_time = in_.number("a frame time in seconds");
    if (!(frame_time > 0.0)) in_.fail(time_at, "a positive frame time", TextCursor::quote(time_token));
    // Later code divides by the frame time and multiplies it by the frame count.
    if (!std::isfinite(1.0 / frame_time) || !std::isfinite(frame_time * static_cast<double>(std::max(frames - 1, 0LL))))
      in_.fail(time_at, "a frame time with a finite frame rate and duration", TextCursor::quote(time_token));
    in_.skip_blanks();
    if (!in_.at_line_end()) in_.fail_expected("end of line after the frame time");

    ChannelClip& clip = out_.motion;
    clip.frame_time = frame_time;
    clip.frame_count = static_cast<int>(frames);
    const auto width = static_cast<std::size_t>(clip.channel_count());
    if (width == 0) {
      // Rows without channels are empty lines (as the writer writes them), so only the lines that follow can
      // back the count: a header must not declare billions of frames that later code allocates for.
      long long lines = 1;
      const std::string_view rest(in_.data() + in_.offset(), in_.remaining());
      for (std::size_t i = 0; i < rest.size(); ++i)
        lines += rest[i] == '\n' || (rest[i] == '\r' && (i + 1 == rest.size() || rest[i + 1] != '\n'));
      if (frames > lines)
        in_.fail(frames_at,
                 fmt::format("a frame count of at most {} for a skeleton without channels (one line per frame)", lines),
                 TextCursor::quote(frames_token));
      in_.skip_whitespace();
      if (!in_.at_end()) in_.fail_expected("end of file (the skeleton has no channels)");
      return;
    }
    read_rows(static_cast<int>(frames), width);
  }

  // The motion rows: the non-blank lines. The fast path (bvh_motion) reads well-formed rows; when it declines,
  // the rows are read again one by one to say what is wrong and where, or to accept what only this path reads
  // (a leading '+'). Locations are found from byte offsets only when a message is needed.
  void read_rows(int frames, std::size_t width) {
    const std::size_t base = in_.offset();
    const std::string_view block(in_.data() + base, in_.remaining());
    bvh_motion::Rows rows;
    const std::size_t after = bvh_motion::find_rows(block, static_cast<std::size_t>(frames), rows);
    const std::size_t found = rows.begin.size();
    std::vector<double>& values = out_.motion.values;
    // Each value takes at least two bytes: rows that claim more than the text holds go straight to the careful
    // path, which fails on the first short row before allocating for the rest.
    const bool plausible = found * width <= block.size() / 2 + width;
    if (plausible) values.resize(found * width);
    if (!plausible || !bvh_motion::parse_rows(block, rows, width, values.data())) {
      values.clear();
      for (std::size_t r = 0; r < found; ++r) read_row(block, base, rows.begin[r], rows.end[r], r, width);
    }
    if (found < static_cast<std::size_t>(frames))
      in_.fail(in_.location_at(base + block.size()), fmt::format("{} motion rows (\"Frames: {}\")", frames, frames),
               fmt::format("end of file after {} row{}", found, found == 1 ? "" : "s"));
    warn_about_extra_rows(block, base, after, frames);
  }

  // One row, with a message for anything wrong in it.
  void read_row(std::string_view block, std::size_t base, std::size_t begin, std::size_t end, std::size_t row,
                std::size_t width) {
    const auto fail_at = [&](std::size_t offset, std::string_view expected, std::string_view found) {
      in_.fail(in_.location_at(base + offset), expected, found);
    };
    const char* const text = block.data();
    const char* const text_end = text + block.size();
    std::size_t p = begin;
    for (std::size_t c = 0; c < width; ++c) {
      while (p < end && TextCursor::is_blank(text[p])) ++p;
      if (p == end)
        fail_at(end, fmt::format("{} values in motion row {}", width, row + 1),
                fmt::format("{} value{}", c, c == 1 ? "" : "s"));
      const char* digits = text + p;
      if (*digits == '+' && digits + 1 < text_end && digits[1] != '-') ++digits;
      double v = 0.0;
      const char* const stop = parse_number(digits, text_end, v);
      if (stop == nullptr || (stop < text + end && !TextCursor::is_blank(*stop)) || !std::isfinite(v))
        fail_at(p, "a number", TextCursor::quote(token_at(block, p)));
      out_.motion.values.push_back(v);
      p = static_cast<std::size_t>(stop - text);
    }
    while (p < end && TextCursor::is_blank(text[p])) ++p;
    if (p != end)
      fail_at(p, fmt::format("end of motion row {} after {} values", row + 1, width),
              TextCursor::quote(token_at(block, p)));
  }

  // Rows after the declared frames are ignored, with a warning that counts them.
  void warn_about_extra_rows(std::string_view block, std::size_t base, std::size_t from, int frames) {
    TextCursor rest(block.substr(from), in_.file());
    rest.skip_whitespace();
    if (rest.at_end()) return;
    const std::size_t first = from + rest.offset();
    long long extra = 0;
    while (!rest.at_end()) {
      rest.rest_of_line();
      ++extra;
      rest.skip_whitespace();
    }
    out_.warnings.push_back(in_.warning(in_.location_at(base + first),
                                        fmt::format("{} motion row{} after the {} declared by \"Frames:\" ignored",
                                                    extra, extra == 1 ? "" : "s", frames)));
  }

  static std::string_view token_at(std::string_view block, std::size_t offset) {
    std::size_t end = offset;
    while (end < block.size() && !TextCursor::is_space(block[end])) ++end;
    return block.substr(offset, end - offset);
  }

  TextCursor in_;
  BvhFile out_;
  UniqueNames names_;
  std::vector<OpenJoint> stack_;
  std::vector<ParsedJoint> joints_;  // until build_skeleton
  std::vector<EndSite> end_sites_;
};

}  // namespace

BvhFile parse_bvh(std::string_view text, std::string_view file) {
  // Windows editors write a UTF-8 byte-order mark; it carries nothing here.
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  return BvhParser(text, file).parse();
}

BvhFile read_bvh(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  return parse_bvh(text, path.string());
}

}  // namespace marionette
