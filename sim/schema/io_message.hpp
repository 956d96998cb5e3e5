#pragma once
// The one shape of an I/O problem report, shared by the HDF5 layer, the schema check and
// the dump reader: "<file>: <object>: expected <what>, got <what>". A reader of the message
// learns which file, which dataset or attribute, and what would have been right.
#include <charconv>
#include <string>

#include "sim/schema/errors.hpp"

namespace jam::schema {

inline std::string io_message(const std::string& file, const std::string& object,
                              const std::string& expected, const std::string& got) {
  return file + ": " + object + ": expected " + expected + ", got " + got;
}

// Shortest text that reads back to the same double ("0.002", "1e-05", "nan").
inline std::string number_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

[[noreturn]] inline void throw_io_error(const std::string& file, const std::string& object,
                                        const std::string& expected, const std::string& got) {
  throw IoError(io_message(file, object, expected, got));
}

}  // namespace jam::schema
