#include "io/recording.h"

#include "io/hdf5_handle.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace furrow::io {

namespace fs = std::filesystem;

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool parse_double(const std::string& text, double& out) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && errno != ERANGE;
}

std::string fmt(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// Sets one metadata key on r; `where` names the file and line for messages.
void set_meta(Recording& r, const std::string& key, const std::string& value,
              const std::string& where) {
  auto number = [&](double& out) {
    if (!parse_double(value, out) || !std::isfinite(out))
      throw RecordingError(where + ": " + key + " = '" + value + "': expected a finite number");
  };
  if (key == "format") {
    double v = 0;
    number(v);
    if (v != kRecordingFormat)
      throw RecordingError(where + ": format = '" + value + "': this furrowsim reads format " +
                           std::to_string(kRecordingFormat));
  } else if (key == "kind") {
    r.kind = value;
  } else if (key == "test") {
    r.test = value;
  } else if (key == "id") {
    r.id = value;
  } else if (key == "condition") {
    r.conditions.condition = value;
  } else if (key == "slope_deg") {
    number(r.conditions.slope_deg);
  } else if (key == "speed_kmh") {
    number(r.conditions.speed_kmh);
  } else if (key == "spring_precompression_mm") {
    number(r.conditions.spring_precompression_mm);
  } else if (key == "soil_set") {
    r.conditions.soil_set = value;
  } else if (key == "repeat") {
    double v = 0;
    number(v);
    if (v < 1 || v != std::floor(v) || v > 1e6)
      throw RecordingError(where + ": repeat = '" + value + "': expected a whole number >= 1");
    r.conditions.repeat = static_cast<int>(v);
  } else {
    r.metadata[key] = value;
  }
}

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream is(line);
  while (std::getline(is, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::vector<std::pair<std::string, std::string>> metadata_pairs(const Recording& r) {
  std::vector<std::pair<std::string, std::string>> m{
      {"format", std::to_string(kRecordingFormat)},
      {"kind", r.kind},
      {"id", r.id},
      {"condition", r.conditions.condition},
      {"slope_deg", fmt(r.conditions.slope_deg)},
      {"speed_kmh", fmt(r.conditions.speed_kmh)},
      {"spring_precompression_mm", fmt(r.conditions.spring_precompression_mm)},
      {"soil_set", r.conditions.soil_set},
      {"repeat", std::to_string(r.conditions.repeat)}};
  if (!r.test.empty()) m.emplace_back("test", r.test);
  for (const auto& [k, v] : r.metadata) m.emplace_back(k, v);
  return m;
}

}  // namespace

const RecordingColumn* Recording::find(const std::string& name) const {
  for (const RecordingColumn& c : columns)
    if (c.name == name) return &c;
  return nullptr;
}

const std::vector<double>& Recording::column(const std::string& name) const {
  if (const RecordingColumn* c = find(name)) return c->values;
  std::string present;
  for (const RecordingColumn& c : columns) present += (present.empty() ? "" : ", ") + c.name;
  throw RecordingError(source + ": no column '" + name + "' (columns: " + present + ")");
}

std::string column_unit(const std::string& name) {
  const auto p = name.rfind('_');
  return p == std::string::npos ? "" : name.substr(p + 1);
}

void validate_recording(const Recording& r) {
  const std::string& s = r.source;
  if (r.kind != "furrow" && r.kind != "profile" && r.kind != "lab")
    throw RecordingError(s + ": kind = '" + r.kind + "': allowed: furrow, profile, lab");
  if (r.id.empty()) throw RecordingError(s + ": id is empty: give the recording a name");
  if (r.columns.empty()) throw RecordingError(s + ": no data columns");
  std::set<std::string> names;
  for (const RecordingColumn& c : r.columns) {
    if (!names.insert(c.name).second)
      throw RecordingError(s + ": column '" + c.name + "' appears twice");
    if (c.values.size() != r.columns[0].values.size())
      throw RecordingError(s + ": column '" + c.name + "' has " + std::to_string(c.values.size()) +
                           " rows, '" + r.columns[0].name + "' " +
                           std::to_string(r.columns[0].values.size()));
    for (std::size_t k = 0; k < c.values.size(); ++k)
      if (!std::isfinite(c.values[k]))
        throw RecordingError(s + ": column '" + c.name + "' row " + std::to_string(k + 1) +
                             " is not a finite number");
  }
  if (r.rows() < 2) throw RecordingError(s + ": fewer than 2 data rows");
  auto increasing = [&](const std::string& axis) {
    const auto& v = r.column(axis);
    for (std::size_t k = 1; k < v.size(); ++k)
      if (!(v[k] > v[k - 1]))
        throw RecordingError(s + ": column '" + axis + "' must increase; row " +
                             std::to_string(k + 1) + " has " + fmt(v[k]) + " after " +
                             fmt(v[k - 1]));
  };
  if (r.kind == "furrow") {
    if (!r.find("travel_mm") && !r.find("time_s"))
      throw RecordingError(s + ": a furrow recording needs a travel_mm or time_s column");
    increasing(r.find("travel_mm") ? "travel_mm" : "time_s");
    if (!(r.conditions.speed_kmh > 0.0))
      throw RecordingError(s + ": speed_kmh = " + fmt(r.conditions.speed_kmh) +
                           ": allowed: > 0 (the mean travel speed)");
    if (!(std::abs(r.conditions.slope_deg) < 45.0))
      throw RecordingError(s + ": slope_deg = " + fmt(r.conditions.slope_deg) +
                           ": allowed: -45 < slope_deg < 45");
  } else if (r.kind == "profile") {
    if (!r.find("y_mm") || !r.find("surface_mm"))
      throw RecordingError(s + ": a profile recording needs y_mm and surface_mm columns");
    increasing("y_mm");
  } else if (r.test.empty()) {
    throw RecordingError(s +
                         ": a lab recording needs `test` (angle_of_repose, rolling, cone, "
                         "direct_shear)");
  }
  if (r.conditions.condition.empty())
    throw RecordingError(s + ": condition is empty: name the condition (e.g. uphill)");
}

Recording read_recording_csv(const fs::path& path) {
  std::ifstream f(path);
  if (!f) throw RecordingError(path.string() + ": cannot be read");
  Recording r;
  r.source = path.string();
  r.id = path.stem().string();
  std::string line;
  std::size_t line_no = 0;
  bool header_seen = false;
  bool format_seen = false;
  while (std::getline(f, line)) {
    ++line_no;
    const std::string where = path.string() + ":" + std::to_string(line_no);
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      if (header_seen) continue;  // comments among the data are allowed
      const std::string body = trim(t.substr(1));
      const auto colon = body.find(':');
      if (colon == std::string::npos) continue;  // a free comment
      const std::string key = trim(body.substr(0, colon));
      if (key.empty() || key.find(' ') != std::string::npos) continue;
      if (key == "format") format_seen = true;
      set_meta(r, key, trim(body.substr(colon + 1)), where);
      continue;
    }
    const std::vector<std::string> cells = split_commas(t);
    if (!header_seen) {
      header_seen = true;
      for (const std::string& c : cells) {
        if (c.empty()) throw RecordingError(where + ": empty column name in the header row");
        r.columns.push_back({c, {}});
      }
      continue;
    }
    if (cells.size() != r.columns.size())
      throw RecordingError(where + ": " + std::to_string(cells.size()) +
                           " fields, the header has " + std::to_string(r.columns.size()));
    for (std::size_t k = 0; k < cells.size(); ++k) {
      double v = 0;
      if (!parse_double(cells[k], v) || !std::isfinite(v))
        throw RecordingError(where + ": column '" + r.columns[k].name + "' = '" + cells[k] +
                             "': expected a finite number");
      r.columns[k].values.push_back(v);
    }
  }
  if (!format_seen)
    throw RecordingError(path.string() + ": no '# format: " + std::to_string(kRecordingFormat) +
                         "' line: not a furrowsim recording (docs/recordings.md)");
  validate_recording(r);
  return r;
}

void write_recording_csv(const Recording& r, const fs::path& path) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  std::ofstream f(path);
  if (!f) throw RecordingError(path.string() + ": cannot be written");
  f << "# furrowsim recording (docs/recordings.md)\n";
  for (const auto& [k, v] : metadata_pairs(r)) f << "# " << k << ": " << v << '\n';
  for (std::size_t c = 0; c < r.columns.size(); ++c) f << (c ? "," : "") << r.columns[c].name;
  f << '\n';
  for (std::size_t row = 0; row < r.rows(); ++row) {
    for (std::size_t c = 0; c < r.columns.size(); ++c)
      f << (c ? "," : "") << fmt(r.columns[c].values[row]);
    f << '\n';
  }
  if (!f) throw RecordingError(path.string() + ": write failed");
}

