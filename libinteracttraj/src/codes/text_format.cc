// The prompt's answer format, both ways (docs/codes.md, "Text formats"). No regex, no eval: a
// hand-written scanner over one line at a time.
#include "interacttraj/codes/text_format.h"

#include <cctype>
#include <cstring>
#include <optional>
#include <sstream>
#include <string_view>
#include <vector>

#include "interacttraj/core/error.h"
#include "range_check.h"

namespace itraj::codes {

namespace {

void append_list(std::string* out, const int* a, size_t count) {
  out->push_back('[');
  for (size_t k = 0; k < count; ++k) {
    if (k) out->append(", ");
    out->append(std::to_string(a[k]));
  }
  out->push_back(']');
}

}  // namespace

std::string to_text(const SceneCodes& codes) {
  std::string out = "Vehicle Code:\n";
  for (size_t i = 0; i < codes.vehicles.size(); ++i) {
    out += "- 'V" + std::to_string(i + 1) + "': ";
    const auto a = codes.vehicles[i].to_array();
    append_list(&out, a.data(), a.size());
    out += '\n';
  }
  out += "Map Code:\n- 'Map': ";
  const auto m = codes.map.to_array();
  append_list(&out, m.data(), m.size());
  out += "\nInteraction Code:\n";
  for (size_t i = 0; i < codes.interactions.size(); ++i) {
    const auto a = codes.interactions[i].to_array();
    out += "- 'I" + std::to_string(i + 1) + "': ";
    append_list(&out, a.data(), kNumSamples);
    out += " | ";
    append_list(&out, a.data() + kNumSamples, kNumSamples);
    out += '\n';
  }
  return out;
}

namespace {

enum class Block { kNone, kVehicle, kMap, kInteraction };

const char* block_name(Block b) {
  switch (b) {
    case Block::kVehicle:
      return "Vehicle Code";
    case Block::kMap:
      return "Map Code";
    case Block::kInteraction:
      return "Interaction Code";
    case Block::kNone:
      break;
  }
  return "?";
}

std::string_view trim(std::string_view s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  }
  return true;
}

// "Vehicle Code:" and friends, with optional markdown decoration; nothing after the colon.
Block heading_of(std::string_view line) {
  std::string_view s = trim(line);
  while (!s.empty() && (s.front() == '#' || s.front() == '*')) s.remove_prefix(1);
  while (!s.empty() && s.back() == '*') s.remove_suffix(1);
  s = trim(s);
  if (s.empty() || s.back() != ':') return Block::kNone;
  s.remove_suffix(1);
  s = trim(s);
  while (!s.empty() && s.back() == '*') s.remove_suffix(1);  // "**Vehicle Code**:"
  s = trim(s);
  struct Name {
    const char* text;
    Block block;
  };
  static const Name kNames[] = {
      {"vehicle code", Block::kVehicle},
      {"vehicle codes", Block::kVehicle},
      {"actor vector", Block::kVehicle},
      {"actor vectors", Block::kVehicle},
      {"map code", Block::kMap},
      {"map codes", Block::kMap},
      {"map vector", Block::kMap},
      {"interaction code", Block::kInteraction},
      {"interaction codes", Block::kInteraction},
      {"event vector", Block::kInteraction},
      {"event vectors", Block::kInteraction},
  };
  for (const Name& n : kNames) {
    if (iequals(s, n.text)) return n.block;
  }
  return Block::kNone;
}

std::string shown(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 40)) out.push_back(std::isprint(static_cast<unsigned char>(c)) ? c : '?');
  if (s.size() > 40) out += "...";
  return out;
}

// A cursor over one row line; every failure throws with the line number.
class RowScanner {
 public:
  RowScanner(std::string_view line, int line_no) : s_(line), line_(line_no) {}

