#include "motion/bvh.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

#include "motion/text_file.hpp"

namespace pdtrack {
namespace {

constexpr std::array<std::string_view, 6> channel_names = {"Xposition", "Yposition", "Zposition",
                                                           "Xrotation", "Yrotation", "Zrotation"};
constexpr int max_depth = 1000;
// Larger magnitudes are no motion capture and would overflow later arithmetic.
constexpr double max_abs_value = 1e9;

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

// Quotes a token for a message, shortened so that binary junk stays readable.
std::string quote_token(std::string_view s) {
  std::string out = "'";
  for (size_t i = 0; i < s.size() && i < 40; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    out += (c >= 32 && c < 127) ? static_cast<char>(c) : '?';
  }
  if (s.size() > 40) out += "...";
  return out + "'";
}

// Parses a whole token as a finite double; the message says why not.
bool parse_number(std::string_view tok, double& out, std::string& why) {
  std::string_view t = tok;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);  // from_chars refuses a leading '+'
  const char* end = t.data() + t.size();
  const auto r = std::from_chars(t.data(), end, out);
  if (t.empty() || r.ec == std::errc::invalid_argument || r.ptr != end) {
    why = quote_token(tok) + " is not a number";
    return false;
  }
  if (r.ec == std::errc::result_out_of_range || !std::isfinite(out) || std::abs(out) > max_abs_value) {
    why = quote_token(tok) + " is not a finite number of sensible size";
    return false;
  }
  return true;
}

// Line-based reader: the hierarchy is read token by token, the motion line by line.
class Reader {
 public:
  Reader(std::string_view text, std::string_view source) : text_(text), source_(source) {}

  // "source:line: ", the start of every message about that line.
  std::string where(int line) const { return std::string(source_) + ":" + std::to_string(line) + ": "; }
  [[noreturn]] void fail(int line, const std::string& what) const { throw std::runtime_error(where(line) + what); }
  [[noreturn]] void fail_here(const std::string& what) const { fail(line_, what); }

  // Next token of the hierarchy ('{' and '}' are tokens of their own); empty at the end.
  std::string_view token() {
    skip_space();
    token_line_ = line_;
    if (pos_ >= text_.size()) return {};
    const size_t b = pos_;
    if (text_[pos_] == '{' || text_[pos_] == '}') return text_.substr(pos_++, 1);
    while (pos_ < text_.size() && !is_space(text_[pos_]) && text_[pos_] != '{' && text_[pos_] != '}') ++pos_;
    return text_.substr(b, pos_ - b);
  }
  int token_line() const { return token_line_; }

  // The rest of the current line (after the last token), trimmed; a '{' at its end is left unread.
  std::string_view rest_of_line() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
    size_t e = pos_;
    while (e < text_.size() && text_[e] != '\n' && text_[e] != '\r') ++e;
    size_t end = e;
    while (end > pos_ && is_space(text_[end - 1])) --end;
    if (end > pos_ && text_[end - 1] == '{') {
      --end;
      while (end > pos_ && is_space(text_[end - 1])) --end;
    }
    const std::string_view r = text_.substr(pos_, end - pos_);
    pos_ = end;
    return r;
  }

