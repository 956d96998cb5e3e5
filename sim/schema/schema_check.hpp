#pragma once
// Checks a dump against schema v1 (docs/dump-schema.md) without reading its bulk data:
// every required group, dataset, shape, element type and unit, the H5MD version, and the
// index arrays (times strictly increasing and finite, /contacts/offset consistent). Signal
// values (NaN in a force) are the reader's to check, frame by frame, as it reads them.
//
// check_dump never throws for a bad file: everything it finds is a Problem in the report.
// require_valid_dump is the throwing variant for callers that just want a good file.
#include <cstddef>
#include <string>
#include <vector>

#include "sim/schema/h5_file.hpp"

namespace jam::schema {

// One finding: the object (dataset, group, or "<object> attr <name>"), what the schema
// asks for and what the file holds.
struct Problem {
  std::string object;
  std::string expected;
  std::string got;
};

struct SchemaReport {
  std::string path;
  std::vector<Problem> problems;

  // Optional groups present in the file.
  bool has_contacts = false;
  bool has_timeseries = false;
  bool has_parameters = false;
  bool has_observables = false;

  // Sizes found (0 where the part is absent or broken).
  std::size_t particle_frames = 0;  // T
  std::size_t slots = 0;            // N
  std::size_t box_frames = 0;       // rows of box/edges/value (1 for a fixed edges dataset)
  std::size_t contact_frames = 0;   // C
  std::size_t contact_rows = 0;     // M
  std::size_t samples = 0;          // S, rows of /timeseries

  // Where the timeseries clock is: the elements' own time (H5MD) or the group's.
  std::string timeseries_time;
  // /parameters attributes of the schema that the file lacks (not problems: a converter
  // may not know them; the analyses that need them say so).
  std::vector<std::string> missing_parameters;

  bool ok() const { return problems.empty(); }
  // "<file>: <object>: expected <...>, got <...>", one per problem.
  std::vector<std::string> messages() const;
  // Names of the optional groups present ("/contacts", ...).
  std::vector<std::string> optional_groups() const;
};

SchemaReport check_dump(const std::string& path);
SchemaReport check_dump(const h5::File& file);

// Throws jam::IoError listing every problem (the first on the first line) unless ok.
void throw_if_invalid(const SchemaReport& report);
// check_dump + throw_if_invalid; returns the report of a valid file.
SchemaReport require_valid_dump(const std::string& path);

}  // namespace jam::schema
