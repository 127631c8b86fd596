// BVH text -> BvhDocument: tokenizer and parser.
//
// Sections: 4. hierarchy  5. motion header  6. frame data  7. public edge
// (1. limits, 2. errors and helpers and 3. the Cursor are in bvh_lexer.h)
//
// The parser is iterative (an explicit stack, never recursion) so a hostile
// file cannot overflow the call stack, and every count read from the header is
// checked against hard limits and against the bytes actually left before
// anything is allocated from it. Frame data is the hot path (the corpus is
// ~530 MB of numbers): it runs on raw pointers with std::from_chars.
//
// This file depends only on bvh.h and its header-only includes (GLM), so the
// fuzzer can build it alone without LibTorch.
#include <sys/stat.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include "bvh/bvh.h"
#include "bvh/bvh_lexer.h"

namespace mofa {
namespace {

using namespace bvh_lexer;

// ---------------------------------------------------------- 4. hierarchy
class Parser {
 public:
  Parser(const std::string& text, BvhDocument* doc) : cur_(text.data(), text.data() + text.size()), doc_(doc) {}

  void run() {
    parse_hierarchy();
    const int64_t frames = parse_motion_header();
    parse_frames(frames);
  }

 private:
  // One open `{ ... }` block: a joint, or the End Site of `joint`.
  struct Block {
    int joint;
    bool end_site;
    bool has_offset = false;
    bool has_channels = false;
    bool has_children = false;
  };

  const std::string& name_of(int joint) const { return doc_->joints[joint].name; }

  std::string_view expect_token(const char* expected) {
    const std::string_view t = cur_.token();
    if (t.empty()) fail(cur_.eof_line(), std::string("unexpected end of file, expected ") + expected);
    return t;
  }

  void parse_hierarchy() {
    std::string_view t = cur_.token();
    if (t.empty()) fail(cur_.eof_line(), "empty file, expected HIERARCHY");
    if (!iequals(t, "HIERARCHY")) fail(cur_.line(), "expected HIERARCHY, found " + quoted(t));
    t = expect_token("ROOT");
    if (!iequals(t, "ROOT")) fail(cur_.line(), "expected ROOT, found " + quoted(t));
    open_joint(-1, "ROOT");

    while (!stack_.empty()) {
      t = cur_.token();
      const int64_t line = cur_.line();
      Block& b = stack_.back();
      const std::string where = (b.end_site ? "End Site of '" : "joint '") + name_of(b.joint) + "'";
      if (t.empty()) fail(cur_.eof_line(), "unexpected end of file inside " + where + ": missing '}'");
      if (iequals(t, "OFFSET")) {
        if (b.has_offset) fail(line, "second OFFSET in " + where);
        b.has_offset = true;
        BvhJoint& j = doc_->joints[b.joint];
        (b.end_site ? j.end_site : j.offset) = read_offset(line);
      } else if (t == "}") {
        if (!b.has_offset) fail(line, where + " has no OFFSET");
        stack_.pop_back();
      } else if (b.end_site) {
        fail(line, "unexpected " + quoted(t) + " in " + where + " (expected OFFSET or '}')");
      } else if (iequals(t, "CHANNELS")) {
        if (b.has_channels) fail(line, "second CHANNELS in " + where);
        if (b.has_children) fail(line, "CHANNELS of " + where + " come after its child joints");
        b.has_channels = true;
        read_channels(b.joint, line);
      } else if (iequals(t, "JOINT")) {
        b.has_children = true;
        open_joint(b.joint, "JOINT");
      } else if (iequals(t, "End")) {
        const int parent = b.joint;
        if (doc_->joints[parent].has_end_site) fail(line, "second End Site in " + where);
        const std::string_view site = cur_.token_on_line();
        if (!iequals(site, "Site"))
          fail(line, "expected 'End Site', found " +
                         (site.empty() ? std::string("'End'") : "'End " + quoted(site).substr(1)));
        open_block(parent, true, "End Site");
        doc_->joints[parent].has_end_site = true;
      } else if (iequals(t, "MOTION")) {
        fail(line, "MOTION inside " + where + ": missing '}'");
      } else if (iequals(t, "ROOT")) {
        fail(line, "ROOT inside " + where + ": missing '}'");
      } else {
        fail(line, "unexpected " + quoted(t) + " in " + where + " (expected OFFSET, CHANNELS, JOINT, End Site or '}')");
      }
    }
  }

