// A downstream client: a world of one's own under embevo's embodied-evolution scheduler (Algorithm 1 of
// Elfwing et al. 2011), written from README.md, docs/embodied_evolution.md, docs/genotype.md and docs/random.md.
//
// The world is an abstract foraging task. N_sub = 4 robots stand on a ring. In each step the agent controlling a
// robot finds food (+1 energy) with the probability its "forage" gene gives, and otherwise loses 1 energy; in
// alternate steps the pairs (0, 1), (2, 3) and (1, 2), (3, 0) meet, and a pair whose robots are both controlled
// mates with probability 0.2 (each side reports the other). The scheduler does the rest: E capped at E_max,
// death at E < 0, ReprodCond = E / E_max (Eq. 11), GenOps, the offspring list and the turnover. A second gene,
// "neutral", does nothing: it only rides along.
//
// The agents keep their AgentId from make_agent; the world's per-agent bookkeeping is indexed by the ids the
// scheduler passes (never by counting calls), and the generation hook records each robot's generations.
//
// Checks (exit code 1 with one line if any fails):
//  - the ids: every agent's id from make_agent is the one begin_lifetime gets, and robot r's slot holds an agent
//    of robot r; begin_generation(r, g) comes in order g = 0, 1, 2, ... before the lifetimes of g, and every
//    agent of r has begun exactly g + 1 lifetimes once r is in generation g;
//  - the result: N_sub x N_va genotypes in the final population, N_va per robot, each of the layout's size with
//    every gene inside its bounds [0, 1]; one generation summary per generation, in order;
//  - selection: over 5 seeded runs, the mean "forage" gene over the last 10 of 40 generations exceeds that of
//    generation 0 (random genes, mean about 0.5) by at least 0.25 on average over the runs, and by more than 0 in
//    every run. Foraging is the only way to keep energy, and energy is what makes a mating reproductive (Eq. 11).
//    The margin against drift, measured with a scratch copy of this file in which food came with probability
//    0.7 whatever the gene: over 20 other seeds the gene moved by -0.01 on average (standard deviation 0.16 per
//    run, so about 0.07 for a mean of 5 runs: 0.25 is 3.7 of them; this file's 5 seeds give +0.15), while with
//    selection it rose by 0.39 on average over those 20 seeds (0.31 at least) and by 0.40 over this file's 5;
//  - reproducibility: the same seeds give the same final population, gene trend and step counts, bit for bit;
//    another scheduler seed gives another final population.
#include <embevo/embevo.hpp>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace {

constexpr int kRobots = 4;
constexpr int kAgents = 20;  // N_va (the paper's)
constexpr int kSeeds = 5;
constexpr int kGenerations = 40;
constexpr double kMeetProbability = 0.2;

[[noreturn]] void fail(const std::string& what) {
  std::printf("custom_world: FAIL: %s\n", what.c_str());
  std::exit(1);
}

embevo::GenotypeLayout make_layout() {
  embevo::GenotypeLayout layout;
  layout.add("forage", 1, embevo::UniformInit{0.0, 1.0}, embevo::Bounds::both(0.0, 1.0))
      .add("neutral", 1, embevo::UniformInit{0.0, 1.0}, embevo::Bounds::both(0.0, 1.0));
  return layout;
}

class ForagingWorld {
 public:
  struct Agent {
    embevo::AgentId id;
    double forage = 0.0;  // P(food) per step, from the genotype
  };

  ForagingWorld(const embevo::GenotypeLayout& layout, std::uint64_t seed) : layout_(layout) {
    // The world's own streams, in a domain of their own (docs/random.md, "Known collision").
    constexpr auto kRobotStreams = embevo::stream_domain("clients.foraging.robot");
    constexpr auto kMeetStreams = embevo::stream_domain("clients.foraging.meet");
    for (int r = 0; r < kRobots; ++r) robot_rng_.emplace_back(embevo::stream_seed(seed, kRobotStreams, r));
    meet_rng_ = embevo::Rng(embevo::stream_seed(seed, kMeetStreams));
    lifetimes_.assign(kRobots, std::vector<int>(kAgents, 0));
  }

  int num_robots() const { return kRobots; }

  Agent make_agent(embevo::AgentId id) { return Agent{id, 0.0}; }

