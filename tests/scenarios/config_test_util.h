// Helpers shared by the [config] tests: temporary files and error-message capture.
#pragma once

#include <catch2/catch.hpp>

#include "scenarios/config_reader.h"
#include "support/temp_dir.h"

#include <unistd.h>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>

namespace furrow::scenarios::test {

using furrow::test::TempDir;

/// Runs f, which must throw ConfigError; returns the error (fails the test otherwise).
template <class F>
ConfigError config_error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  FAIL("expected a ConfigError, none was thrown");
  return ConfigError("", "", 0, 0, "");  // not reached
}

}  // namespace furrow::scenarios::test
