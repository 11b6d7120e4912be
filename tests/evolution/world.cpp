// The scheduler-world interface (include/embevo/evolution/world.hpp): UpdateEnergy with its cap, the death rule,
// the slot and outcome defaults, AgentId, and what the EmbodiedWorld concept accepts and rejects.
#include <embevo/evolution/world.hpp>

#include <catch2/catch.hpp>

#include <limits>
#include <span>

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

struct Agent {};

struct GoodWorld {
  using Agent = ::Agent;
  int num_robots() const { return 1; }
  Agent make_agent(embevo::AgentId) { return {}; }
  void begin_lifetime(Agent&, const embevo::Genotype&, embevo::AgentId) {}
  void step(std::span<embevo::RobotSlot<Agent>>) {}
};

struct HookWorld : GoodWorld {
  void begin_generation(int, int) {}
};

struct NoIdWorld {  // the interface before AgentId
  using Agent = ::Agent;
  int num_robots() const { return 1; }
  Agent make_agent() { return {}; }
  void begin_lifetime(Agent&, const embevo::Genotype&) {}
  void step(std::span<embevo::RobotSlot<Agent>>) {}
};

struct Pinned {  // neither copyable nor movable
  Pinned() = default;
  Pinned(const Pinned&) = delete;
  Pinned(Pinned&&) = delete;
};

struct PinnedWorld {
  using Agent = Pinned;
  int num_robots() const { return 1; }
  Agent make_agent(embevo::AgentId) { return {}; }  // guaranteed elision: fine to return, not to store in a vector
  void begin_lifetime(Agent&, const embevo::Genotype&, embevo::AgentId) {}
  void step(std::span<embevo::RobotSlot<Agent>>) {}
};

struct NoStepWorld {
  using Agent = ::Agent;
  int num_robots() const { return 1; }
  Agent make_agent(embevo::AgentId) { return {}; }
  void begin_lifetime(Agent&, const embevo::Genotype&, embevo::AgentId) {}
};

}  // namespace

TEST_CASE("UpdateEnergy (Algorithm 2 line 13) is capped at E_max (Section 3.4)") {
  CHECK(embevo::updated_energy(400.0, -1.0, 500.0) == 399.0);
  CHECK(embevo::updated_energy(450.0, 100.0, 500.0) == 500.0);  // a capture near the cap
  CHECK(embevo::updated_energy(500.0, 0.0, 500.0) == 500.0);
  CHECK(embevo::updated_energy(0.5, -1.0, 500.0) == -0.5);
  CHECK(embevo::updated_energy(10.0, inf, 500.0) == 500.0);
  CHECK(embevo::updated_energy(10.0, -inf, 500.0) == -inf);
  static_assert(embevo::updated_energy(1.0, 2.0, 2.5) == 2.5);
}

TEST_CASE("an agent dies when E < 0 (Algorithm 1 line 16), not at E = 0") {
  CHECK_FALSE(embevo::energy_depleted(0.0));
  CHECK_FALSE(embevo::energy_depleted(-0.0));
  CHECK(embevo::energy_depleted(-std::numeric_limits<double>::denorm_min()));
  CHECK(embevo::energy_depleted(-inf));
  CHECK_FALSE(embevo::energy_depleted(1e-300));
}

TEST_CASE("a fresh outcome reports nothing; a fresh slot is idle") {
  const embevo::StepOutcome o;
  CHECK(o.energy_delta == 0.0);
  CHECK(o.reward == 0.0);
  CHECK(o.mating_partner == -1);
  CHECK(o.task_events == 0);
  const embevo::RobotSlot<Agent> slot;
  CHECK(slot.agent == nullptr);
  CHECK(slot.genotype == nullptr);
  CHECK_FALSE(slot.first_step);
  CHECK(embevo::AgentId{1, 2} == embevo::AgentId{1, 2});
  CHECK_FALSE(embevo::AgentId{1, 2} == embevo::AgentId{2, 1});
}

TEST_CASE("EmbodiedWorld: ids in make_agent and begin_lifetime, a step, a movable Agent; the hook is optional") {
  STATIC_REQUIRE(embevo::EmbodiedWorld<GoodWorld>);
  STATIC_REQUIRE_FALSE(embevo::GenerationHookWorld<GoodWorld>);
  STATIC_REQUIRE(embevo::EmbodiedWorld<HookWorld>);
  STATIC_REQUIRE(embevo::GenerationHookWorld<HookWorld>);
  STATIC_REQUIRE_FALSE(embevo::EmbodiedWorld<NoIdWorld>);
  STATIC_REQUIRE_FALSE(embevo::EmbodiedWorld<PinnedWorld>);
  STATIC_REQUIRE_FALSE(embevo::EmbodiedWorld<NoStepWorld>);
  STATIC_REQUIRE_FALSE(embevo::EmbodiedWorld<int>);
  // The hook is called only if the world has it.
  struct Counting : GoodWorld {
    int calls = 0;
    int last_robot = -1;
    int last_generation = -1;
    void begin_generation(int robot, int generation) {
      ++calls;
      last_robot = robot;
      last_generation = generation;
    }
  } counting;
  embevo::detail::begin_generation(counting, 2, 5);
  CHECK(counting.calls == 1);
  CHECK(counting.last_robot == 2);
  CHECK(counting.last_generation == 5);
  GoodWorld plain;
  embevo::detail::begin_generation(plain, 0, 0);  // compiles, does nothing
}