namespace {

using detail::Handle;

void write_string_attr(hid_t obj, const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), std::max<std::size_t>(1, value.size()));
  H5Tset_strpad(type.get(), H5T_STR_NULLTERM);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
  const std::string v = value.empty() ? std::string(1, '\0') : value;
  if (!attr.valid() || H5Awrite(attr.get(), type.get(), v.c_str()) < 0)
    throw RecordingError("HDF5: cannot write attribute '" + name + "'");
}

std::string read_string_attr(hid_t attr) {
  Handle type(H5Aget_type(attr), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING) {
    double v = 0;
    if (H5Aread(attr, H5T_NATIVE_DOUBLE, &v) < 0) return "";
    return fmt(v);
  }
  if (H5Tis_variable_str(type.get()) > 0) {
    char* p = nullptr;
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    if (H5Aread(attr, mem.get(), &p) < 0 || p == nullptr) return "";
    std::string s(p);
    H5free_memory(p);
    return s;
  }
  const std::size_t n = H5Tget_size(type.get());
  std::string s(n, '\0');
  if (H5Aread(attr, type.get(), s.data()) < 0) return "";
  s.resize(std::strlen(s.c_str()));
  return s;
}

struct AttrCollect {
  std::vector<std::pair<std::string, std::string>> items;
};

