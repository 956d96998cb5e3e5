// Streaming readers for LIGGGHTS / LAMMPS text output (see liggghts_text.hpp). Formats as
// LAMMPS writes them (dump.cpp, dump_custom.cpp, dump_local.cpp):
//
//   ITEM: TIMESTEP              (optionally preceded by ITEM: UNITS / ITEM: TIME)
//   1000
//   ITEM: NUMBER OF ATOMS       (dump local: NUMBER OF ENTRIES)
//   12
//   ITEM: BOX BOUNDS pp pp ff   (flags per axis: p periodic, f fixed, s/m shrink-wrapped)
//   xlo xhi
//   ylo yhi
//   zlo zhi
//   ITEM: ATOMS id type x y z   (dump local: ENTRIES c_pl[1] c_pl[2] ...)
//   <one line per atom / entry>
#include "analysis/io_import/liggghts_text.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <system_error>
#include <unordered_map>

#include "sim/schema/errors.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::io_import {

using schema::number_text;

void fail_at(const std::string& file, std::size_t line, const std::string& what) {
  if (line == 0) throw IoError(file + ": " + what);
  throw IoError(file + ": line " + std::to_string(line) + ": " + what);
}

std::string join(const std::vector<std::string>& parts, const char* sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? sep : "") + parts[i];
  return out;
}

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (i < n) {
    while (i < n && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    std::size_t j = i;
    while (j < n && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string shown(std::string_view s) {
  constexpr std::size_t max = 60;
  std::string t(s.substr(0, max));
  if (s.size() > max) t += "...";
  return "'" + t + "'";
}

bool blank(const std::string& line) {
  return std::all_of(line.begin(), line.end(),
                     [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
}

bool starts_with_item(const std::string& line) {
  const auto w = split_words(line);
  return !w.empty() && w[0] == "ITEM:";
}

// The item name of an "ITEM: ..." line, its words after "ITEM:".
std::vector<std::string_view> item_words(const std::string& line) {
  auto w = split_words(line);
  if (!w.empty()) w.erase(w.begin());
  return w;
}

bool is_number(std::string_view token) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  double v = 0.0;
  const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
  return r.ec == std::errc() && r.ptr == token.data() + token.size();
}

}  // namespace

std::vector<std::string> parse_column_names(const std::string& text) {
  std::vector<std::string> out;
  for (const auto w : split_words(text)) out.push_back(lower(w));
  return out;
}

// ------------------------------------------------------------------ LineReader

LineReader::LineReader(const std::string& path) : path_(path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail_at(path, 0, "cannot open: is a directory");
  in_.open(path, std::ios::binary);
  if (!in_) fail_at(path, 0, std::string("cannot open: ") + std::strerror(errno));
}

bool LineReader::next() {
  if (!std::getline(in_, line_)) {
    line_.clear();
    return false;
  }
  if (!line_.empty() && line_.back() == '\r') line_.pop_back();
  ++number_;
  return true;
}

// ------------------------------------------------------------------ numbers

double parse_number(std::string_view token, const std::string& file, std::size_t line,
                    std::string_view what) {
  std::string_view t = token;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  double v = 0.0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size() || t.empty()) {
    fail_at(file, line, std::string(what) + ": expected a number, got " + shown(token));
  }
  if (!std::isfinite(v)) {
    fail_at(file, line, std::string(what) + ": expected a finite number, got " + shown(token));
  }
  return v;
}

std::int64_t parse_integer(std::string_view token, const std::string& file, std::size_t line,
                           std::string_view what) {
  std::string_view t = token;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  std::int64_t i = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), i);
  if (r.ec == std::errc() && r.ptr == t.data() + t.size() && !t.empty()) return i;
  double v = 0.0;
  const auto rd = std::from_chars(t.data(), t.data() + t.size(), v);
  constexpr double limit = 9007199254740992.0;  // 2^53: every integer below is a double
  if (rd.ec != std::errc() || rd.ptr != t.data() + t.size() || t.empty() || !std::isfinite(v) ||
      v != std::trunc(v) || std::abs(v) > limit) {
    fail_at(file, line, std::string(what) + ": expected an integer, got " + shown(token));
  }
  return static_cast<std::int64_t>(v);
}