  void begin_generation(int robot, int generation) {
    if (generation != robot_generation_[robot] + 1) {
      fail("begin_generation(" + std::to_string(robot) + ", " + std::to_string(generation) + ") after generation " +
           std::to_string(robot_generation_[robot]));
    }
    robot_generation_[robot] = generation;
  }

  void begin_lifetime(Agent& a, const embevo::Genotype& g, embevo::AgentId id) {
    if (!(a.id == id)) fail("begin_lifetime got another agent's id");
    int& count = lifetimes_[id.robot][id.index];
    ++count;
    if (count != robot_generation_[id.robot] + 1) {
      fail("agent " + std::to_string(id.robot) + "/" + std::to_string(id.index) + " begins lifetime " +
           std::to_string(count) + " in its robot's generation " + std::to_string(robot_generation_[id.robot]));
    }
    a.forage = layout_.view(g, "forage")[0];
  }

  void step(std::span<embevo::RobotSlot<Agent>> slots) {
    for (int r = 0; r < kRobots; ++r) {
      embevo::RobotSlot<Agent>& slot = slots[r];
      if (slot.agent == nullptr) continue;
      if (slot.agent->id.robot != r) fail("robot " + std::to_string(r) + " is controlled by another robot's agent");
      const bool found = embevo::bernoulli(robot_rng_[r], slot.agent->forage);
      slot.outcome.energy_delta = found ? 1.0 : -1.0;
      slot.outcome.reward = found ? 1.0 : 0.0;
      slot.outcome.task_events = found ? 1 : 0;
    }
    for (int r = static_cast<int>(steps_ % 2); r < kRobots; r += 2) {
      const int partner = (r + 1) % kRobots;
      if (slots[r].agent == nullptr || slots[partner].agent == nullptr) continue;
      if (embevo::bernoulli(meet_rng_, kMeetProbability)) {
        slots[r].outcome.mating_partner = partner;
        slots[partner].outcome.mating_partner = r;
      }
    }
    ++steps_;
  }

  int lifetimes(embevo::AgentId id) const { return lifetimes_[id.robot][id.index]; }
  int robot_generation(int robot) const { return robot_generation_[robot]; }

 private:
  const embevo::GenotypeLayout& layout_;
  std::vector<embevo::Rng> robot_rng_;
  embevo::Rng meet_rng_{0};
  std::vector<std::vector<int>> lifetimes_;
  std::vector<int> robot_generation_ = std::vector<int>(kRobots, -1);  // set by the hook
  std::int64_t steps_ = 0;
};
static_assert(embevo::EmbodiedWorld<ForagingWorld>);
static_assert(embevo::GenerationHookWorld<ForagingWorld>);

struct Outcome {
  std::vector<embevo::Genotype> final_population;
  std::vector<double> mean_forage;  // per generation, over its N_sub x N_va records
  std::vector<double> mean_neutral;
  std::int64_t agent_steps = 0;
};

