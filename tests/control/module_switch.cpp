#include <embevo/control/module_switch.hpp>

#include <catch2/catch.hpp>

#include <array>

using embevo::ModuleSwitch;

TEST_CASE("ModuleSwitch: a new switch starts a time-sharing") {
  ModuleSwitch sw;
  CHECK(sw.current() == -1);
  CHECK(sw.previous() == -1);
  CHECK(sw.select(0));  // m_old = -1 != 0
  CHECK(sw.current() == 0);
  CHECK(sw.previous() == -1);
}

TEST_CASE("ModuleSwitch: same module -> false, change -> true") {
  ModuleSwitch sw;
  sw.begin_time_sharing();
  // Algorithm 2, t = 1..6 with modules 1, 1, 0, 0, 1, 1: re-initialize at t = 1 (m_old = -1), 3 and 5.
  const std::array<int, 6> modules{1, 1, 0, 0, 1, 1};
  const std::array<bool, 6> changed{true, false, true, false, true, false};
  const std::array<int, 6> previous{-1, 1, 1, 0, 0, 1};
  for (std::size_t t = 0; t < modules.size(); ++t) {
    INFO("t = " << t + 1);
    CHECK(sw.select(modules[t]) == changed[t]);
    CHECK(sw.current() == modules[t]);
    CHECK(sw.previous() == previous[t]);
  }
}

TEST_CASE("ModuleSwitch: the first step of every time-sharing re-initializes, even for the same module") {
  ModuleSwitch sw;
  sw.begin_time_sharing();
  CHECK(sw.select(1));
  CHECK_FALSE(sw.select(1));
  sw.begin_time_sharing();  // line 3: m_old <- -1
  CHECK(sw.select(1));
  CHECK(sw.previous() == -1);
  CHECK_FALSE(sw.select(1));
  CHECK(sw.previous() == 1);
  sw.begin_time_sharing();
  sw.begin_time_sharing();  // twice is the same as once
  CHECK(sw.select(0));
  CHECK(sw.previous() == -1);
}