  // After ROOT/JOINT: the name (rest of the line) and the opening brace.
  void open_joint(int parent, const char* keyword) {
    const int64_t line = cur_.line();
    std::string_view name = cur_.rest_of_line();
    bool brace = false;
    if (!name.empty() && name.back() == '{') {  // "JOINT Hips {" on one line
      brace = true;
      name.remove_suffix(1);
      while (!name.empty() && is_blank(name.back())) name.remove_suffix(1);
    }
    if (name.empty()) fail(line, std::string(keyword) + " without a name");
    // A brace in a name would open or close a block when the name is written
    // again (the fuzzer found "JOINT Spine{  {").
    if (name.find_first_of("{}") != std::string_view::npos)
      fail(line, std::string(keyword) + " name '" + std::string(name) + "' holds a brace");
    if (name.size() > kMaxNameLength) fail(line, "joint name longer than " + std::to_string(kMaxNameLength) + " bytes");
    if (static_cast<int>(doc_->joints.size()) >= kMaxJoints)
      fail(line, "more than " + std::to_string(kMaxJoints) + " joints: not a plausible skeleton");
    BvhJoint j;
    j.name.assign(name.data(), name.size());
    j.parent = parent;
    j.first_channel = doc_->num_channels;
    doc_->joints.push_back(std::move(j));
    const int index = static_cast<int>(doc_->joints.size()) - 1;
    if (brace) {
      push_block(index, false, line);
    } else {
      open_block(index, false, (std::string(keyword) + " '" + doc_->joints[index].name + "'").c_str());
    }
  }

  void open_block(int joint, bool end_site, const char* what) {
    const std::string_view t = cur_.token();
    if (t.empty()) fail(cur_.eof_line(), std::string("unexpected end of file, expected '{' after ") + what);
    if (t != "{") {
      fail(cur_.line(), std::string("expected '{' after ") + what + ", found " + quoted(t));
    }
    push_block(joint, end_site, cur_.line());
  }

  void push_block(int joint, bool end_site, int64_t line) {
    if (static_cast<int>(stack_.size()) >= kMaxDepth)
      fail(line, "hierarchy nested deeper than " + std::to_string(kMaxDepth) + " levels");
    stack_.push_back(Block{joint, end_site});
  }

  // "OFFSET x y z", all on the OFFSET line.
  Vec3 read_offset(int64_t line) {
    Vec3 v;
    for (int i = 0; i < 3; ++i) {
      const std::string_view t = cur_.token_on_line();
      if (t.empty()) fail(line, "OFFSET needs 3 numbers, found " + std::to_string(i));
      v[i] = parse_number<float>(t, line, "OFFSET value");
    }
    const std::string_view extra = cur_.token_on_line();
    if (!extra.empty()) fail(line, "OFFSET has more than 3 numbers: " + quoted(extra));
    return v;
  }

  // "CHANNELS n name...": n is 0, 3 or 6; 3 are all rotations or all
  // positions, 6 are three of each; no axis twice. Any order.
  void read_channels(int joint, int64_t line) {
    const std::string_view count_token = cur_.token_on_line();
    if (count_token.empty()) fail(line, "CHANNELS needs a count");
    const long count = parse_number<long>(count_token, line, "channel count");
    if (count != 0 && count != 3 && count != 6)
      fail(line, "CHANNELS " + std::string(count_token) + ": a joint has 0, 3 or 6 channels");
    BvhJoint& j = doc_->joints[joint];
    unsigned seen = 0;
    int rotations = 0;
    for (long i = 0; i < count; ++i) {
      const std::string_view t = cur_.token_on_line();
      if (t.empty()) fail(line, "CHANNELS " + std::to_string(count) + " lists only " + std::to_string(i) + " channels");
      const BvhChannel c = channel_from_name(t, line);
      const unsigned bit = 1u << static_cast<unsigned>(c);
      if (seen & bit) fail(line, "channel " + std::string(t) + " appears twice");
      seen |= bit;
      if (c >= BvhChannel::kXrot) ++rotations;
      j.channels.push_back(c);
    }
    const std::string_view extra = cur_.token_on_line();
    if (!extra.empty()) fail(line, "CHANNELS " + std::to_string(count) + " lists more channels: " + quoted(extra));
    if (count == 3 && rotations != 0 && rotations != 3) fail(line, "3 channels must be all rotations or all positions");
    if (count == 6 && rotations != 3) fail(line, "6 channels must be 3 positions and 3 rotations");
    j.first_channel = doc_->num_channels;
    doc_->num_channels += static_cast<int>(count);
  }

  static BvhChannel channel_from_name(std::string_view t, int64_t line) {
    static constexpr std::pair<const char*, BvhChannel> kNames[] = {
        {"Xposition", BvhChannel::kXpos}, {"Yposition", BvhChannel::kYpos}, {"Zposition", BvhChannel::kZpos},
        {"Xrotation", BvhChannel::kXrot}, {"Yrotation", BvhChannel::kYrot}, {"Zrotation", BvhChannel::kZrot},
    };
    for (const auto& [name, channel] : kNames) {
      if (iequals(t, name)) return channel;
    }
    fail(line, "unknown channel " + quoted(t) + " (expected Xposition..Zrotation)");
  }