int significant_digits(std::string_view token) {
  const std::size_t e = token.find_first_of("eE");
  const std::string_view m = token.substr(0, e);
  std::size_t first = std::string_view::npos, last = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (m[i] >= '1' && m[i] <= '9') {
      if (first == std::string_view::npos) first = i;
      last = i;
    }
  }
  if (first == std::string_view::npos) return 0;
  int digits = 0;
  for (std::size_t i = first; i <= last; ++i)
    if (std::isdigit(static_cast<unsigned char>(m[i]))) ++digits;
  return digits;
}

// ------------------------------------------------------------------ snapshot headers

namespace {

// Next non-blank line; false at the end of the file.
bool next_content(LineReader& in, bool& pending) {
  if (pending) {
    pending = false;
    return true;
  }
  while (in.next()) {
    if (!blank(in.line())) return true;
  }
  return false;
}

// One value line after an ITEM line.
std::string_view value_line(LineReader& in, const std::string& item, std::size_t item_line) {
  if (!in.next()) {
    fail_at(in.path(), item_line,
            "expected a value line after ITEM: " + item + ", got the end of the file");
  }
  if (starts_with_item(in.line())) {
    fail_at(in.path(), in.number(), "expected the value of ITEM: " + item + " (line " +
                                        std::to_string(item_line) + "), got " + shown(in.line()));
  }
  const auto w = split_words(in.line());
  if (w.size() != 1) {
    fail_at(in.path(), in.number(),
            "expected one value for ITEM: " + item + ", got " + shown(in.line()));
  }
  return w[0];
}

void read_box(LineReader& in, const std::vector<std::string_view>& words, SnapshotHeader& h) {
  const std::size_t item_line = in.number();
  // words: BOX BOUNDS [xy xz yz] [f1 f2 f3]
  std::vector<std::string_view> rest(words.begin() + 2, words.end());
  // A triclinic box (`change_box all triclinic`) is read when its tilts are zero: its
  // bounds then are the box's own lo and hi.
  const bool triclinic = rest.size() >= 3 && rest[0] == "xy" && rest[1] == "xz" && rest[2] == "yz";
  if (triclinic) rest.erase(rest.begin(), rest.begin() + 3);
  for (const auto w : rest) {
    if (w == "xy" || w == "xz" || w == "yz") {
      fail_at(in.path(), item_line,
              "expected BOX BOUNDS [xy xz yz] [flags], got " + shown(in.line()));
    }
  }
  BoxBounds b;
  if (!rest.empty()) {
    if (rest.size() != 3) {
      fail_at(in.path(), item_line,
              "expected three boundary flags after BOX BOUNDS (e.g. pp pp ff), got " +
                  shown(in.line()));
    }
    b.flags_given = true;
    for (std::size_t c = 0; c < 3; ++c) {
      const auto f = rest[c];
      const bool ok = f.size() == 2 && std::strchr("pfsm", f[0]) != nullptr &&
                      std::strchr("pfsm", f[1]) != nullptr;
      if (!ok) {
        fail_at(in.path(), item_line,
                "expected boundary flags of two letters p, f, s or m per axis, got " +
                    shown(in.line()));
      }
      b.periodic[c] = f == "pp";
      b.flags += (c ? " " : "") + std::string(f);
    }
  }
  const char* axis = "xyz";
  for (std::size_t c = 0; c < 3; ++c) {
    if (!in.next() || starts_with_item(in.line())) {
      fail_at(in.path(), in.number(),
              std::string("expected the ") + axis[c] + " bounds (lo hi) of ITEM: BOX BOUNDS (line " +
                  std::to_string(item_line) + "), got " +
                  (in.line().empty() ? std::string("the end of the file") : shown(in.line())));
    }
    const auto w = split_words(in.line());
    static const char* tilt[] = {"xy", "xz", "yz"};
    if (w.size() != (triclinic ? 3u : 2u)) {
      fail_at(in.path(), in.number(),
              std::string("expected ") + (triclinic ? "three" : "two") + " numbers (" + axis[c] + "lo " + axis[c] +
                  "hi" + (triclinic ? std::string(" ") + tilt[c] : std::string()) + "), got " + shown(in.line()));
    }
    const std::string what = std::string(1, axis[c]) + " bounds";
    if (triclinic) {
      const double t = parse_number(w[2], in.path(), in.number(), tilt[c]);
      if (t != 0.0) {
        fail_at(in.path(), in.number(),
                std::string(tilt[c]) + " = " + number_text(t) +
                    ": expected an orthogonal box (a triclinic one with zero tilt), got a tilted one: not supported");
      }
    }
    b.lo[c] = parse_number(w[0], in.path(), in.number(), what);
    b.hi[c] = parse_number(w[1], in.path(), in.number(), what);
    if (!(b.hi[c] > b.lo[c])) {
      fail_at(in.path(), in.number(),
              what + ": expected hi > lo, got " + number_text(b.lo[c]) + " " + number_text(b.hi[c]));
    }
  }
  h.box = b;
}

// Reads the items of one snapshot up to and including its columns line ("ATOMS ..." or
// "ENTRIES ..."). false at a clean end of the file.
bool read_header(LineReader& in, bool& pending, const char* count_item, const char* columns_item,
                 SnapshotHeader& h, const char* atom_count_item = nullptr, const char* atom_columns_item = nullptr) {
  h = SnapshotHeader{};
  bool any = false, have_step = false, have_count = false, have_box = false;
  while (true) {
    if (!next_content(in, pending)) {
      if (!any) return false;
      fail_at(in.path(), in.number(),
              std::string("expected ITEM: ") + columns_item + " of the snapshot at line " +
                  std::to_string(h.line) + ", got the end of the file");
    }
    if (!starts_with_item(in.line())) {
      fail_at(in.path(), in.number(),
              std::string(any ? "expected an ITEM: line" : "expected ITEM: TIMESTEP") + ", got " +
                  shown(in.line()));
    }
    const auto words = item_words(in.line());
    const std::string item = words.empty() ? std::string() : std::string(words[0]);
    const std::size_t here = in.number();
    if (item == "UNITS" && !have_step) {
      value_line(in, "UNITS", here);
      any = true;
      continue;
    }
    if (item == "TIME" && !have_step) {
      const std::string_view v = value_line(in, "TIME", here);
      h.time = parse_number(v, in.path(), in.number(), "ITEM: TIME");
      h.time_line = in.number();
      any = true;
      continue;
    }
    if (item == "TIMESTEP") {
      if (have_step) {
        fail_at(in.path(), here,
                std::string("expected ITEM: ") + columns_item + " of the snapshot at line " +
                    std::to_string(h.line) + ", got a second ITEM: TIMESTEP");
      }
      h.line = here;
      const std::string_view v = value_line(in, "TIMESTEP", here);
      h.step = parse_integer(v, in.path(), in.number(), "ITEM: TIMESTEP");
      have_step = any = true;
      continue;
    }
    if (!have_step) fail_at(in.path(), here, "expected ITEM: TIMESTEP, got " + shown(in.line()));
    const std::string joined = [&] {
      std::string s;
      for (std::size_t i = 0; i < words.size(); ++i) s += (i ? " " : "") + std::string(words[i]);
      return s;
    }();
    const bool atom_form = atom_count_item != nullptr && joined == atom_count_item;
    if (joined == count_item || atom_form) {
      h.per_atom = atom_form;
      const std::string_view v = value_line(in, count_item, here);
      const std::int64_t n = parse_integer(v, in.path(), in.number(), std::string("ITEM: ") + count_item);
      if (n < 0) {
        fail_at(in.path(), in.number(),
                std::string("ITEM: ") + count_item + ": expected a count >= 0, got " + std::to_string(n));
      }
      h.count = static_cast<std::size_t>(n);
      h.count_line = here;
      have_count = true;
      continue;
    }
    if (words.size() >= 2 && words[0] == "BOX" && words[1] == "BOUNDS") {
      read_box(in, words, h);
      have_box = true;
      continue;
    }
    if (item == columns_item || (atom_columns_item != nullptr && item == atom_columns_item)) {
      if (have_count && (item == columns_item) == h.per_atom) {
        fail_at(in.path(), here,
                std::string("expected ITEM: ") + (h.per_atom ? atom_columns_item : columns_item) + " after ITEM: " +
                    (h.per_atom ? atom_count_item : count_item) + " (line " + std::to_string(h.count_line) +
                    "), got " + shown(in.line()));
      }
      std::vector<std::string> missing;
      if (!have_count) missing.push_back(std::string("ITEM: ") + count_item);
      if (!have_box) missing.emplace_back("ITEM: BOX BOUNDS");
      if (!missing.empty()) {
        fail_at(in.path(), here,
                "the snapshot at line " + std::to_string(h.line) + " lacks " + join(missing, ", "));
      }
      for (std::size_t i = 1; i < words.size(); ++i) h.columns.emplace_back(words[i]);
      h.columns_line = here;
      return true;
    }
    fail_at(in.path(), here,
            std::string("expected ITEM: ") + count_item + ", BOX BOUNDS or " + columns_item +
                ", got " + shown(in.line()));
  }
}

// The line of row r of a snapshot; fails when the file ends or the next snapshot starts
// before `count` rows.
void next_row(LineReader& in, bool& pending, const SnapshotHeader& h, std::size_t r,
              const char* rows_name, const char* count_item) {
  auto short_by = [&](const std::string& got) {
    fail_at(in.path(), in.number(),
            "expected " + std::to_string(h.count) + " " + rows_name + " (" + count_item +
                " at line " + std::to_string(h.count_line) + "), got " + std::to_string(r) +
                " before " + got);
  };
  if (!in.next()) short_by("the end of the file");
  if (starts_with_item(in.line())) {
    pending = true;
    const auto w = item_words(in.line());
    short_by("ITEM: " + (w.empty() ? std::string() : std::string(w[0])));
  }
}

double wrap(double x, double lo, double hi) {
  const double len = hi - lo;
  double r = std::fmod(x - lo, len);
  if (r < 0.0) r += len;
  return lo + r;
}

}  // namespace

