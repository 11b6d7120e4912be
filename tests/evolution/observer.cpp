// What a run reports (include/embevo/evolution/observer.hpp): GenerationSummary's totals and per-agent means
// (Figure 4's curves), the observer concept, NullObserver and make_observer.
#include <embevo/evolution/observer.hpp>

#include <embevo/evolution/genotype.hpp>

#include <catch2/catch.hpp>

#include <vector>

using embevo::AgentRecord;
using embevo::GenerationSummary;

namespace {

const embevo::Genotype kGenotype{1.0, 2.0};

struct OnlyRecords {
  void on_agent_record(const AgentRecord&) {}
};

}  // namespace

TEST_CASE("GenerationSummary adds records and gives per-agent means; an empty one gives 0") {
  GenerationSummary s;
  CHECK(s.mean_reproductive_matings() == 0.0);
  CHECK(s.survival_rate() == 0.0);
  // Three agents: (matings, reproductive, captures, steps, survived, E, reward).
  s.add(AgentRecord{0, 0, 4, 3, 1, 5, 1200, true, 250.0, 8.0, kGenotype});
  s.add(AgentRecord{0, 1, 4, 0, 0, 1, 401, false, -1.0, 1.0, kGenotype});
  s.add(AgentRecord{1, 0, 4, 6, 2, 3, 1200, true, 500.0, 9.0, kGenotype});
  CHECK(s.agents == 3);
  CHECK(s.survivors == 2);
  CHECK(s.matings == 9);
  CHECK(s.reproductive_matings == 3);
  CHECK(s.task_events == 9);
  CHECK(s.steps_lived == 2801);
  CHECK(s.mean_matings() == 3.0);
  CHECK(s.mean_reproductive_matings() == 1.0);  // Figure 4 (top)
  CHECK(s.mean_task_events() == 3.0);           // Figure 4 (bottom)
  CHECK(s.mean_steps_lived() == Approx(2801.0 / 3.0));
  CHECK(s.mean_reward() == 6.0);
  CHECK(s.mean_final_energy() == Approx(749.0 / 3.0));
  CHECK(s.survival_rate() == Approx(2.0 / 3.0));
}

TEST_CASE("observers: the concept, NullObserver and make_observer's two callables") {
  STATIC_REQUIRE(embevo::EvolutionObserver<embevo::NullObserver>);
  STATIC_REQUIRE_FALSE(embevo::EvolutionObserver<OnlyRecords>);  // on_generation_complete is required too
  std::vector<int> robots;
  std::vector<int> generations;
  auto observer = embevo::make_observer([&](const AgentRecord& r) { robots.push_back(r.robot); },
                                        [&](const GenerationSummary& s) { generations.push_back(s.generation); });
  STATIC_REQUIRE(embevo::EvolutionObserver<decltype(observer)>);
  observer.on_agent_record(AgentRecord{3, 0, 0, 0, 0, 0, 0, true, 0.0, 0.0, kGenotype});
  GenerationSummary s;
  s.generation = 7;
  observer.on_generation_complete(s);
  CHECK(robots == std::vector<int>{3});
  CHECK(generations == std::vector<int>{7});
}
