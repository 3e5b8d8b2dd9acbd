// Recordings (io/recording.h): the CSV and HDF5 encodings carry the same content, and bad
// files are refused naming the file, the line or column and what is allowed.
#include "io/recording.h"

#include "support/temp_dir.h"

#include <catch2/catch.hpp>

#include <fstream>

using namespace furrow;

namespace {

io::Recording sample(const std::string& id, const std::string& cond, int repeat) {
  io::Recording r;
  r.id = id;
  r.kind = "furrow";
  r.conditions = {cond, -15.0, 5.0, 30.0, "clay_study", repeat};
  r.metadata["instrument"] = "laser depth gauge";
  io::RecordingColumn x{"travel_mm", {}}, d{"depth_mm", {}}, f{"draft_N", {}};
  for (int k = 0; k < 50; ++k) {
    x.values.push_back(200.0 + 5.0 * k);
    d.values.push_back(40.0 + 0.1 * k + 1e-13 * k);  // digits a short format would lose
    f.values.push_back(300.0 - 0.5 * k);
  }
  r.columns = {x, d, f};
  return r;
}

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

}  // namespace

TEST_CASE("a CSV recording reads back exactly what was written", "[recording]") {
  test::TempDir dir;
  const io::Recording r = sample("downhill_1", "downhill", 1);
  io::write_recording_csv(r, dir.path() / "downhill_1.csv");
  const io::Recording b = io::read_recording_csv(dir.path() / "downhill_1.csv");
  CHECK(b.id == "downhill_1");
  CHECK(b.kind == "furrow");
  CHECK(b.conditions.condition == "downhill");
  CHECK(b.conditions.slope_deg == -15.0);
  CHECK(b.conditions.repeat == 1);
  CHECK(b.metadata.at("instrument") == "laser depth gauge");
  REQUIRE(b.columns.size() == 3);
  for (std::size_t c = 0; c < 3; ++c) CHECK(b.columns[c].values == r.columns[c].values);
}

TEST_CASE("HDF5 recordings read back with their metadata, column order and units", "[recording]") {
  test::TempDir dir;
  const std::vector<io::Recording> recs = {sample("uphill_1", "uphill", 1),
                                           sample("uphill_2", "uphill", 2)};
  io::write_recordings_hdf5(recs, dir.path() / "r.h5");
  const auto back = io::read_recordings_hdf5(dir.path() / "r.h5");
  REQUIRE(back.size() == 2);
  CHECK(back[1].id == "uphill_2");
  CHECK(back[1].conditions.repeat == 2);
  CHECK(back[0].conditions.speed_kmh == 5.0);
  REQUIRE(back[0].columns.size() == 3);
  CHECK(back[0].columns[0].name == "travel_mm");  // file order, not HDF5's name order
  CHECK(back[0].columns[2].name == "draft_N");
  CHECK(back[0].columns[1].values == recs[0].columns[1].values);
  CHECK(io::column_unit("spring_deflection_mm") == "mm");
}

TEST_CASE("load_recordings reads a directory and refuses duplicate ids", "[recording]") {
  test::TempDir dir;
  io::write_recording_csv(sample("a", "uphill", 1), dir.path() / "a.csv");
  io::write_recordings_hdf5({sample("b", "uphill", 2)}, dir.path() / "b.h5");
  CHECK(io::load_recordings({dir.path()}).size() == 2);
  io::write_recordings_hdf5({sample("a", "uphill", 2)}, dir.path() / "c.h5");
  CHECK_THROWS_WITH(io::load_recordings({dir.path()}),
                    Catch::Contains("id 'a' is used by another recording"));
  CHECK_THROWS_WITH(io::load_recordings({dir.path() / "nothing"}),
                    Catch::Contains("no such file or directory"));
}

TEST_CASE("bad recording files are refused naming what is wrong", "[recording][bad_input]") {
  test::TempDir dir;
  const auto p = dir.path() / "r.csv";
  const std::string head =
      "# format: 1\n# kind: furrow\n# condition: uphill\n# slope_deg: 15\n# speed_kmh: 5\n";
  write(p, "# kind: furrow\ntravel_mm,depth_mm\n1,2\n2,3\n");
  CHECK_THROWS_WITH(io::read_recording_csv(p), Catch::Contains("no '# format: 1' line"));
  write(p, "# format: 2\n" + head.substr(12) + "travel_mm,depth_mm\n1,2\n2,3\n");
  CHECK_THROWS_WITH(io::read_recording_csv(p), Catch::Contains("this furrowsim reads format 1"));
  write(p, head + "travel_mm,depth_mm\n1,2\n2,nan\n");
  CHECK_THROWS_WITH(io::read_recording_csv(p),
                    Catch::Contains("r.csv:8: column 'depth_mm' = 'nan'"));
  write(p, head + "travel_mm,depth_mm\n1,2\n2\n");
  CHECK_THROWS_WITH(io::read_recording_csv(p), Catch::Contains("1 fields, the header has 2"));
  write(p, head + "travel_mm,depth_mm\n2,2\n1,3\n");
  CHECK_THROWS_WITH(io::read_recording_csv(p), Catch::Contains("'travel_mm' must increase"));
  write(p,
        "# format: 1\n# kind: furrow\n# condition: uphill\n# slope_deg: 15\n# speed_kmh: "
        "0\ntravel_mm,depth_mm\n1,2\n2,3\n");
  CHECK_THROWS_WITH(io::read_recording_csv(p), Catch::Contains("speed_kmh = 0: allowed: > 0"));
  write(p, "# format: 1\n# kind: furow\n# condition: uphill\ntravel_mm,depth_mm\n1,2\n2,3\n");
  CHECK_THROWS_WITH(io::read_recording_csv(p),
                    Catch::Contains("kind = 'furow': allowed: furrow, profile, lab"));
  write(p, head + "# repeat: 1.5\ntravel_mm,depth_mm\n1,2\n2,3\n");
  CHECK_THROWS_WITH(io::read_recording_csv(p), Catch::Contains("repeat = '1.5'"));
}