// ------------------------------------------------------------------ AtomDumpReader

namespace {

// The step of a dump file's first snapshot.
std::int64_t first_step(const std::string& path) {
  LineReader in(path);
  while (in.next()) {
    if (split_words(in.line()).empty()) continue;
    if (in.line().rfind("ITEM: TIMESTEP", 0) != 0 || !in.next())
      fail_at(path, in.number(), "expected ITEM: TIMESTEP and its step, got " + shown(in.line()));
    return parse_integer(in.line(), path, in.number(), "ITEM: TIMESTEP");
  }
  fail_at(path, 0, "expected at least one snapshot (ITEM: TIMESTEP), got none");
}

std::vector<std::string> in_step_order(std::vector<std::string> paths) {
  if (paths.empty()) throw IoError("particles: expected at least one dump custom file");
  if (paths.size() == 1) return paths;
  std::vector<std::pair<std::int64_t, std::string>> by_step;
  for (std::string& p : paths) by_step.emplace_back(first_step(p), std::move(p));
  std::stable_sort(by_step.begin(), by_step.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (auto& [step, p] : by_step) out.push_back(std::move(p));
  return out;
}

}  // namespace

AtomDumpReader::AtomDumpReader(const std::string& path) : AtomDumpReader(std::vector<std::string>{path}) {}

AtomDumpReader::AtomDumpReader(std::vector<std::string> paths)
    : files_(in_step_order(std::move(paths))), in_(files_.front()) {}

void AtomDumpReader::resolve_columns(const SnapshotHeader& h) {
  if (!columns_.empty() || columns_line_ != 0) {
    if (h.columns != columns_) {
      fail_at(path(), h.columns_line,
              "expected the ATOMS columns of line " + std::to_string(columns_line_) + " (" +
                  join(columns_, " ") + "), got " + join(h.columns, " "));
    }
    return;
  }
  columns_ = h.columns;
  columns_line_ = h.columns_line;
  width_ = columns_.size();
  auto find = [&](const char* name) {
    for (std::size_t i = 0; i < columns_.size(); ++i)
      if (columns_[i] == name) return static_cast<int>(i);
    return -1;
  };
  std::vector<std::string> missing;
  id_ = find("id");
  if (id_ < 0) missing.emplace_back("id");
  type_ = find("type");
  if (type_ < 0) missing.emplace_back("type");
  radius_ = find("radius");
  if (radius_ < 0) {
    radius_ = find("diameter");
    from_diameter_ = radius_ >= 0;
  }
  if (radius_ < 0) missing.emplace_back("radius (or diameter)");
  struct Kind {
    PositionKind kind;
    std::array<const char*, 3> names;
  };
  const Kind kinds[] = {{PositionKind::wrapped, {"x", "y", "z"}},
                        {PositionKind::unwrapped, {"xu", "yu", "zu"}},
                        {PositionKind::scaled, {"xs", "ys", "zs"}},
                        {PositionKind::scaled_unwrapped, {"xsu", "ysu", "zsu"}}};
  const Kind* chosen = &kinds[0];
  for (const Kind& k : kinds) {
    if (find(k.names[0]) >= 0) {
      chosen = &k;
      break;
    }
  }
  position_kind_ = chosen->kind;
  for (std::size_t c = 0; c < 3; ++c) {
    x_[c] = find(chosen->names[c]);
    if (x_[c] < 0) missing.emplace_back(chosen->names[c]);
  }
  const char* vnames[] = {"vx", "vy", "vz"};
  for (std::size_t c = 0; c < 3; ++c) {
    v_[c] = find(vnames[c]);
    if (v_[c] < 0) missing.emplace_back(vnames[c]);
  }
  const char* wnames[] = {"omegax", "omegay", "omegaz"};
  std::array<int, 3> w{find(wnames[0]), find(wnames[1]), find(wnames[2])};
  const bool any_w = w[0] >= 0 || w[1] >= 0 || w[2] >= 0;
  if (any_w) {
    for (std::size_t c = 0; c < 3; ++c)
      if (w[c] < 0) missing.push_back(std::string(wnames[c]) + " (with the other omega columns)");
  }
  if (!missing.empty()) fail_at(path(), h.columns_line, "ATOMS header lacks " + join(missing, ", "));
  omega_ = any_w ? w : std::array<int, 3>{-1, -1, -1};
}

// A snapshot after the first that fails where its file ends is the tail a killed or still
// running run left: with `drop` it ends the file (its line kept in `dropped`); without, the
// error says how to import what is before it. A failure with more of the file after it, or
// in the first snapshot, is bad data and is thrown as it is.
template <class Read>
bool read_unless_cut_tail(LineReader& in, bool drop, std::size_t& read_count, std::size_t& dropped, Read&& read) {
  try {
    const bool got = read();
    read_count += got;
    return got;
  } catch (const IoError& e) {
    if (read_count == 0) throw;
    const std::size_t at = in.number();
    while (in.next()) {
      if (!split_words(in.line()).empty()) throw;
    }
    if (drop) {
      dropped = at;
      return false;
    }
    throw IoError(std::string(e.what()) +
                  " (the file ends there: a run that stopped early? --drop-incomplete-last imports the "
                  "snapshots before it)");
  }
}

bool AtomDumpReader::next(AtomSnapshot& s) {
  while (true) {
    // Only the last file can end in the cut tail of a run that stopped.
    const bool last = file_ + 1 == files_.size();
    if (read_unless_cut_tail(in_, drop_incomplete_last_ && last, read_count_, dropped_line_,
                             [&] { return read_snapshot(s); }))
      return true;
    if (last || dropped_line_ > 0) return false;
    in_ = LineReader(files_[++file_]);
    pending_ = false;
  }
}

bool AtomDumpReader::read_snapshot(AtomSnapshot& s) {
  if (!read_header(in_, pending_, "NUMBER OF ATOMS", "ATOMS", s.header)) return false;
  const SnapshotHeader& h = s.header;
  resolve_columns(h);
  const std::size_t n = h.count;
  s.id.assign(n, 0);
  s.type.assign(n, 0);
  s.radius.assign(n, 0.0);
  s.position.assign(3 * n, 0.0);
  s.velocity.assign(3 * n, 0.0);
  s.angular_velocity.assign(3 * n, 0.0);
  s.line.assign(n, 0);
  std::unordered_map<std::int64_t, std::size_t> seen;
  seen.reserve(n);
  const BoxBounds& b = h.box;
  for (std::size_t r = 0; r < n; ++r) {
    next_row(in_, pending_, h, r, "atom lines", "NUMBER OF ATOMS");
    const std::size_t ln = in_.number();
    const auto w = split_words(in_.line());
    if (w.size() != width_) {
      fail_at(path(), ln,
              "expected " + std::to_string(width_) + " values (the ATOMS columns of line " +
                  std::to_string(h.columns_line) + "), got " + std::to_string(w.size()));
    }
    auto num = [&](int col) {
      return parse_number(w[static_cast<std::size_t>(col)], path(), ln, columns_[static_cast<std::size_t>(col)]);
    };
    s.line[r] = ln;
    s.id[r] = parse_integer(w[static_cast<std::size_t>(id_)], path(), ln, "id");
    s.type[r] = parse_integer(w[static_cast<std::size_t>(type_)], path(), ln, "type");
    const double rad = num(radius_);
    s.radius[r] = from_diameter_ ? 0.5 * rad : rad;
    if (!(s.radius[r] > 0.0)) {
      fail_at(path(), ln, columns_[static_cast<std::size_t>(radius_)] + ": expected > 0, got " +
                              std::string(w[static_cast<std::size_t>(radius_)]));
    }
    for (std::size_t c = 0; c < 3; ++c) {
      const std::string_view tok = w[static_cast<std::size_t>(x_[c])];
      position_digits_ = std::max(position_digits_, significant_digits(tok));
      double x = num(x_[c]);
      const double len = b.hi[c] - b.lo[c];
      if (position_kind_ == PositionKind::scaled || position_kind_ == PositionKind::scaled_unwrapped)
        x = b.lo[c] + x * len;
      if ((position_kind_ == PositionKind::unwrapped ||
           position_kind_ == PositionKind::scaled_unwrapped) &&
          b.periodic[c])
        x = wrap(x, b.lo[c], b.hi[c]);
      s.position[3 * r + c] = x;
      s.velocity[3 * r + c] = num(v_[c]);
      if (omega_[0] >= 0) s.angular_velocity[3 * r + c] = num(omega_[c]);
    }
    const auto [it, fresh] = seen.emplace(s.id[r], ln);
    if (!fresh) {
      fail_at(path(), ln,
              "id " + std::to_string(s.id[r]) + " twice in the snapshot at line " +
                  std::to_string(h.line) + " (also at line " + std::to_string(it->second) + ")");
    }
  }
  return true;
}

// ------------------------------------------------------------------ LocalDumpReader

LocalDumpReader::LocalDumpReader(const std::string& path, std::vector<std::string> fields,
                                 std::vector<std::string> names, std::string names_option)
    : in_(path),
      fields_(std::move(fields)),
      names_(std::move(names)),
      names_option_(std::move(names_option)),
      column_of_(fields_.size(), -1) {}

void LocalDumpReader::resolve_columns(const SnapshotHeader& h) {
  if (columns_line_ != 0) {
    if (h.columns != columns_) {
      fail_at(path(), h.columns_line,
              "expected the ENTRIES columns of line " + std::to_string(columns_line_) + " (" +
                  join(columns_, " ") + "), got " + join(h.columns, " "));
    }
    return;
  }
  columns_ = h.columns;
  columns_line_ = h.columns_line;
  width_ = columns_.size();
  std::vector<std::string> meaning;
  if (names_.empty()) {
    for (const auto& c : columns_) meaning.push_back(lower(c));
  } else {
    if (names_.size() != columns_.size()) {
      fail_at(path(), h.columns_line,
              names_option_ + " names " + std::to_string(names_.size()) +
                  " columns, the ENTRIES header has " + std::to_string(columns_.size()) + " (" +
                  join(columns_, " ") + ")");
    }
    meaning = names_;
  }
  for (std::size_t f = 0; f < fields_.size(); ++f) {
    for (std::size_t i = 0; i < meaning.size(); ++i) {
      if (meaning[i] != fields_[f]) continue;
      if (column_of_[f] >= 0) {
        if (names_.empty()) continue;  // a header may repeat a name: the first one counts
        fail_at(path(), h.columns_line, names_option_ + " names " + fields_[f] + " twice");
      }
      column_of_[f] = static_cast<int>(i);
    }
  }
}

bool LocalDumpReader::next(LocalSnapshot& s) {
  return read_unless_cut_tail(in_, drop_incomplete_last_, read_count_, dropped_line_,
                              [&] { return read_snapshot(s); });
}

bool LocalDumpReader::read_snapshot(LocalSnapshot& s) {
  // dump local, or dump custom of a per-atom array (LAMMPS' fix wall/gran `contacts`).
  if (!read_header(in_, pending_, "NUMBER OF ENTRIES", "ENTRIES", s.header, "NUMBER OF ATOMS", "ATOMS")) return false;
  const SnapshotHeader& h = s.header;
  if (!form_known_) {
    per_atom_ = h.per_atom;
    form_known_ = true;
  } else if (h.per_atom != per_atom_) {
    fail_at(path(), h.count_line,
            std::string("expected ITEM: ") + (per_atom_ ? "NUMBER OF ATOMS" : "NUMBER OF ENTRIES") +
                " as in the first snapshot, got the other form");
  }
  resolve_columns(h);
  const std::size_t n = h.count, nf = fields_.size();
  s.rows = n;
  s.values.assign(n * nf, std::numeric_limits<double>::quiet_NaN());
  s.line.assign(n, 0);
  for (std::size_t r = 0; r < n; ++r) {
    next_row(in_, pending_, h, r, per_atom_ ? "atom lines" : "entry lines",
             per_atom_ ? "NUMBER OF ATOMS" : "NUMBER OF ENTRIES");
    const std::size_t ln = in_.number();
    const auto w = split_words(in_.line());
    if (w.size() != width_) {
      fail_at(path(), ln,
              "expected " + std::to_string(width_) + " values (the " + (per_atom_ ? "ATOMS" : "ENTRIES") +
                  " columns of line " +
                  std::to_string(h.columns_line) + "), got " + std::to_string(w.size()));
    }
    s.line[r] = ln;
    for (std::size_t f = 0; f < nf; ++f) {
      const int c = column_of_[f];
      if (c < 0) continue;
      s.values[r * nf + f] = parse_number(w[static_cast<std::size_t>(c)], path(), ln,
                                          fields_[f] + " (column " + std::to_string(c + 1) + ")");
    }
  }
  return true;
}

// ------------------------------------------------------------------ tables

namespace {

// Which column holds each field, from the names of the columns ("-" skips one, "-q" holds
// minus q). `where` is the header line for messages (0: the names came from the option).
void resolve_table_columns(Table& t, const std::string& path, const std::vector<std::string>& fields,
                           const std::vector<std::string>& names, const std::string& names_option,
                           bool from_option, std::size_t where) {
  t.names = names;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& nm = names[i];
    if (nm == "-") continue;
    const bool neg = nm.size() > 1 && nm[0] == '-';
    const std::string base = neg ? nm.substr(1) : nm;
    for (std::size_t f = 0; f < fields.size(); ++f) {
      if (base != fields[f]) continue;
      if (t.column_of[f] >= 0) {
        fail_at(path, from_option ? 0 : where,
                (from_option ? names_option : std::string("the header")) + " names " + fields[f] + " twice");
      }
      t.column_of[f] = static_cast<int>(i);
      t.sign[f] = neg ? -1.0 : 1.0;
    }
  }
}

// One row of numbers into the table (its count checked against the columns).
void add_table_row(Table& t, const std::vector<std::string_view>& w, const std::string& path, std::size_t ln,
                   const std::string& line, const std::vector<std::string>& fields, const std::string& named_by) {
  if (w.size() != t.names.size()) {
    fail_at(path, ln,
            "expected " + std::to_string(t.names.size()) + " numbers (the columns named " + named_by + "), got " +
                std::to_string(w.size()) + " values: " + shown(line));
  }
  t.line.push_back(ln);
  for (std::size_t f = 0; f < fields.size(); ++f) {
    const int c = t.column_of[f];
    t.values.push_back(c < 0 ? std::numeric_limits<double>::quiet_NaN()
                             : t.sign[f] * parse_number(w[static_cast<std::size_t>(c)], path, ln,
                                                        t.names[static_cast<std::size_t>(c)]));
  }
}

bool is_loop_time(const std::vector<std::string_view>& w) { return w.size() > 1 && w[0] == "Loop" && w[1] == "time"; }

// A LAMMPS or LIGGGHTS log: some line is a thermo header ("Step ...") followed by a row.
bool is_thermo_log(const std::string& path) {
  LineReader in(path);
  bool header = false;
  while (in.next()) {
    const auto w = split_words(in.line());
    if (w.empty()) continue;
    if (header && is_number(w[0])) return true;
    header = w[0] == "Step";
  }
  return false;
}

// Every thermo table of a log, found by its "Step" header and ended by "Loop time": the
// lines around them (the processor grid, neighbour settings, timings) are not rows. The
// tables of later runs are appended when they have the first one's columns.
Table read_thermo_log(const std::string& path, const std::vector<std::string>& fields, std::vector<std::string> names,
                      const std::string& names_option, const std::function<void(const Table&)>& check_columns) {
  LineReader in(path);
  Table t;
  t.column_of.assign(fields.size(), -1);
  t.sign.assign(fields.size(), 1.0);
  const bool from_option = !names.empty();
  std::vector<std::string_view> first_header;
  std::string first_header_text;
  std::vector<std::size_t> tables, skipped;
  std::size_t warnings = 0, unfinished = 0;
  bool in_table = false, skipping = false;
  std::string named_by;
  while (in.next()) {
    const auto w = split_words(in.line());
    if (w.empty()) continue;
    if (!in_table) {
      if (w[0] != "Step") continue;
      in_table = true;
      unfinished = in.number();
      if (tables.empty() && skipped.empty()) {
        first_header_text = in.line();
        first_header = split_words(first_header_text);
        if (from_option && names.size() != first_header.size()) {
          fail_at(path, in.number(),
                  names_option + " names " + std::to_string(names.size()) + " columns, the thermo header has " +
                      std::to_string(first_header.size()) + ": " + shown(in.line()));
        }
        if (!from_option) names = parse_column_names(in.line());
        t.header_line = from_option ? 0 : in.number();
        named_by = from_option ? "by " + names_option : "at line " + std::to_string(in.number());
        resolve_table_columns(t, path, fields, names, names_option, from_option, in.number());
        if (check_columns) check_columns(t);
      }
      skipping = split_words(in.line()) != first_header;
      (skipping ? skipped : tables).push_back(in.number());
      continue;
    }
    if (is_loop_time(w)) {
      in_table = false;
      unfinished = 0;
      continue;
    }
    if (!is_number(w[0])) {
      // LAMMPS prints warnings between the rows; anything else ends the table.
      if (w[0].starts_with("WARNING")) {
        ++warnings;
        continue;
      }
      in_table = false;
      continue;
    }
    if (!skipping) add_table_row(t, w, path, in.number(), in.line(), fields, named_by);
  }
  if (tables.empty() || t.rows() == 0) fail_at(path, 0, "expected a thermo table (a 'Step ...' header and rows), got none");
  auto lines = [](const std::vector<std::size_t>& v) {
    std::string s;
    for (const std::size_t l : v) s += (s.empty() ? "" : ", ") + std::to_string(l);
    return s;
  };
  if (tables.size() > 1) {
    t.notes.push_back(path + ": " + std::to_string(tables.size()) + " thermo tables (one per run; headers at lines " +
                      lines(tables) + ") read in order, the later runs appended to the first");
  }
  if (!skipped.empty()) {
    t.notes.push_back(path + ": thermo table(s) at line(s) " + lines(skipped) +
                      " skipped: their columns differ from the first table's " + shown(first_header_text));
  }
  if (warnings > 0)
    t.notes.push_back(path + ": " + std::to_string(warnings) + " WARNING line(s) between the rows skipped");
  if (unfinished > 0) {
    t.notes.push_back(path + ": the thermo table at line " + std::to_string(unfinished) +
                      " has no 'Loop time' after it (a run that stopped early?)");
  }
  return t;
}

}  // namespace

