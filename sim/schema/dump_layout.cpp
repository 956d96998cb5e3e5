#include "sim/schema/dump_layout.hpp"

#include <cstdlib>

#include "sim/schema/schema.hpp"

namespace jam::schema {

const char* jamscope_version() { return JAMSCOPE_VERSION; }

std::string value_of(const char* element) { return std::string(element) + "/" + value; }
std::string step_of(const char* element) { return std::string(element) + "/" + step; }
std::string time_of(const char* element) { return std::string(element) + "/" + time; }

void write_h5md_header(h5::File& f, std::string author, const std::string& converted_from) {
  f.create_group(h5md);
  f.write_ints_attribute(h5md, version_attr, std::span<const std::int64_t>(h5md_version));
  f.create_group(h5md_author);
  if (author.empty()) {
    const char* user = std::getenv("USER");
    author = user != nullptr && user[0] != '\0' ? user : "unknown";
  }
  f.write_string_attribute(h5md_author, name_attr, author);
  f.create_group(h5md_creator);
  f.write_string_attribute(h5md_creator, name_attr, creator_name);
  f.write_string_attribute(h5md_creator, version_attr, jamscope_version());
  f.write_int_attribute(h5md_creator, schema_version_attr, schema_version);
  if (!converted_from.empty()) f.write_string_attribute(h5md_creator, "converted_from", converted_from);
}

void create_element_value(h5::File& f, const char* element, h5::Type type, const h5::Shape& row, const char* unit,
                          std::size_t chunk_rows) {
  f.create_extendible(value_of(element), type, row, chunk_rows);
  if (unit != nullptr) f.write_string_attribute(value_of(element), unit_attr, unit);
}

void create_with_unit(h5::File& f, const std::string& path, const h5::Shape& row, const char* unit) {
  f.create_extendible(path, h5::Type::float64, row, kSmallRowChunk);
  f.write_string_attribute(path, unit_attr, unit);
}

void create_grains(h5::File& f, const GrainsLayout& g) {
  const std::size_t n = g.radius.size();
  f.create_extendible(step_of(position), h5::Type::int64, {}, kSmallRowChunk);
  f.create_extendible(time_of(position), h5::Type::float64, {}, kSmallRowChunk);
  f.write_string_attribute(time_of(position), unit_attr, unit_s);
  create_element_value(f, position, h5::Type::float64, {n, 3}, unit_m);
  create_element_value(f, velocity, h5::Type::float64, {n, 3}, unit_m_per_s);
  create_element_value(f, angular_velocity, h5::Type::float64, {n, 3}, unit_rad_per_s);
  create_element_value(f, id, h5::Type::int64, {n}, nullptr);  // dimensionless: no unit (H5MD)
  create_element_value(f, box_edges, h5::Type::float64, {3}, unit_m, kSmallRowChunk);
  for (const char* e : {velocity, angular_velocity, id, box_edges}) {
    f.hard_link(step_of(position), step_of(e));
    f.hard_link(time_of(position), time_of(e));
  }
  f.write_int_attribute(box, dimension_attr, box_dimension);
  f.write_strings_attribute(box, boundary_attr, {g.boundary[0], g.boundary[1], g.boundary[2]});
  f.write_dataset(box_origin, {3}, std::span<const double>(g.origin));
  f.write_string_attribute(box_origin, unit_attr, unit_m);
  f.write_dataset(radius, {n}, g.radius);
  f.write_string_attribute(radius, unit_attr, unit_m);
  f.write_dataset(species, {n}, g.species);
}

void create_contacts(h5::File& f) {
  f.create_extendible(contacts_step, h5::Type::int64, {}, kSmallRowChunk);
  f.create_extendible(contacts_time, h5::Type::float64, {}, kSmallRowChunk);
  f.write_string_attribute(contacts_time, unit_attr, unit_s);
  f.create_extendible(contacts_offset, h5::Type::int64, {}, kSmallRowChunk);
  f.create_extendible(contacts_pair, h5::Type::int64, {2}, kSmallRowChunk);
  create_with_unit(f, contacts_normal_force, {3}, unit_N);
  create_with_unit(f, contacts_tangential_force, {3}, unit_N);
  create_with_unit(f, contacts_point, {3}, unit_m);
  create_with_unit(f, contacts_overlap, {}, unit_m);
  const std::int64_t zero = 0;
  f.append(contacts_offset, std::span<const std::int64_t>(&zero, 1));
}

void create_timeseries(h5::File& f) {
  f.create_extendible(timeseries_step, h5::Type::int64, {}, kSmallRowChunk);
  f.create_extendible(timeseries_time, h5::Type::float64, {}, kSmallRowChunk);
  f.write_string_attribute(timeseries_time, unit_attr, unit_s);
  create_element_value(f, base_force, h5::Type::float64, {3}, unit_N, kSmallRowChunk);
  create_element_value(f, blade_force, h5::Type::float64, {3}, unit_N, kSmallRowChunk);
  create_element_value(f, blade_position, h5::Type::float64, {3}, unit_m, kSmallRowChunk);
  for (const char* e : {base_force, blade_force, blade_position}) {
    f.hard_link(timeseries_step, step_of(e));
    f.hard_link(timeseries_time, time_of(e));
  }
}

}  // namespace jam::schema
