// Plot colours: the hex forms and names both plot writers accept, and what they refuse.
#include <catch2/catch.hpp>

#include "io/plot_color.h"

using namespace furrow::io;

TEST_CASE("plot colours are #rgb, #rrggbb or a basic name", "[io][png]") {
  const auto c = parse_plot_color("#1f77b4");
  REQUIRE(c);
  CHECK(c->r == Approx(0x1f / 255.0));
  CHECK(c->g == Approx(0x77 / 255.0));
  CHECK(c->b == Approx(0xb4 / 255.0));
  const auto s = parse_plot_color("#0aF");  // short form: each digit doubled, any case
  REQUIRE(s);
  CHECK(s->r == 0.0);
  CHECK(s->g == Approx(0xaa / 255.0));
  CHECK(s->b == 1.0);
  const auto o = parse_plot_color("Orange");
  REQUIRE(o);
  CHECK(o->r == 1.0);
  CHECK(o->g == Approx(0xa5 / 255.0));
  CHECK(o->b == 0.0);
  for (const char* bad : {"", "#", "#12", "#1234", "#12345g", "1f77b4", "rgb(1,2,3)", "reddish"}) {
    INFO(bad);
    CHECK_FALSE(parse_plot_color(bad));
  }
}
