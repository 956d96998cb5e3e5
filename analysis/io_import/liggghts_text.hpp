#pragma once
// Readers for the text output of LIGGGHTS / LAMMPS that `jamscope import` converts into a
// dump (docs/import.md):
//   - `dump custom` snapshots of the particles (ITEM: TIMESTEP / NUMBER OF ATOMS / BOX BOUNDS
//     / ATOMS <columns>), columns found by name;
//   - `dump local` snapshots of per-contact data (compute pair/gran/local, wall/gran/local:
//     ITEM: TIMESTEP / NUMBER OF ENTRIES / BOX BOUNDS / ENTRIES <columns>), whose generic
//     column names (c_pl[1] ...) the caller replaces by meanings from the command line;
//   - a whitespace table with a header line (fix print, thermo output).
//
// The readers stream: one snapshot at a time, so a large run converts in the memory of one
// frame. Every problem is a jam::IoError "<file>: line <n>: <what>"; numbers must be finite.
// Nothing here knows the dump schema: the conversion is import_dump.hpp's.
#include <array>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <optional>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace jam::io_import {

// "<file>: line <n>: <what>" (line 0: "<file>: <what>") as a jam::IoError.
[[noreturn]] void fail_at(const std::string& file, std::size_t line, const std::string& what);

// Whitespace-separated tokens of a line.
std::vector<std::string_view> split_words(std::string_view line);

// The parts with sep between them: the lists the readers' messages name ("x, y, z").
std::string join(const std::vector<std::string>& parts, const char* sep);

// The names of a column option ("x1 y1 z1 - id1 ..."): one per column, "-" for a column
// to skip; lower-cased. Empty text gives no names (take the file's header).
std::vector<std::string> parse_column_names(const std::string& text);


// A text file read line by line, with the number of the current line for messages.
class LineReader {
 public:
  // IoError "<file>: cannot open ..." when the file cannot be read.
  explicit LineReader(const std::string& path);
  // The next line (without its end-of-line, a trailing '\r' removed); false at the end.
  bool next();
  const std::string& line() const { return line_; }
  std::size_t number() const { return number_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ifstream in_;
  std::string line_;
  std::size_t number_ = 0;
};

// A finite number, or IoError "<file>: line <n>: <what>: expected a number, got '<tok>'".
double parse_number(std::string_view token, const std::string& file, std::size_t line,
                    std::string_view what);
// An integer; a number written as a float ("12", "12.0", "1.2e+01") is accepted when its
// value is a whole number below 2^53 (dump local prints ids with %g).
std::int64_t parse_integer(std::string_view token, const std::string& file, std::size_t line,
                           std::string_view what);
// Significant digits written in a number token ("0.00123400" -> 4, "1.5e-05" -> 2).
int significant_digits(std::string_view token);

// ITEM: BOX BOUNDS of a snapshot: orthogonal boxes only.
struct BoxBounds {
  std::array<double, 3> lo{}, hi{};
  std::array<bool, 3> periodic{false, true, false};
  bool flags_given = false;  // false: the header had no "pp ff ..." (older LAMMPS)
  std::string flags;         // as written, e.g. "pp pp ff"
};

// What precedes the per-row lines of a snapshot.
struct SnapshotHeader {
  std::size_t line = 0;  // of ITEM: TIMESTEP
  std::int64_t step = 0;
  std::optional<double> time;  // ITEM: TIME when the dump has it
  std::size_t time_line = 0;
  std::size_t count = 0;  // NUMBER OF ATOMS / ENTRIES
  std::size_t count_line = 0;
  BoxBounds box;
  std::vector<std::string> columns;  // after ATOMS / ENTRIES, as written
  std::size_t columns_line = 0;
  bool per_atom = false;  // a dump local file written as NUMBER OF ATOMS / ATOMS (a per-atom array)
};

// ------------------------------------------------------------------ dump custom (particles)

// How a position column is written: x (wrapped), xs (scaled), xu (unwrapped), xsu.
enum class PositionKind { wrapped, scaled, unwrapped, scaled_unwrapped };

struct AtomSnapshot {
  SnapshotHeader header;
  std::vector<std::int64_t> id;
  std::vector<std::int64_t> type;
  std::vector<double> radius;               // [m] (diameter / 2 when the dump has diameter)
  std::vector<double> position;             // [m] 3 per atom, unscaled, as in the box
  std::vector<double> velocity;             // [m s-1] 3 per atom
  std::vector<double> angular_velocity;     // [rad s-1] 3 per atom; zeros without omega*
  std::vector<std::size_t> line;            // of each atom
  std::size_t size() const { return id.size(); }
};

// Reads `dump custom` snapshots. Columns by name: id, type, x y z (or xs/xu/xsu), vx vy vz,
// radius (or diameter), optionally omegax omegay omegaz; others are ignored. Every snapshot
// must carry the ATOMS columns of the first.
class AtomDumpReader {
 public:
  explicit AtomDumpReader(const std::string& path);
  // Several files of one run (LAMMPS' `dump ... dump*.liggghts`, one snapshot per file),
  // read one after the other in the order of their first step, whatever order the shell
  // gave them in.
  explicit AtomDumpReader(std::vector<std::string> paths);
  // The files in the order they are read.
  const std::vector<std::string>& files() const { return files_; }
  // The next snapshot; false at the end of the file. Throws IoError for a bad snapshot:
  // a missing item, missing columns (listed by name), fewer atom lines than NUMBER OF
  // ATOMS, a non-numeric value, an id twice.
  bool next(AtomSnapshot& s);
  const std::string& path() const { return in_.path(); }
  // Valid after the first next():
  bool has_angular_velocity() const { return omega_[0] >= 0; }
  PositionKind position_kind() const { return position_kind_; }
  bool radius_from_diameter() const { return from_diameter_; }
  // Most significant digits met in a position value so far (the dump's print precision).
  int position_digits() const { return position_digits_; }
  // A last snapshot (not the first) cut short by the end of the file (a run killed while
  // writing it) ends the file instead of failing; dropped_line() is then the line where it was cut (0: none).
  void drop_incomplete_last(bool on) { drop_incomplete_last_ = on; }
  std::size_t dropped_line() const { return dropped_line_; }