  // Next line that holds anything but white space; false at the end of the text.
  bool next_line(std::string_view& line, int& number) {
    while (pos_ < text_.size()) {
      size_t e = pos_;
      while (e < text_.size() && text_[e] != '\n' && text_[e] != '\r') ++e;
      std::string_view l = text_.substr(pos_, e - pos_);
      number = line_;
      // One line break: LF, CRLF or a lone CR.
      if (e < text_.size() && text_[e] == '\r') {
        ++e;
        if (e < text_.size() && text_[e] == '\n') ++e;
      } else if (e < text_.size() && text_[e] == '\n') {
        ++e;
      }
      pos_ = e;
      ++line_;
      size_t b = 0;
      while (b < l.size() && is_space(l[b])) ++b;
      if (b < l.size()) {
        line = l.substr(b);
        return true;
      }
    }
    return false;
  }
  // Moves to the start of the next line (after a token-level read of MOTION).
  void finish_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n' && text_[pos_] != '\r') {
      if (!is_space(text_[pos_])) fail_here("unexpected " + quote_token(text_.substr(pos_, 1)) + " after MOTION");
      ++pos_;
    }
    if (pos_ < text_.size() && text_[pos_] == '\r') ++pos_;
    if (pos_ < text_.size() && text_[pos_] == '\n') ++pos_;
    ++line_;
  }
  int line() const { return line_; }

 private:
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      else if (text_[pos_] == '\r' && (pos_ + 1 >= text_.size() || text_[pos_ + 1] != '\n')) ++line_;  // lone CR
      ++pos_;
    }
  }

  std::string_view text_;
  std::string_view source_;
  size_t pos_ = 0;
  int line_ = 1;
  int token_line_ = 1;
};

Vec3 read_offset(Reader& r) {
  Vec3 v;
  const int line = r.token_line();
  for (int k = 0; k < 3; ++k) {
    const std::string_view t = r.token();
    if (t.empty() || r.token_line() != line || t == "{" || t == "}")
      r.fail(line, "expected 3 numbers after OFFSET");
    std::string why;
    if (!parse_number(t, v[k], why)) r.fail(line, "OFFSET: " + why);
  }
  return v;
}

std::vector<BvhChannel> read_channels(Reader& r, const std::string& joint) {
  const int line = r.token_line();
  const std::string_view count_tok = r.token();
  int count = -1;
  const auto res = std::from_chars(count_tok.data(), count_tok.data() + count_tok.size(), count);
  if (count_tok.empty() || r.token_line() != line || res.ptr != count_tok.data() + count_tok.size() ||
      res.ec != std::errc())
    r.fail(line, "expected a channel count after CHANNELS");
  if (count < 0 || count > 6) r.fail(line, "CHANNELS " + std::string(count_tok) + ": expected 0 to 6 channels");
  std::vector<BvhChannel> channels;
  for (int k = 0; k < count; ++k) {
    const std::string_view t = r.token();
    if (t.empty() || r.token_line() != line || t == "{" || t == "}")
      r.fail(line, "CHANNELS " + std::to_string(count) + ": expected " + std::to_string(count) + " channel names, got " +
                       std::to_string(k));
    int found = -1;
    for (int c = 0; c < 6; ++c)
      if (iequals(t, channel_names[static_cast<size_t>(c)])) found = c;
    if (found < 0)
      r.fail(line, "unknown channel " + quote_token(t) +
                       " (expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation)");
    const auto ch = static_cast<BvhChannel>(found);
    for (BvhChannel seen : channels)
      if (seen == ch) r.fail(line, "channel " + quote_token(t) + " appears twice in joint '" + joint + "'");
    channels.push_back(ch);
  }
  return channels;
}

void expect_open_brace(Reader& r, const char* after) {
  const std::string_view t = r.token();
  if (t != "{") r.fail(r.token_line(), std::string("expected '{' after ") + after + (t.empty() ? ", got the end of the file" : ", got " + quote_token(t)));
}