herr_t collect_attr(hid_t loc, const char* name, const H5A_info_t*, void* data) {
  Handle a(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
  if (!a.valid()) return -1;
  static_cast<AttrCollect*>(data)->items.emplace_back(name, read_string_attr(a.get()));
  return 0;
}

herr_t collect_link(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

std::vector<std::string> children(hid_t group) {
  std::vector<std::string> names;
  H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_link, &names);
  return names;
}

}  // namespace

void write_recordings_hdf5(const std::vector<Recording>& recs, const fs::path& path) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  detail::QuietHdf5Errors quiet;
  Handle file(H5Fcreate(path.string().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) throw RecordingError(path.string() + ": cannot be created");
  Handle root(H5Gcreate2(file.get(), "recordings", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
              H5Gclose);
  write_string_attr(root.get(), "format", std::to_string(kRecordingFormat));
  for (const Recording& r : recs) {
    Handle g(H5Gcreate2(root.get(), r.id.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!g.valid()) throw RecordingError(path.string() + ": cannot create group '" + r.id + "'");
    for (const auto& [k, v] : metadata_pairs(r))
      if (k != "id") write_string_attr(g.get(), k, v);
    // Column order survives: HDF5 lists links by name, so the order is an attribute.
    std::string order;
    for (const RecordingColumn& c : r.columns) order += (order.empty() ? "" : ",") + c.name;
    write_string_attr(g.get(), "columns", order);
    for (const RecordingColumn& c : r.columns) {
      const hsize_t n = c.values.size();
      Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose);
      Handle ds(H5Dcreate2(g.get(), c.name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                           H5P_DEFAULT, H5P_DEFAULT),
                H5Dclose);
      if (!ds.valid() ||
          H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.values.data()) < 0)
        throw RecordingError(path.string() + ": cannot write " + r.id + "/" + c.name);
      write_string_attr(ds.get(), "units", column_unit(c.name));
    }
  }
  if (file.reset() < 0) throw RecordingError(path.string() + ": cannot be closed (disk full?)");
}