Table read_table(const std::string& path, const std::vector<std::string>& fields,
                 std::vector<std::string> names, const std::string& names_option,
                 const std::function<void(const Table&)>& check_columns) {
  if (is_thermo_log(path)) return read_thermo_log(path, fields, std::move(names), names_option, check_columns);
  LineReader in(path);
  Table t;
  t.column_of.assign(fields.size(), -1);
  t.sign.assign(fields.size(), 1.0);
  std::string header_text;
  std::size_t header_line = 0;
  bool started = false;
  const bool from_option = !names.empty();
  std::string named_by;
  std::size_t loop_line = 0;
  while (in.next()) {
    const auto w = split_words(in.line());
    if (w.empty()) continue;
    if (loop_line > 0) {
      if (is_number(w[0])) {
        t.notes.push_back(path + ": rows after 'Loop time' at line " + std::to_string(loop_line) +
                          " ignored (from line " + std::to_string(in.number()) + ")");
        break;
      }
      continue;
    }
    if (w[0].front() == '#') {
      if (!started) {
        header_text = in.line();
        header_line = in.number();
      }
      continue;
    }
    if (!started) {
      if (!is_number(w[0])) {
        header_text = in.line();
        header_line = in.number();
        continue;
      }
      started = true;
      if (!from_option) {
        std::string text = header_text;
        const std::size_t hash = text.find_first_not_of(" \t");
        if (hash != std::string::npos && text[hash] == '#') text = text.substr(hash + 1);
        names = parse_column_names(text);
        if (names.empty()) {
          fail_at(path, in.number(),
                  "expected a header line naming the columns before the first row, got none (name "
                  "them with " + names_option + ")");
        }
        t.header_line = header_line;
      }
      named_by = from_option ? "by " + names_option : "at line " + std::to_string(t.header_line);
      resolve_table_columns(t, path, fields, names, names_option, from_option, header_line);
      if (check_columns) check_columns(t);
    } else if (is_loop_time(w)) {
      loop_line = in.number();  // the end of a LAMMPS thermo table
      continue;
    }
    add_table_row(t, w, path, in.number(), in.line(), fields, named_by);
  }
  if (!started) fail_at(path, 0, "expected rows of numbers, got none");
  return t;
}

}  // namespace jam::io_import