// The hierarchy, iteratively (a deep file cannot overflow the stack).
void parse_hierarchy(Reader& r, BvhDocument& doc) {
  std::string_view t = r.token();
  if (!iequals(t, "HIERARCHY")) r.fail(r.token_line(), "expected 'HIERARCHY' at the start of the file");
  t = r.token();
  if (!iequals(t, "ROOT")) r.fail(r.token_line(), "expected 'ROOT', got " + (t.empty() ? std::string("the end of the file") : quote_token(t)));

  struct Open {
    int joint;      // -1: an End Site
    bool has_offset = false;
    bool has_channels = false;
    bool has_children = false;
  };
  std::vector<Open> stack;
  std::unordered_map<std::string, int> line_of_name;
  int total_channels = 0;

  auto open_joint = [&](int parent, int keyword_line) {
    const std::string name(r.rest_of_line());
    if (name.empty()) r.fail(keyword_line, "expected a joint name");
    // Braces are structure: "ROOT a{{" would name the joint "a{", which no
    // BVH writer can give back (found by fuzz_bvh's round trip).
    if (name.find_first_of("{}") != std::string::npos)
      r.fail(keyword_line, "joint name " + quote_token(name) + " contains a brace");
    if (const auto it = line_of_name.find(name); it != line_of_name.end())
      r.fail(keyword_line, "joint name " + quote_token(name) + " appears twice (first at line " + std::to_string(it->second) + ")");
    if (static_cast<int>(doc.joints.size()) >= bvh_max_joints)
      r.fail(keyword_line, "more than " + std::to_string(bvh_max_joints) + " joints");
    if (static_cast<int>(stack.size()) >= max_depth)
      r.fail(keyword_line, "joints nested deeper than " + std::to_string(max_depth) + " levels");
    line_of_name.emplace(name, keyword_line);
    expect_open_brace(r, ("joint " + quote_token(name)).c_str());
    BvhJoint j;
    j.name = name;
    j.parent = parent;
    doc.joints.push_back(std::move(j));
    stack.push_back({static_cast<int>(doc.joints.size()) - 1});
  };
  open_joint(-1, r.token_line());

  while (!stack.empty()) {
    t = r.token();
    const int line = r.token_line();
    Open& top = stack.back();
    const std::string where = top.joint < 0 ? std::string("End Site") : "joint " + quote_token(doc.joints[static_cast<size_t>(top.joint)].name);
    if (t.empty()) r.fail(line, "unexpected end of file inside " + where + " (missing '}')");
    if (iequals(t, "OFFSET")) {
      if (top.has_offset) r.fail(line, "a second OFFSET in " + where);
      if (top.has_channels || top.has_children) r.fail(line, "OFFSET must come first in " + where);
      const Vec3 v = read_offset(r);
      top.has_offset = true;
      if (top.joint < 0) doc.joints[static_cast<size_t>(stack[stack.size() - 2].joint)].end_sites.push_back(v);
      else doc.joints[static_cast<size_t>(top.joint)].offset = v;
    } else if (iequals(t, "CHANNELS")) {
      if (top.joint < 0) r.fail(line, "an End Site has no CHANNELS");
      if (top.has_channels) r.fail(line, "a second CHANNELS in " + where);
      if (top.has_children) r.fail(line, "CHANNELS must come before the children of " + where);
      auto& joint = doc.joints[static_cast<size_t>(top.joint)];
      joint.channels = read_channels(r, joint.name);
      total_channels += static_cast<int>(joint.channels.size());
      top.has_channels = true;
    } else if (iequals(t, "JOINT") || iequals(t, "End")) {
      if (top.joint < 0) r.fail(line, "an End Site cannot have children");
      if (!top.has_offset) r.fail(line, "expected OFFSET before the children of " + where);
      top.has_children = true;
      if (iequals(t, "JOINT")) {
        open_joint(top.joint, line);
      } else {
        const std::string_view site = r.token();
        if (!iequals(site, "Site") || r.token_line() != line) r.fail(line, "expected 'End Site'");
        expect_open_brace(r, "End Site");
        stack.push_back({-1});
      }
    } else if (t == "}") {
      if (!top.has_offset) r.fail(line, "missing OFFSET in " + where);
      stack.pop_back();
    } else if (iequals(t, "ROOT")) {
      r.fail(line, "a second ROOT inside " + where + " (missing '}'?)");
    } else if (iequals(t, "MOTION")) {
      r.fail(line, "MOTION inside " + where + " (missing '}')");
    } else {
      r.fail(line, "unexpected " + quote_token(t) + " in " + where +
                       " (expected OFFSET, CHANNELS, JOINT, End Site or '}')");
    }
  }
  (void)total_channels;
  t = r.token();
  if (iequals(t, "ROOT")) r.fail(r.token_line(), "a second ROOT: only one skeleton per file is supported");
  if (!iequals(t, "MOTION"))
    r.fail(r.token_line(), "expected 'MOTION' after the hierarchy, got " + (t.empty() ? std::string("the end of the file") : quote_token(t)));
  r.finish_line();
}