Outcome evolve(std::uint64_t world_seed, std::uint64_t evolution_seed) {
  const embevo::GenotypeLayout layout = make_layout();
  ForagingWorld world(layout, world_seed);

  embevo::EmbodiedEvolutionConfig config;
  config.num_virtual_agents = kAgents;
  config.num_time_sharings = 2;
  config.time_sharing_steps = 25;
  config.initial_energy = 25.0;
  config.max_energy = 50.0;
  config.generations = kGenerations;

  Outcome out;
  std::vector<double> forage_sum(kGenerations, 0.0);
  std::vector<double> neutral_sum(kGenerations, 0.0);
  std::vector<int> records(kGenerations, 0);
  int summaries = 0;
  auto observer = embevo::make_observer(
      [&](const embevo::AgentRecord& r) {
        if (r.generation < 0 || r.generation >= kGenerations) {
          fail("a record of generation " + std::to_string(r.generation));
        }
        forage_sum[r.generation] += layout.view(r.genotype, "forage")[0];
        neutral_sum[r.generation] += layout.view(r.genotype, "neutral")[0];
        ++records[r.generation];
      },
      [&](const embevo::GenerationSummary& s) {
        if (s.generation != summaries) fail("summary of generation " + std::to_string(s.generation) + " out of order");
        ++summaries;
      });
  embevo::EmbodiedEvolution evo(world, layout, config, evolution_seed, embevo::EnergyProportionalReproduction{},
                                observer);
  const embevo::EvolutionResult result = evo.run();

  if (summaries != kGenerations) {
    fail(std::to_string(summaries) + " generation summaries, expected " + std::to_string(kGenerations));
  }
  for (int g = 0; g < kGenerations; ++g) {
    if (records[g] != kRobots * kAgents) {
      fail("generation " + std::to_string(g) + " has " + std::to_string(records[g]) + " agent records");
    }
    out.mean_forage.push_back(forage_sum[g] / records[g]);
    out.mean_neutral.push_back(neutral_sum[g] / records[g]);
  }
  if (result.num_robots != kRobots) fail("the result has " + std::to_string(result.num_robots) + " robots");
  if (result.final_population.size() != static_cast<std::size_t>(kRobots * kAgents)) {
    fail("the final population has " + std::to_string(result.final_population.size()) + " genotypes, expected " +
         std::to_string(kRobots * kAgents));
  }
  for (int r = 0; r < kRobots; ++r) {
    if (result.subpopulation(r).size() != static_cast<std::size_t>(kAgents)) {
      fail("robot " + std::to_string(r) + "'s final subpopulation has " +
           std::to_string(result.subpopulation(r).size()) + " genotypes");
    }
    for (int n = 0; n < kAgents; ++n) {
      if (world.lifetimes({r, n}) != world.robot_generation(r) + 1) fail("an agent missed a lifetime");
    }
  }
  for (const embevo::Genotype& g : result.final_population) {
    if (g.size() != static_cast<std::size_t>(layout.size())) {
      fail("a final genotype has " + std::to_string(g.size()) + " genes");
    }
    for (double gene : g) {
      if (!(gene >= 0.0 && gene <= 1.0)) fail("a final gene " + std::to_string(gene) + " is outside [0, 1]");
    }
  }
  out.final_population = result.final_population;
  out.agent_steps = result.agent_steps;
  return out;
}

double mean_of_last(const std::vector<double>& v, int n) {
  double sum = 0.0;
  for (int i = static_cast<int>(v.size()) - n; i < static_cast<int>(v.size()); ++i) sum += v[i];
  return sum / n;
}

}  // namespace

int main() {
  double rise_sum = 0.0;
  double neutral_change_sum = 0.0;
  std::string trend;
  Outcome first;
  for (int k = 0; k < kSeeds; ++k) {
    const std::uint64_t run_seed = embevo::derive_seed(13, static_cast<std::uint64_t>(k));
    Outcome run = evolve(embevo::derive_seed(run_seed, 0), embevo::derive_seed(run_seed, 1));
    const double rise = mean_of_last(run.mean_forage, 10) - run.mean_forage.front();
    if (!(rise > 0.0)) fail("run " + std::to_string(k) + ": the forage gene fell by " + std::to_string(-rise));
    rise_sum += rise;
    neutral_change_sum += mean_of_last(run.mean_neutral, 10) - run.mean_neutral.front();
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%s%.3f->%.3f", k == 0 ? "" : ", ", run.mean_forage.front(),
                  mean_of_last(run.mean_forage, 10));
    trend += buffer;
    if (k == 0) first = std::move(run);
  }
  const double mean_rise = rise_sum / kSeeds;
  std::printf(
      "custom_world: forage gene, generation 0 -> generations %d-%d, per run: %s; mean rise %.3f (neutral gene "
      "%+.3f); %lld agent-steps per run\n",
      kGenerations - 10, kGenerations - 1, trend.c_str(), mean_rise, neutral_change_sum / kSeeds,
      static_cast<long long>(first.agent_steps));
  if (!(mean_rise >= 0.25)) {
    fail("the forage gene rose by " + std::to_string(mean_rise) + " on average, expected >= 0.25");
  }

  // The same seeds again, and another scheduler seed.
  const std::uint64_t run_seed = embevo::derive_seed(13, 0);
  const Outcome again = evolve(embevo::derive_seed(run_seed, 0), embevo::derive_seed(run_seed, 1));
  if (again.final_population != first.final_population || again.mean_forage != first.mean_forage ||
      again.mean_neutral != first.mean_neutral || again.agent_steps != first.agent_steps) {
    fail("the same seeds gave different results");
  }
  const Outcome other = evolve(embevo::derive_seed(run_seed, 0), embevo::derive_seed(run_seed, 1) + 1);
  if (other.final_population == first.final_population) fail("another scheduler seed gave the same final population");
  return 0;
}