  [[noreturn]] void fail(const std::string& what) const {
    const std::string_view rest = i_ < s_.size() ? s_.substr(i_) : std::string_view("end of line");
    ITRAJ_FAIL("codes text line %d: expected %s, found '%s'", line_, what.c_str(), shown(rest).c_str());
  }
  void skip_space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool at_end() {
    skip_space();
    return i_ >= s_.size();
  }
  bool accept(char c) {
    skip_space();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  void expect(char c, const char* what) {
    if (!accept(c)) fail(what);
  }
  // Quoted tag: 'V1', "Map", ...
  std::string tag() {
    skip_space();
    if (i_ >= s_.size() || (s_[i_] != '\'' && s_[i_] != '"')) fail("a quoted row name such as 'V1'");
    const char q = s_[i_++];
    const size_t start = i_;
    while (i_ < s_.size() && s_[i_] != q) {
      if (!std::isalnum(static_cast<unsigned char>(s_[i_]))) fail("a row name of letters and digits");
      ++i_;
    }
    if (i_ >= s_.size()) fail(std::string("a closing ") + q);
    std::string t(s_.substr(start, i_ - start));
    ++i_;
    return t;
  }
  int integer() {
    skip_space();
    const size_t start = i_;
    if (i_ < s_.size() && s_[i_] == '-') ++i_;
    const size_t digits = i_;
    while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    if (i_ == digits) {
      i_ = start;
      fail("an integer");
    }
    if (i_ < s_.size() && (s_[i_] == '.' || s_[i_] == 'e' || s_[i_] == 'E')) {
      i_ = start;
      fail("an integer (no fraction or exponent)");
    }
    if (i_ - digits > 6) {
      i_ = start;
      fail("an integer of at most 6 digits");
    }
    return std::stoi(std::string(s_.substr(start, i_ - start)));
  }
  // [a, b, c] of exactly n integers.
  std::vector<int> list(size_t n, const std::string& row) {
    expect('[', "'[' opening the list");
    std::vector<int> v;
    if (!accept(']')) {
      for (;;) {
        v.push_back(integer());
        if (accept(']')) break;
        if (!accept(',')) fail("',' or ']'");
      }
    }
    if (v.size() != n) {
      ITRAJ_FAIL("codes text line %d: '%s' row: expected %zu integers in the list, found %zu", line_, row.c_str(), n,
                 v.size());
    }
    return v;
  }

 private:
  std::string_view s_;
  size_t i_ = 0;
  int line_;
};

// Is this line (inside a block) a row attempt?
bool looks_like_row(std::string_view line) {
  const std::string_view s = trim(line);
  return !s.empty() && (s[0] == '-' || s[0] == '*' || s[0] == '\'' || s[0] == '"');
}

// The tag of a line that starts like a row of some block: an optional '-' / '*' bullet, a quoted
// 'Map', 'V<n>', 'I<n>' or 'E<n>', then ':'. Used outside a block, where a prose bullet such as
// "- The ego slows down." or "* V2 is ahead" must stay prose; nullopt when the line is not one.
std::optional<std::string> stray_row_tag(std::string_view line) {
  std::string_view s = trim(line);
  if (!s.empty() && (s[0] == '-' || s[0] == '*')) s = trim(s.substr(1));
  if (s.empty() || (s[0] != '\'' && s[0] != '"')) return std::nullopt;
  const size_t close = s.find(s[0], 1);
  if (close == std::string_view::npos || close == 1) return std::nullopt;
  const std::string_view tag = s.substr(1, close - 1);
  for (char c : tag) {
    if (!std::isalnum(static_cast<unsigned char>(c))) return std::nullopt;
  }
  bool digits = tag.size() >= 2;
  for (size_t i = 1; i < tag.size(); ++i) digits = digits && std::isdigit(static_cast<unsigned char>(tag[i]));
  if (!(tag == "Map" || (digits && std::strchr("VIE", tag[0])))) return std::nullopt;
  const std::string_view rest = trim(s.substr(close + 1));
  if (rest.empty() || rest[0] != ':') return std::nullopt;
  return std::string(tag);
}

// "V12" -> prefix 'V', number 12; nullopt when malformed.
std::optional<int> tag_number(const std::string& tag, const char* prefixes) {
  if (tag.size() < 2 || !std::strchr(prefixes, tag[0])) return std::nullopt;
  if (tag[1] == '0' || tag.size() > 7) return std::nullopt;
  for (size_t i = 1; i < tag.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(tag[i]))) return std::nullopt;
  }
  return std::stoi(tag.substr(1));
}

}  // namespace