// "Key: value" on one line (the key may have a space, as in "Frame Time:").
std::string_view header_value(Reader& r, std::string_view key, int& line) {
  std::string_view l;
  if (!r.next_line(l, line)) r.fail(r.line(), "unexpected end of file: expected '" + std::string(key) + " ...'");
  // Compare the key with runs of white space collapsed ("Frame  Time:").
  size_t i = 0, k = 0;
  while (k < key.size()) {
    if (key[k] == ' ') {
      if (i >= l.size() || !is_space(l[i])) break;
      while (i < l.size() && is_space(l[i])) ++i;
      ++k;
      continue;
    }
    if (i >= l.size()) break;
    char a = l[i], b = key[k];
    if (a >= 'A' && a <= 'Z') a = static_cast<char>(a - 'A' + 'a');
    if (b >= 'A' && b <= 'Z') b = static_cast<char>(b - 'A' + 'a');
    if (a != b) break;
    ++i;
    ++k;
  }
  if (k < key.size()) r.fail(line, "expected '" + std::string(key) + " ...', got " + quote_token(l));
  std::string_view v = l.substr(i);
  while (!v.empty() && is_space(v.front())) v.remove_prefix(1);
  while (!v.empty() && is_space(v.back())) v.remove_suffix(1);
  return v;
}

// One frame's line: exactly the channel count of numbers, appended to values.
void parse_frame_line(Reader& r, std::string_view l, int line, long long f, int per_frame, std::vector<double>& values) {
  std::string why;
  int count = 0;
  size_t i = 0;
  while (true) {
    while (i < l.size() && is_space(l[i])) ++i;
    if (i >= l.size()) break;
    size_t e = i;
    while (e < l.size() && !is_space(l[e])) ++e;
    if (count >= per_frame) {
      // Count them all for the message.
      int extra = 0;
      for (size_t j = i; j < l.size();) {
        while (j < l.size() && is_space(l[j])) ++j;
        if (j >= l.size()) break;
        ++extra;
        while (j < l.size() && !is_space(l[j])) ++j;
      }
      r.fail(line, "frame " + std::to_string(f) + " has " + std::to_string(per_frame + extra) + " values, expected " +
                       std::to_string(per_frame));
    }
    double v = 0;
    if (!parse_number(l.substr(i, e - i), v, why))
      r.fail(line, "frame " + std::to_string(f) + ", value " + std::to_string(count + 1) + ": " + why);
    values.push_back(v);
    ++count;
    i = e;
  }
  if (count != per_frame)
    r.fail(line, "frame " + std::to_string(f) + " has " + std::to_string(count) + " values, expected " +
                     std::to_string(per_frame));
}