 private:
  bool read_snapshot(AtomSnapshot& s);
  std::vector<std::string> files_;
  std::size_t file_ = 0;
  LineReader in_;
  bool drop_incomplete_last_ = false;
  std::size_t read_count_ = 0, dropped_line_ = 0;
  bool pending_ = false;  // in_.line() is an unread header line
  std::vector<std::string> columns_;
  std::size_t columns_line_ = 0;
  int id_ = -1, type_ = -1, radius_ = -1;
  std::array<int, 3> x_{-1, -1, -1}, v_{-1, -1, -1}, omega_{-1, -1, -1};
  std::size_t width_ = 0;  // columns
  PositionKind position_kind_ = PositionKind::wrapped;
  bool from_diameter_ = false;
  int position_digits_ = 0;

  void resolve_columns(const SnapshotHeader& h);
};

// ------------------------------------------------------------------ dump local (contacts)

struct LocalSnapshot {
  SnapshotHeader header;
  std::size_t rows = 0;
  // rows x fields (the reader's field list), row-major; NaN where the columns lack a field.
  std::vector<double> values;
  std::vector<std::size_t> line;  // of each row
  double at(std::size_t row, std::size_t field, std::size_t fields) const {
    return values[row * fields + field];
  }
};

// Reads `dump local` snapshots (or a per-atom array written by `dump custom`, as LAMMPS
// writes fix wall/gran's `contacts`) whose columns mean what `names` says (one name per column,
// "-" to skip, unknown names ignored); without names, the ENTRIES header's own names.
// `fields` are the names the caller understands, in the order values are stored; only
// those columns are parsed.
class LocalDumpReader {
 public:
  LocalDumpReader(const std::string& path, std::vector<std::string> fields,
                  std::vector<std::string> names, std::string names_option);
  bool next(LocalSnapshot& s);
  const std::string& path() const { return in_.path(); }
  std::size_t field_count() const { return fields_.size(); }
  // After the first next(): whether some column is field f.
  bool has(std::size_t f) const { return column_of_[f] >= 0; }
  // The line of the first ENTRIES header (for messages about the column set).
  std::size_t columns_line() const { return columns_line_; }
  const std::string& names_option() const { return names_option_; }
  // After the first next(): the file is a per-atom array written by dump custom (one row
  // per atom, NUMBER OF ATOMS / ATOMS), not dump local entries.
  bool per_atom() const { return per_atom_; }
  // As AtomDumpReader's.
  void drop_incomplete_last(bool on) { drop_incomplete_last_ = on; }
  std::size_t dropped_line() const { return dropped_line_; }

 private:
  bool read_snapshot(LocalSnapshot& s);
  LineReader in_;
  bool drop_incomplete_last_ = false;
  std::size_t read_count_ = 0, dropped_line_ = 0;
  bool pending_ = false;
  bool form_known_ = false, per_atom_ = false;
  std::vector<std::string> fields_, names_;
  std::string names_option_;
  std::vector<std::string> columns_;  // the first snapshot's header columns
  std::size_t columns_line_ = 0;
  std::vector<int> column_of_;  // per field: its column, -1 when absent
  std::size_t width_ = 0;

  void resolve_columns(const SnapshotHeader& h);
};

// ------------------------------------------------------------------ tables (wall signals)

struct Table {
  std::vector<std::string> names;  // per column, lower-case
  std::size_t header_line = 0;     // 0: the names came from the option
  std::vector<double> values;      // rows x fields, NaN where a field has no column
  std::vector<double> sign;        // per field: -1 when the column holds minus it ("-name")
  std::vector<int> column_of;      // per field: its column, -1 when absent
  std::vector<std::size_t> line;   // of each row
  std::vector<std::string> notes;  // what the reader skipped or joined
  std::size_t rows() const { return line.size(); }
  bool has(std::size_t f) const { return column_of[f] >= 0; }
  double at(std::size_t row, std::size_t field) const { return values[row * column_of.size() + field]; }
};

// A whitespace table: '#' lines and blank lines anywhere are skipped; the header is the
// last other line before the first numeric line (a leading '#' removed), unless `names`
// are given; the table ends at the end of the file or at a "Loop time" line (a note says
// when rows follow it). A LAMMPS or LIGGGHTS log (a "Step ..." header line followed by a
// row) is read as its thermo tables instead: each found by its "Step" header, ended by
// "Loop time", WARNING lines between rows skipped, later runs with the same columns
// appended (with a note), other lines of the log ignored. A name "-q" marks a column
// holding minus q. Names match case-insensitively.
// `check_columns` sees the table once its columns are known, before any row is read, so a
// missing column is reported ahead of a row that does not fit the header.
Table read_table(const std::string& path, const std::vector<std::string>& fields,
                 std::vector<std::string> names, const std::string& names_option,
                 const std::function<void(const Table&)>& check_columns = {});

}  // namespace jam::io_import