  // ------------------------------------------------------ 5. motion header
  // "MOTION", "Frames: N", "Frame Time: T". Returns N once it is known to fit
  // the bytes that follow.
  int64_t parse_motion_header() {
    std::string_view t = cur_.token();
    if (t.empty()) fail(cur_.eof_line(), "unexpected end of file, expected MOTION");
    if (t == "}") fail(cur_.line(), "unbalanced '}': the ROOT is already closed");
    if (iequals(t, "ROOT")) fail(cur_.line(), "a second ROOT: only one root joint is supported");
    if (!iequals(t, "MOTION")) fail(cur_.line(), "expected MOTION, found " + quoted(t));

    t = expect_token("Frames:");
    const int64_t frames_line = cur_.line();
    const std::string_view frames_text = labelled_value(t, "Frames", "Frames:");
    if (frames_text.empty()) fail(frames_line, "Frames: needs a count");
    if (frames_text[0] == '-') fail(frames_line, "Frames: " + std::string(frames_text) + " is negative");
    int64_t frames = 0;
    const auto r = std::from_chars(frames_text.data(), frames_text.data() + frames_text.size(), frames);
    if (r.ec == std::errc::result_out_of_range || (r.ec == std::errc() && frames > kMaxFrames))
      fail(frames_line,
           "Frames: " + std::string(frames_text) + " is absurd (more than " + std::to_string(kMaxFrames) + ")");
    if (r.ec != std::errc() || r.ptr != frames_text.data() + frames_text.size())
      fail(frames_line, "Frames: expected a whole number, found " + quoted(frames_text));
    expect_line_end(frames_line, "Frames");

    t = expect_token("Frame Time:");
    const int64_t time_line = cur_.line();
    if (!iequals(t, "Frame")) fail(time_line, "expected Frame Time:, found " + quoted(t));
    const std::string_view time_text = labelled_value(cur_.token_on_line(), "Time", "Frame Time:");
    if (time_text.empty()) fail(time_line, "Frame Time: needs a value");
    const double frame_time = parse_number<double>(time_text, time_line, "Frame Time");
    if (frame_time <= 0.0) fail(time_line, "Frame Time must be > 0, found " + std::string(time_text));
    if (frame_time < kMinFrameTime || frame_time > kMaxFrameTime)
      fail(time_line, "Frame Time " + std::string(time_text) + " is absurd (expected 1e-6 to 3600 s)");
    expect_line_end(time_line, "Frame Time");
    cur_.skip_break();
    doc_->frame_time = frame_time;

    const int64_t channels = doc_->num_channels;
    if (channels == 0 && frames > 0)
      fail(frames_line, "Frames: " + std::to_string(frames) + " but the hierarchy declares no channels");
    // Each value takes at least one digit and one separator (the last may end
    // the file), so this bounds the allocation by the input's own size.
    const int64_t values = frames * channels;  // <= 1e8 * 6144: no overflow
    const int64_t remaining = cur_.end() - cur_.pos();
    if (values > kMaxValues)
      fail(frames_line, "Frames: " + std::to_string(frames) + " x " + std::to_string(channels) +
                            " channels is absurd (more than " + std::to_string(kMaxValues) + " values)");
    if (values > (remaining + 1) / 2)
      fail(frames_line, "Frames: " + std::to_string(frames) + " needs " + std::to_string(values) + " values but only " +
                            std::to_string(remaining) +
                            " bytes of data follow: the data is truncated or Frames is wrong");
    return frames;
  }

  // "Label: value", "Label:value" or "Label :" forms; `t` is the token that
  // should start with the label.
  std::string_view labelled_value(const std::string_view token, const char* label, const char* expected) {
    const size_t n = std::strlen(label);
    const std::string found = token.empty() ? std::string("the end of the line") : quoted(token);
    if (token.size() < n || !iequals(token.substr(0, n), label))
      fail(cur_.line(), std::string("expected ") + expected + ", found " + found);
    std::string_view t = token.substr(n);
    if (t.empty()) t = cur_.token_on_line();  // "Frames : 10"
    if (t.empty() || t[0] != ':') fail(cur_.line(), std::string("expected ") + expected + ", found " + found);
    t.remove_prefix(1);
    return t.empty() ? cur_.token_on_line() : t;
  }

  void expect_line_end(int64_t line, const char* what) {
    const std::string_view extra = cur_.token_on_line();
    if (!extra.empty()) fail(line, std::string("unexpected ") + quoted(extra) + " after " + what);
  }

