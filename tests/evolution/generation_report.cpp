// The scheduler's reporting (include/embevo/evolution/generation_report.hpp): records at once, a generation's
// summary only when every robot has completed it, in order, and nothing beyond the reported generations.
#include <embevo/evolution/generation_report.hpp>

#include <embevo/evolution/genotype.hpp>

#include <catch2/catch.hpp>

#include <utility>
#include <vector>

using embevo::AgentRecord;
using embevo::GenerationReport;
using embevo::GenerationSummary;

namespace {

struct Log {
  std::vector<std::pair<int, int>> records;  // (robot, generation) in arrival order
  std::vector<GenerationSummary> summaries;
  void on_agent_record(const AgentRecord& r) { records.emplace_back(r.robot, r.generation); }
  void on_generation_complete(const GenerationSummary& s) { summaries.push_back(s); }
};

const embevo::Genotype kGenotype{0.5};

// Agent `index` of `robot` in `generation`, with `matings` matings of which one is reproductive, 2 captures,
// 10 steps, E = 100 * index.
AgentRecord record(int robot, int index, int generation, int matings, bool survived = true) {
  return AgentRecord{robot, index, generation, matings, 1, 2, 10, survived, 100.0 * index, 0.5, kGenotype};
}

}  // namespace

TEST_CASE("records go to the observer at once, a summary when every robot has completed the generation") {
  GenerationReport<Log> report(3);
  // Robot 0 ends generations 0 and 1 before robot 1 ends its generation 0 (asynchronous turnover).
  report.record(record(0, 0, 0, 1));
  report.record(record(0, 1, 0, 3, false));
  report.complete(0, 20);  // robot 1 has completed nothing yet
  report.record(record(0, 0, 1, 5));
  report.record(record(0, 1, 1, 7));
  CHECK(report.observer().records.size() == 4);
  CHECK(report.observer().summaries.empty());
  report.record(record(1, 0, 0, 2));
  report.record(record(1, 1, 0, 0));
  report.complete(1, 40);  // every robot has completed generation 0
  const Log& log = report.observer();
  REQUIRE(log.summaries.size() == 1);
  const GenerationSummary& g0 = log.summaries[0];
  CHECK(g0.generation == 0);
  CHECK(g0.agents == 4);
  CHECK(g0.survivors == 3);
  CHECK(g0.matings == 1 + 3 + 2 + 0);
  CHECK(g0.reproductive_matings == 4);
  CHECK(g0.task_events == 8);
  CHECK(g0.steps_lived == 40);
  CHECK(g0.final_energy_sum == 0.0 + 100.0 + 0.0 + 100.0);
  CHECK(g0.reward_sum == 2.0);
  CHECK(g0.agent_steps == 40);  // stamped when completed, not when recorded
  CHECK(g0.mean_matings() == 1.5);
  // Generation 1 waits for robot 1.
  report.record(record(1, 0, 1, 4));
  report.record(record(1, 1, 1, 4));
  report.complete(2, 55);
  REQUIRE(log.summaries.size() == 2);
  CHECK(log.summaries[1].generation == 1);
  CHECK(log.summaries[1].matings == 5 + 7 + 4 + 4);
  CHECK(log.summaries[1].agent_steps == 55);
  const std::vector<std::pair<int, int>> order{{0, 0}, {0, 0}, {0, 1}, {0, 1}, {1, 0}, {1, 0}, {1, 1}, {1, 1}};
  CHECK(log.records == order);
}

TEST_CASE("completing several generations at once emits their summaries in order; nothing twice") {
  GenerationReport<Log> report(5);
  for (int g = 0; g < 3; ++g) report.record(record(0, 0, g, g));
  report.complete(3, 99);
  const Log& log = report.observer();
  REQUIRE(log.summaries.size() == 3);
  for (int g = 0; g < 3; ++g) {
    CHECK(log.summaries[static_cast<std::size_t>(g)].generation == g);
    CHECK(log.summaries[static_cast<std::size_t>(g)].matings == g);
    CHECK(log.summaries[static_cast<std::size_t>(g)].agent_steps == 99);
  }
  report.complete(3, 120);
  CHECK(log.summaries.size() == 3);
}

TEST_CASE("generations at or beyond the reported count are dropped: records and summaries") {
  GenerationReport<Log> report(2);
  CHECK(report.generations() == 2);
  report.record(record(0, 0, 0, 1));
  report.record(record(0, 0, 1, 1));
  report.record(record(0, 0, 2, 1));  // a finished robot running on
  report.record(record(0, 0, 3, 1));
  report.complete(4, 10);
  const Log& log = report.observer();
  CHECK(log.records.size() == 2);
  REQUIRE(log.summaries.size() == 2);
  CHECK(log.summaries[1].generation == 1);
}