void parse_motion(Reader& r, BvhDocument& doc, const BvhReadOptions& options) {
  int frames_line = 0, line = 0;
  const std::string_view frames_tok = header_value(r, "Frames:", frames_line);
  long long frames = -1;
  const auto fr = std::from_chars(frames_tok.data(), frames_tok.data() + frames_tok.size(), frames);
  if (frames_tok.empty() || fr.ptr != frames_tok.data() + frames_tok.size() || fr.ec != std::errc() || frames < 0)
    r.fail(frames_line, "Frames: expected a whole number of frames, got " + quote_token(frames_tok));
  if (frames > bvh_max_frames)
    r.fail(frames_line, "Frames: " + std::to_string(frames) + " is more than the " + std::to_string(bvh_max_frames) +
                            " this importer accepts");
  if (frames < 1) r.fail(frames_line, "Frames: 0: the file has no motion");
  const std::string_view time_tok = header_value(r, "Frame Time:", line);
  std::string why;
  double dt = 0;
  if (!parse_number(time_tok, dt, why)) r.fail(line, "Frame Time: " + why);
  if (!(dt >= 1e-5 && dt <= 10.0))
    r.fail(line, "Frame Time: expected seconds per frame between 1e-05 and 10, got " + std::string(time_tok));
  doc.frame_time_s = dt;

  const int per_frame = doc.channel_count();
  // Reserve only what the text can hold: a lying Frames: line cannot force a huge allocation.
  const auto declared = static_cast<size_t>(frames) * static_cast<size_t>(per_frame);
  doc.values.reserve(std::min(declared, size_t{1} << 24));
  // Strict: exactly `frames` lines. From the data: every line there is.
  const bool from_data = options.frames_from_data;
  std::string_view l;
  long long f = 0;
  for (; from_data || f < frames; ++f) {
    if (!r.next_line(l, line)) {
      if (from_data) break;
      r.fail(r.line(), "the file ends after " + std::to_string(f) + " of the " + std::to_string(frames) +
                           " frames declared (truncated?)");
    }
    if (f >= bvh_max_frames)
      r.fail(line, "more than the " + std::to_string(bvh_max_frames) + " frames this importer accepts");
    parse_frame_line(r, l, line, f, per_frame, doc.values);
  }
  if (!from_data && r.next_line(l, line))
    r.fail(line, "more data after the " + std::to_string(frames) + " frames declared by 'Frames:'");
  if (f == 0) r.fail(r.line(), "the file ends before the first of the " + std::to_string(frames) + " frames declared");
  if (f != frames)
    doc.warnings.push_back(r.where(frames_line) + "'Frames: " + std::to_string(frames) + "' but the data holds " +
                           std::to_string(f) + " frames; read " + std::to_string(f));
  doc.frame_count = static_cast<int>(f);
}

void append_number(std::string& out, double v) {
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), r.ptr);
}

Quat axis_rotation(BvhChannel c, double degrees) {
  const double half = 0.5 * degrees * std::numbers::pi / 180.0;
  const double s = std::sin(half), w = std::cos(half);
  switch (c) {
    case BvhChannel::x_rotation: return Quat(w, s, 0, 0);
    case BvhChannel::y_rotation: return Quat(w, 0, s, 0);
    default: return Quat(w, 0, 0, s);
  }
}

}  // namespace

std::string_view to_string(BvhChannel c) { return channel_names.at(static_cast<size_t>(c)); }

int BvhDocument::channel_count() const {
  int n = 0;
  for (const auto& j : joints) n += static_cast<int>(j.channels.size());
  return n;
}

BvhDocument parse_bvh(std::string_view text, std::string_view source_name, const BvhReadOptions& options) {
  if (text.size() > bvh_max_text_bytes)
    throw std::runtime_error(std::string(source_name) + ": larger than the " + std::to_string(bvh_max_text_bytes) +
                             " bytes this importer accepts");
  Reader r(text, source_name);
  BvhDocument doc;
  parse_hierarchy(r, doc);
  parse_motion(r, doc, options);
  return doc;
}

BvhDocument load_bvh(const std::filesystem::path& path, const BvhReadOptions& options) {
  return parse_bvh(detail::read_text_file(path, bvh_max_text_bytes, "BVH file"), path.string(), options);
}

