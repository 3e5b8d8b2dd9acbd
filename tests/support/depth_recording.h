// A furrow recording for the diagnosis' tests: travel 200–500 mm every 1 mm (at k + 0.5 mm)
// with depth_mm = depth(travel_mm), one condition and repeat (15°, 5 km/h, 30 mm).
#pragma once

#include "io/recording.h"

#include <string>

namespace furrow::test {

template <class F>
io::Recording depth_recording(const std::string& cond, int repeat, F depth) {
  io::Recording r;
  r.id = cond + std::to_string(repeat);
  r.source = r.id;
  r.kind = "furrow";
  r.conditions = {cond, 15.0, 5.0, 30.0, "", repeat};
  io::RecordingColumn x{"travel_mm", {}}, d{"depth_mm", {}};
  for (int k = 200; k <= 500; ++k) {
    x.values.push_back(k + 0.5);
    d.values.push_back(depth(k + 0.5));
  }
  r.columns = {x, d};
  return r;
}

}  // namespace furrow::test
