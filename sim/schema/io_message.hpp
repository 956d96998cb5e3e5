#pragma once
// The one shape of an I/O problem report, shared by the HDF5 layer, the schema check and
// the dump reader: "<file>: <object>: expected <what>, got <what>". A reader of the message
// learns which file, which dataset or attribute, and what would have been right.
#include <string>

#include "sim/schema/errors.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::schema {

inline std::string io_message(const std::string& file, const std::string& object,
                              const std::string& expected, const std::string& got) {
  return file + ": " + object + ": expected " + expected + ", got " + got;
}

[[noreturn]] inline void throw_io_error(const std::string& file, const std::string& object,
                                        const std::string& expected, const std::string& got) {
  throw IoError(io_message(file, object, expected, got));
}

}  // namespace jam::schema