SceneCodes parse_text(const std::string& text, const CodeOptions& options, const ParseOptions& po) {
  options.validate();
  SceneCodes out;
  bool seen[4] = {false, false, false, false};
  int heading_line[4] = {0, 0, 0, 0};
  int rows[4] = {0, 0, 0, 0};
  Block block = Block::kNone;
  Block ended_by_prose = Block::kNone;  // the last block that a prose line ended, and that line
  int ended_line = 0;
  int line_no = 0;
  auto close_block = [&]() {
    if (block != Block::kNone && rows[static_cast<int>(block)] == 0) {
      ITRAJ_FAIL("codes text line %d: the '%s:' block has no rows (expected a row such as %s)",
                 heading_line[static_cast<int>(block)], block_name(block),
                 block == Block::kVehicle ? "- 'V1': [...]"
                 : block == Block::kMap   ? "- 'Map': [...]"
                                          : "- 'I1': [...] | [...]");
    }
    block = Block::kNone;
  };
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);

    const Block h = heading_of(line);
    if (h != Block::kNone) {
      close_block();
      const int b = static_cast<int>(h);
      ITRAJ_CHECK(!seen[b], "codes text line %d: a second '%s:' block (the first is at line %d)", line_no,
                  block_name(h), heading_line[b]);
      seen[b] = true;
      heading_line[b] = line_no;
      block = h;
      continue;
    }
    if (block == Block::kNone) {  // prose; a row after prose that ended a block is an error
      const auto stray = ended_by_prose != Block::kNone ? stray_row_tag(line) : std::nullopt;
      if (stray) {
        ITRAJ_FAIL(
            "codes text line %d: row '%s' comes after the '%s:' block ended at line %d (prose between rows "
            "is not allowed; keep each block's rows contiguous, under its heading)",
            line_no, shown(*stray).c_str(), block_name(ended_by_prose), ended_line);
      }
      continue;
    }
    if (trim(line).empty()) continue;  // blank lines inside a block
    if (!looks_like_row(line)) {       // prose ends the block
      ended_by_prose = block;
      ended_line = line_no;
      close_block();
      continue;
    }
    RowScanner r(line, line_no);
    if (!r.accept('-')) r.accept('*');
    const std::string tag = r.tag();
    r.expect(':', "':' after the row name");
    const int b = static_cast<int>(block);
    const int want = rows[b] + 1;
    if (block == Block::kVehicle) {
      const auto k = tag_number(tag, "V");
      ITRAJ_CHECK(k && *k == want, "codes text line %d: expected row 'V%d' in the Vehicle Code block, found '%s'",
                  line_no, want, shown(tag).c_str());
      ITRAJ_CHECK(want <= options.max_vehicles, "codes text line %d: more than max_vehicles = %d vehicle rows", line_no,
                  options.max_vehicles);
      const std::vector<int> v = r.list(kVehicleCodeLength, tag);
      if (!r.at_end()) r.fail("end of line after the list");
      std::array<int, kVehicleCodeLength> a{};
      std::copy(v.begin(), v.end(), a.begin());
      const VehicleCode code = VehicleCode::from_array(a);
      const std::string err = detail::vehicle_range_error(code, options, po.allow_missing_samples);
      ITRAJ_CHECK(err.empty(), "codes text line %d: '%s' row: %s", line_no, tag.c_str(), err.c_str());
      out.vehicles.push_back(code);
    } else if (block == Block::kMap) {
      ITRAJ_CHECK(rows[b] == 0,
                  "codes text line %d: a second row in the Map Code block (expected exactly one 'Map' row)", line_no);
      ITRAJ_CHECK(tag == "Map", "codes text line %d: expected row 'Map' in the Map Code block, found '%s'", line_no,
                  shown(tag).c_str());
      const std::vector<int> v = r.list(kMapCodeLength, tag);
      if (!r.at_end()) r.fail("end of line after the list");
      std::array<int, kMapCodeLength> a{};
      std::copy(v.begin(), v.end(), a.begin());
      out.map = MapCode::from_array(a);
      const std::string err = detail::map_range_error(out.map, options);
      ITRAJ_CHECK(err.empty(), "codes text line %d: 'Map' row: %s", line_no, err.c_str());
    } else {
      const auto k = tag_number(tag, "IE");
      ITRAJ_CHECK(k && *k == want, "codes text line %d: expected row 'I%d' in the Interaction Code block, found '%s'",
                  line_no, want, shown(tag).c_str());
      ITRAJ_CHECK(want <= options.max_vehicles, "codes text line %d: more than max_vehicles = %d interaction rows",
                  line_no, options.max_vehicles);
      const std::vector<int> d = r.list(kNumSamples, tag);
      r.expect('|', "'|' between the distance and the region lists");
      const std::vector<int> p = r.list(kNumSamples, tag);
      if (!r.at_end()) r.fail("end of line after the region list");
      InteractionCode code;
      std::copy(d.begin(), d.end(), code.distance.begin());
      std::copy(p.begin(), p.end(), code.region.begin());
      const std::string err = detail::interaction_range_error(code, options, po.allow_missing_samples);
      ITRAJ_CHECK(err.empty(), "codes text line %d: '%s' row: %s", line_no, tag.c_str(), err.c_str());
      out.interactions.push_back(code);
    }
    ++rows[b];
  }
  close_block();
  for (Block b : {Block::kVehicle, Block::kMap, Block::kInteraction}) {
    ITRAJ_CHECK(seen[static_cast<int>(b)], "codes text: no '%s:' block found in %d lines", block_name(b), line_no);
  }
  return out;
}

}  // namespace itraj::codes