std::vector<Recording> read_recordings_hdf5(const fs::path& path) {
  detail::QuietHdf5Errors quiet;
  Handle file(H5Fopen(path.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) throw RecordingError(path.string() + ": not a readable HDF5 file");
  if (H5Lexists(file.get(), "recordings", H5P_DEFAULT) <= 0)
    throw RecordingError(path.string() + ": no /recordings group (docs/recordings.md)");
  Handle root(H5Gopen2(file.get(), "recordings", H5P_DEFAULT), H5Gclose);
  {
    AttrCollect a;
    H5Aiterate2(root.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_attr, &a);
    bool ok = false;
    for (const auto& [k, v] : a.items)
      if (k == "format") {
        double f = 0;
        ok = parse_double(v, f) && f == kRecordingFormat;
        if (!ok)
          throw RecordingError(path.string() + ": /recordings format = '" + v +
                               "': this furrowsim reads format " +
                               std::to_string(kRecordingFormat));
      }
    if (!ok) throw RecordingError(path.string() + ": /recordings has no format attribute");
  }
  std::vector<Recording> out;
  for (const std::string& name : children(root.get())) {
    Handle g(H5Gopen2(root.get(), name.c_str(), H5P_DEFAULT), H5Gclose);
    if (!g.valid()) continue;
    Recording r;
    r.id = name;
    r.source = path.string() + ":/recordings/" + name;
    AttrCollect a;
    H5Aiterate2(g.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_attr, &a);
    std::vector<std::string> order;
    for (const auto& [k, v] : a.items) {
      if (k == "columns") {
        order = split_commas(v);
        continue;
      }
      set_meta(r, k, v, r.source);
    }
    std::vector<std::string> present = children(g.get());
    if (order.empty()) order = present;
    for (const std::string& c : order) {
      if (std::find(present.begin(), present.end(), c) == present.end())
        throw RecordingError(r.source + ": column '" + c + "' listed but missing");
      Handle ds(H5Dopen2(g.get(), c.c_str(), H5P_DEFAULT), H5Dclose);
      Handle space(H5Dget_space(ds.get()), H5Sclose);
      if (H5Sget_simple_extent_ndims(space.get()) != 1)
        throw RecordingError(r.source + "/" + c + ": expected a 1-D dataset");
      hsize_t n = 0;
      H5Sget_simple_extent_dims(space.get(), &n, nullptr);
      RecordingColumn col{c, std::vector<double>(n)};
      if (n > 0 && H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                           col.values.data()) < 0)
        throw RecordingError(r.source + "/" + c + ": cannot be read as numbers");
      r.columns.push_back(std::move(col));
    }
    validate_recording(r);
    out.push_back(std::move(r));
  }
  if (out.empty()) throw RecordingError(path.string() + ": /recordings holds no recording");
  return out;
}

std::vector<Recording> load_recordings(const std::vector<fs::path>& paths) {
  std::vector<Recording> out;
  auto read_file = [&](const fs::path& p) {
    const std::string ext = p.extension().string();
    if (ext == ".csv") {
      out.push_back(read_recording_csv(p));
    } else if (ext == ".h5" || ext == ".hdf5") {
      for (Recording& r : read_recordings_hdf5(p)) out.push_back(std::move(r));
    } else {
      throw RecordingError(p.string() + ": unknown recording file type '" + ext +
                           "': allowed: .csv, .h5, .hdf5");
    }
  };
  for (const fs::path& p : paths) {
    if (fs::is_directory(p)) {
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(p)) {
        const std::string ext = e.path().extension().string();
        if (e.is_regular_file() && (ext == ".csv" || ext == ".h5" || ext == ".hdf5"))
          files.push_back(e.path());
      }
      std::sort(files.begin(), files.end());
      for (const fs::path& f : files) read_file(f);
    } else if (fs::exists(p)) {
      read_file(p);
    } else {
      throw RecordingError(p.string() + ": no such file or directory");
    }
  }
  if (out.empty()) throw RecordingError("no recordings found (.csv, .h5 or .hdf5 files)");
  std::set<std::string> ids;
  for (const Recording& r : out)
    if (!ids.insert(r.id).second)
      throw RecordingError(r.source + ": id '" + r.id + "' is used by another recording");
  return out;
}

}  // namespace furrow::io