std::string format_bvh(const BvhDocument& doc) {
  const int n = static_cast<int>(doc.joints.size());
  if (n == 0) throw std::invalid_argument("format_bvh: no joints");
  std::vector<std::vector<int>> children(static_cast<size_t>(n));
  for (int j = 1; j < n; ++j) {
    const int p = doc.joints[static_cast<size_t>(j)].parent;
    if (p < 0 || p >= j) throw std::invalid_argument("format_bvh: joints must be in a depth-first pre-order");
    children[static_cast<size_t>(p)].push_back(j);
  }
  if (doc.values.size() != static_cast<size_t>(doc.frame_count) * static_cast<size_t>(doc.channel_count()))
    throw std::invalid_argument("format_bvh: values do not match frame_count * channel_count");
  std::string out = "HIERARCHY\n";
  int expected_next = 0;
  auto write = [&](auto&& self, int j, int depth) -> void {
    if (j != expected_next) throw std::invalid_argument("format_bvh: joints must be in a depth-first pre-order");
    ++expected_next;
    const BvhJoint& joint = doc.joints[static_cast<size_t>(j)];
    const std::string ind(static_cast<size_t>(depth), '\t');
    // Appended piece by piece (no temporaries): g++ 12 warned (-Wrestrict,
    // a false positive) on the chains of string + string.
    auto line = [&](std::string_view text) {
      out += ind;
      out += text;
    };
    line(j == 0 ? "ROOT " : "JOINT ");
    out += joint.name;
    out += '\n';
    line("{\n");
    line("\tOFFSET");
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_number(out, joint.offset[k]);
    }
    out += '\n';
    line("\tCHANNELS ");
    out += std::to_string(joint.channels.size());
    for (BvhChannel c : joint.channels) {
      out += ' ';
      out += to_string(c);
    }
    out += '\n';
    for (int c : children[static_cast<size_t>(j)]) self(self, c, depth + 1);
    for (const Vec3& site : joint.end_sites) {
      line("\tEnd Site\n");
      line("\t{\n");
      line("\t\tOFFSET");
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        append_number(out, site[k]);
      }
      out += '\n';
      line("\t}\n");
    }
    line("}\n");
  };
  write(write, 0, 0);
  out += "MOTION\nFrames: " + std::to_string(doc.frame_count) + "\nFrame Time: ";
  append_number(out, doc.frame_time_s);
  out += "\n";
  const auto per = static_cast<size_t>(doc.channel_count());
  for (int f = 0; f < doc.frame_count; ++f) {
    for (size_t c = 0; c < per; ++c) {
      if (c) out += ' ';
      append_number(out, doc.values[static_cast<size_t>(f) * per + c]);
    }
    out += "\n";
  }
  return out;
}

SourceClip source_clip_from_bvh(const BvhDocument& doc, std::string_view source_name) {
  SourceClip clip;
  clip.format = "bvh";
  clip.source_name = std::string(source_name);
  clip.joints.reserve(doc.joints.size());
  for (const BvhJoint& j : doc.joints) clip.joints.push_back({j.name, j.parent, j.offset, j.end_sites});
  const auto nj = doc.joints.size();
  const auto nf = static_cast<size_t>(doc.frame_count);
  const auto per = static_cast<size_t>(doc.channel_count());
  clip.times_s.resize(nf);
  clip.local_rotation.resize(nf * nj);
  clip.local_translation.resize(nf * nj);
  for (size_t f = 0; f < nf; ++f) {
    clip.times_s[f] = static_cast<double>(f) * doc.frame_time_s;
    const double* v = doc.values.data() + f * per;
    for (size_t j = 0; j < nj; ++j) {
      const BvhJoint& joint = doc.joints[j];
      Quat q = identity_quat();
      Vec3 t = joint.offset;
      for (BvhChannel c : joint.channels) {
        const double x = *v++;
        switch (c) {
          case BvhChannel::x_position: t.x = x; break;
          case BvhChannel::y_position: t.y = x; break;
          case BvhChannel::z_position: t.z = x; break;
          default: q = q * axis_rotation(c, x);
        }
      }
      clip.local_rotation[f * nj + j] = glm::normalize(q);
      clip.local_translation[f * nj + j] = t;
    }
  }
  validate_source_clip(clip);
  return clip;
}

}  // namespace pdtrack
