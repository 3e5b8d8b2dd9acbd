// VtpSeries: the .pvd and .vtp files are parsed here with a small independent reader
// (XML tags + appended raw blocks) and the decoded arrays compared with the input.
#include <catch2/catch.hpp>
#include <cstdint>
#include <cstring>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "io/vtk_output.h"
#include "io_test_support.h"

namespace {

using furrow::io::VtpSeries;
using furrow::io::test::make_state;
using furrow::io::test::read_file;
using furrow::io::test::TempDir;

std::map<std::string, std::string> attributes(const std::string& tag) {
  std::map<std::string, std::string> out;
  static const std::regex attr_re(R"re(([A-Za-z_]+)="([^"]*)")re");
  for (auto it = std::sregex_iterator(tag.begin(), tag.end(), attr_re);
       it != std::sregex_iterator(); ++it) {
    out[(*it)[1]] = (*it)[2];
  }
  return out;
}

struct Tag {
  std::string name;
  std::map<std::string, std::string> attrs;
};

// Checks open/close nesting of the XML text and returns every start/empty tag in order.
std::vector<Tag> parse_tags(const std::string& xml) {
  std::vector<Tag> tags;
  std::vector<std::string> open;
  std::size_t pos = 0;
  while ((pos = xml.find('<', pos)) != std::string::npos) {
    if (xml.compare(pos, 4, "<!--") == 0) {
      pos = xml.find("-->", pos);
      REQUIRE(pos != std::string::npos);
      continue;
    }
    const std::size_t end = xml.find('>', pos);
    REQUIRE(end != std::string::npos);
    const std::string tag = xml.substr(pos + 1, end - pos - 1);
    pos = end + 1;
    if (tag.front() == '?') continue;
    if (tag.front() == '/') {
      REQUIRE_FALSE(open.empty());
      CHECK(open.back() == tag.substr(1));
      open.pop_back();
      continue;
    }
    const std::string name = tag.substr(0, tag.find_first_of(" /"));
    tags.push_back({name, attributes(tag)});
    if (tag.back() != '/') open.push_back(name);
  }
  CHECK(open.empty());
  return tags;
}

struct Vtp {
  std::vector<Tag> tags;
  std::map<std::string, std::vector<char>> blocks;  // by DataArray Name, raw bytes
  std::map<std::string, Tag> arrays;
};

// Splits a .vtp into XML (with the binary section cut out) and decoded appended blocks.
Vtp parse_vtp(const std::string& text) {
  const std::string open_tag = "<AppendedData encoding=\"raw\">";
  const std::size_t a = text.find(open_tag);
  REQUIRE(a != std::string::npos);
  const std::size_t underscore = text.find('_', a + open_tag.size());
  REQUIRE(underscore != std::string::npos);
  const std::size_t data_start = underscore + 1;

  Vtp v;
  const std::string close_tail = "\n  </AppendedData>\n</VTKFile>\n";
  REQUIRE(text.size() >= close_tail.size());
  CHECK(text.substr(text.size() - close_tail.size()) == close_tail);
  v.tags = parse_tags(text.substr(0, underscore) + close_tail);

  std::size_t data_end = data_start;
  for (const auto& t : v.tags) {
    if (t.name != "DataArray") continue;
    REQUIRE(t.attrs.at("format") == "appended");
    const std::size_t offset = std::stoull(t.attrs.at("offset"));
    REQUIRE(data_start + offset + 8 <= text.size());
    std::uint64_t bytes = 0;
    std::memcpy(&bytes, text.data() + data_start + offset, 8);  // UInt64 header, LE host
    const std::size_t begin = data_start + offset + 8;
    REQUIRE(begin + bytes <= text.size());
    v.blocks[t.attrs.at("Name")] = std::vector<char>(
        text.begin() + static_cast<long>(begin), text.begin() + static_cast<long>(begin + bytes));
    v.arrays[t.attrs.at("Name")] = t;
    data_end = std::max(data_end, begin + static_cast<std::size_t>(bytes));
  }
  // Blocks tile the section exactly: nothing between the last block and the closing tag.
  CHECK(data_end == text.size() - close_tail.size());
  return v;
}

template <typename T>
std::vector<T> decode(const std::vector<char>& bytes) {
  REQUIRE(bytes.size() % sizeof(T) == 0);
  std::vector<T> out(bytes.size() / sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), bytes.data(), bytes.size());
  return out;
}

std::vector<double> flat(const std::vector<furrow::dem::Vec3>& v) {
  std::vector<double> out;
  for (const auto& x : v) out.insert(out.end(), {x.x(), x.y(), x.z()});
  return out;
}

const Tag& first(const std::vector<Tag>& tags, const std::string& name) {
  for (const auto& t : tags) {
    if (t.name == name) return t;
  }
  FAIL("no <" << name << "> element");
  throw;  // unreachable: FAIL throws
}

}  // namespace

TEST_CASE("VtpSeries writes .vtp files whose binary blocks decode to the state", "[io][vtk]") {
  TempDir dir;
  VtpSeries series(dir.path() / "vtk", "particles");  // directory created by the writer
  const auto s0 = make_state(6);
  const auto s1 = make_state(6, 0.25);
  CHECK(series.write(0.0, s0) == dir.path() / "vtk" / "particles_000000.vtp");
  const auto second = series.write(0.1, s1);
  CHECK(second.filename() == "particles_000001.vtp");
  CHECK(series.count() == 2);

  const Vtp v = parse_vtp(read_file(second));
  const auto& root = first(v.tags, "VTKFile");
  CHECK(root.attrs.at("type") == "PolyData");
  CHECK(root.attrs.at("byte_order") == "LittleEndian");
  CHECK(root.attrs.at("header_type") == "UInt64");
  const auto& piece = first(v.tags, "Piece");
  CHECK(piece.attrs.at("NumberOfPoints") == "6");
  CHECK(piece.attrs.at("NumberOfVerts") == "6");

  const std::map<std::string, std::pair<std::string, std::string>> expected_types{
      {"Points", {"Float64", "3"}},
      {"radius", {"Float64", "1"}},
      {"mass", {"Float64", "1"}},
      {"velocity", {"Float64", "3"}},
      {"angular_velocity", {"Float64", "3"}},
      {"force", {"Float64", "3"}},
      {"id", {"UInt32", "1"}},
      {"material", {"UInt16", "1"}},
      {"connectivity", {"Int64", "1"}},
      {"offsets", {"Int64", "1"}},
      {"TimeValue", {"Float64", "1"}}};
  for (const auto& [name, type] : expected_types) {
    INFO(name);
    REQUIRE(v.arrays.count(name) == 1);
    CHECK(v.arrays.at(name).attrs.at("type") == type.first);
    CHECK(v.arrays.at(name).attrs.at("NumberOfComponents") == type.second);
  }

  CHECK(v.arrays.at("TimeValue").attrs.at("NumberOfTuples") == "1");  // FieldData needs it
  CHECK(v.arrays.at("Points").attrs.at("NumberOfTuples") == "6");
  CHECK(decode<double>(v.blocks.at("Points")) == flat(s1.position));
  CHECK(decode<double>(v.blocks.at("velocity")) == flat(s1.velocity));
  CHECK(decode<double>(v.blocks.at("angular_velocity")) == flat(s1.angular_velocity));
  CHECK(decode<double>(v.blocks.at("force")) == flat(s1.force));
  CHECK(decode<double>(v.blocks.at("radius")) == s1.radius);
  CHECK(decode<double>(v.blocks.at("mass")) == s1.mass);
  CHECK(decode<std::uint32_t>(v.blocks.at("id")) == s1.id);
  CHECK(decode<std::uint16_t>(v.blocks.at("material")) == s1.material);
  CHECK(decode<double>(v.blocks.at("TimeValue")) == std::vector<double>{0.1});
  CHECK(decode<std::int64_t>(v.blocks.at("connectivity")) ==
        std::vector<std::int64_t>{0, 1, 2, 3, 4, 5});
  CHECK(decode<std::int64_t>(v.blocks.at("offsets")) ==
        std::vector<std::int64_t>{1, 2, 3, 4, 5, 6});

  // The first file keeps the first state.
  const Vtp v0 = parse_vtp(read_file(dir.path() / "vtk" / "particles_000000.vtp"));
  CHECK(decode<double>(v0.blocks.at("Points")) == flat(s0.position));
}

TEST_CASE("VtpSeries keeps a valid .pvd listing every file with its time", "[io][vtk]") {
  TempDir dir;
  VtpSeries series(dir.path(), "run");
  const auto state = make_state(2);
  const std::vector<double> times{0.0, 0.1, 1.0 / 3.0};
  for (std::size_t k = 0; k < times.size(); ++k) {
    series.write(times[k], state);
    const auto tags = parse_tags(read_file(series.pvd_path()));  // valid after every write
    const auto& root = first(tags, "VTKFile");
    CHECK(root.attrs.at("type") == "Collection");
    std::vector<Tag> sets;
    for (const auto& t : tags) {
      if (t.name == "DataSet") sets.push_back(t);
    }
    REQUIRE(sets.size() == k + 1);
    for (std::size_t j = 0; j <= k; ++j) {
      CHECK(std::stod(sets[j].attrs.at("timestep")) == times[j]);  // round-trip precision
      const auto file = sets[j].attrs.at("file");
      CHECK(std::filesystem::exists(dir.path() / file));
    }
  }
  CHECK(series.pvd_path() == dir.path() / "run.pvd");
  // Only the final files: no temporaries left behind by the atomic rename.
  std::size_t entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    CHECK(e.path().extension() != ".tmp");
    ++entries;
  }
  CHECK(entries == 4);
}

TEST_CASE("VtpSeries handles zero particles and rejects bad input", "[io][vtk]") {
  TempDir dir;
  VtpSeries series(dir.path(), "empty");
  const Vtp v = parse_vtp(read_file(series.write(5.0, furrow::dem::ParticleState{})));
  CHECK(first(v.tags, "Piece").attrs.at("NumberOfPoints") == "0");
  CHECK(v.blocks.at("Points").empty());
  CHECK(decode<double>(v.blocks.at("TimeValue")) == std::vector<double>{5.0});

  auto bad = make_state(3);
  bad.id.pop_back();
  CHECK_THROWS_AS(series.write(1.0, bad), std::invalid_argument);
  CHECK(series.count() == 1);
  CHECK_THROWS_AS(VtpSeries(dir.path(), ""), std::invalid_argument);
  CHECK_THROWS_AS(VtpSeries(dir.path(), "a/b"), std::invalid_argument);

  // A regular file where the directory should be.
  const auto file = dir.path() / "plain_file";
  std::ofstream(file) << "x";
  CHECK_THROWS_WITH(VtpSeries(file / "sub", "p"), Catch::Contains("plain_file"));
}