  // ------------------------------------------------------- 6. frame data
  // One frame per line, blank lines skipped. The hot loop of the whole
  // loader: raw pointers, no allocation, from_chars.
  void parse_frames(int64_t frames) {
    const int channels = doc_->num_channels;
    doc_->num_frames = static_cast<int>(frames);
    doc_->values.resize(static_cast<size_t>(frames) * static_cast<size_t>(channels));
    float* out = doc_->values.data();
    const char* p = cur_.pos();
    const char* const end = cur_.end();
    int64_t line = cur_.line();

    for (int64_t f = 0; f < frames; ++f) {
      for (;;) {  // skip blank lines
        while (p < end && is_blank(*p)) ++p;
        if (p == end)
          fail(cur_.eof_line(line),
               "unexpected end of file after " + std::to_string(f) + " frames; Frames says " + std::to_string(frames));
        if (*p == '\n') {
          ++p;
          ++line;
        } else if (*p == '\r') {
          ++p;
          if (p < end && *p == '\n') ++p;
          ++line;
        } else {
          break;
        }
      }
      float* row = out + f * channels;
      int count = 0;
      for (;;) {
        const char* start = p;
        if (count == channels) {
          fail(line, "frame " + std::to_string(f + 1) + " has " + std::to_string(count_values(p, end) + count) +
                         " values, expected " + std::to_string(channels));
        }
        if (*p == '+' && p + 1 < end && p[1] != '-' && p[1] != '+') ++p;
        float v;
        const auto r = std::from_chars(p, end, v);
        if (r.ec != std::errc() || (r.ptr < end && !is_separator(*r.ptr))) {
          if (is_control(*start)) {
            cur_.jump(start, line);
            cur_.binary_error();
          }
          fail(line, r.ec == std::errc::result_out_of_range ? "value " + quoted(start, end) + " is out of range"
                                                            : "expected a number, found " + quoted(start, end));
        }
        if (!std::isfinite(v)) fail(line, "value is NaN or infinite: " + quoted(start, end));
        row[count++] = v;
        p = r.ptr;
        while (p < end && is_blank(*p)) ++p;
        if (p == end || is_break(*p)) break;
      }
      if (count != channels) {
        fail(p == end ? cur_.eof_line(line) : line, "frame " + std::to_string(f + 1) + " has " + std::to_string(count) +
                                                        " values, expected " + std::to_string(channels) +
                                                        (p == end ? " (truncated file?)" : ""));
      }
    }
    // Only blank space may follow the last frame.
    for (; p < end; ++p) {
      if (*p == '\n' || (*p == '\r' && !(p + 1 < end && p[1] == '\n'))) {
        ++line;
      } else if (!is_separator(*p)) {
        fail(line, "more data after frame " + std::to_string(frames) + "; Frames says " + std::to_string(frames));
      }
    }
  }

  // Tokens left on the line from p, for the "too many values" message.
  static int count_values(const char* p, const char* end) {
    int n = 0;
    while (p < end && !is_break(*p)) {
      while (p < end && is_blank(*p)) ++p;
      if (p == end || is_break(*p)) break;
      ++n;
      while (p < end && !is_separator(*p)) ++p;
    }
    return n;
  }

  Cursor cur_;
  BvhDocument* doc_;
  std::vector<Block> stack_;
};

}  // namespace

// ------------------------------------------------------------ 7. public edge
bool parse_bvh(const std::string& text, const std::string& filename, BvhDocument* out, std::string* error) {
  try {
    BvhDocument doc;
    Parser(text, &doc).run();
    *out = std::move(doc);
    return true;
  } catch (const ParseError& e) {
    if (error) *error = filename + ":" + std::to_string(e.line) + ": " + e.message;
  } catch (const std::bad_alloc&) {
    if (error) *error = filename + ":0: out of memory";
  } catch (const std::exception& e) {
    if (error) *error = filename + ":0: " + e.what();
  }
  return false;
}

bool read_bvh_file(const std::string& path, BvhDocument* out, std::string* error) {
  auto fail_io = [&](const std::string& what) {
    if (error) *error = path + ":0: " + what;
    return false;
  };
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) return fail_io(std::string("cannot open: ") + std::strerror(errno));
  // A directory opens fine on Linux; fstat tells it from a file.
  struct stat info;
  if (fstat(fileno(file.get()), &info) != 0) return fail_io(std::string("cannot read: ") + std::strerror(errno));
  if (!S_ISREG(info.st_mode)) return fail_io("not a regular file");
  const auto size = static_cast<unsigned long long>(info.st_size);
  if (size > kMaxFileBytes) return fail_io("file larger than 4 GiB: not a BVH clip");
  std::string text;
  try {
    text.resize(static_cast<size_t>(size));
  } catch (const std::bad_alloc&) {
    return fail_io("out of memory");
  }
  if (size > 0 && std::fread(text.data(), 1, text.size(), file.get()) != text.size())
    return fail_io(std::string("cannot read: ") + (std::ferror(file.get()) ? std::strerror(errno) : "file shrank"));
  return parse_bvh(text, path, out, error);
}

}  // namespace mofa
