// The embodied-evolution scheduler: N_sub robots, each hosting a subpopulation of N_va virtual agents that
// take turns controlling it by time-sharing, with the paper's distributed selection (potential offspring from
// reproductive matings, random selection from the offspring list O) or the centralized baseline.
//
// Paper: Elfwing, Uchibe, Doya & Christensen (2011).
//  - Algorithm 1 (Appendix A), run in every robot:
//      line 1        initial genotypes G at random                      -> constructor
//      lines 3-7     Theta <- 0 (World::begin_lifetime), O <- [], A_n <- true, E_n <- E_init -> start_generation()
//      lines 8-11    for i = 1..N_ts, the live agents in random order, T_ts steps each      -> next_time_sharing()
//      line 12       Controller(): the World's step; E_n <- min(E_n + dE, E_max) (UpdateEnergy, Algorithm 2
//                    line 13; the cap is kept here)                                          -> run_step()
//      lines 13-15   ExistGen(G_rec) & ReprodCond(E_n, E_max) -> O += GenOps(G_n, G_rec)  -> run_step()
//      lines 16-18   E_n < 0 -> A_n <- false, stop this agent's evaluation                  -> run_step()
//      lines 19-21   G <- min(N_va, |O|) offspring drawn from O without replacement, the rest random
//                                                                   -> OffspringList::turn_over (offspring_list.hpp)
//  - Section 2.1: asynchronous; every robot turns over its own generation as soon as all its agents have
//    survived a full lifetime (N_ts x T_ts steps) or died. The mating scheme is asymmetric: each side of a
//    mating applies ReprodCond() for itself and only ever adds offspring to its own O.
//  - Section 3.5: the constants N_va = 20, N_ts = 3, T_ts = 400, E_init = 400, E_max = 500, 400 generations.
//  - Section 3.6: centralized selection: no O; when every agent of every robot has been evaluated, fitness =
//    number of reproductive matings, embevo::centralized_selection over all N_sub x N_va genotypes, and the new
//    population is placed into the robots in its (random) order; all robots start the next generation together.
//  - Section 4.1 / Figure 4: what a run reports, per agent and per generation -> GenerationReport
//    (generation_report.hpp) and the observer (observer.hpp).
//
// Modelling decisions (see docs/embodied_evolution.md):
//  - Generations are counted from 0. A robot that has completed config.generations generations keeps running
//    (embodied selection) until every robot has, so the arena keeps N_sub active robots; its later generations
//    are neither reported to the observer nor counted.
//  - Centralized selection: a robot whose agents are all done is idle (slot.agent == nullptr) until every
//    robot is done; the world decides what an idle body does (the survival world: it stands still). Agents die
//    at E < 0 as in Algorithm 1; a dead agent's fitness is what it reached before dying.
//  - An agent cannot reproduce in the step it dies under Eq. 11 (E < 0 gives p_mate = 0), but the order of
//    Algorithm 1 is kept for any other ReprodCond(): lines 13-15 come before lines 16-18.
//  - A mating is counted for the agent controlling robot r when the world reports a partner robot that is
//    controlled in the same step; G_rec is the partner's controlling agent's genotype, read before any robot
//    turns over in that step.
//  - What the world reports is checked in every build (run_step): a partner that is the robot itself, not a
//    robot index, or an idle robot, and a NaN energy change, throw std::logic_error before the scheduler's state
//    changes. Each check is one compare per robot and step.
#pragma once

#include <embevo/checkpoint/state_stream.hpp>
#include <embevo/evolution/centralized_selection.hpp>
#include <embevo/evolution/config.hpp>
#include <embevo/evolution/generation_report.hpp>
#include <embevo/evolution/genetic_operators.hpp>
#include <embevo/evolution/genotype.hpp>
#include <embevo/evolution/observer.hpp>
#include <embevo/evolution/offspring_list.hpp>
#include <embevo/evolution/reproduction_condition.hpp>
#include <embevo/evolution/streams.hpp>
#include <embevo/evolution/world.hpp>
#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <concepts>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace embevo {

// SelectionScheme, EmbodiedEvolutionConfig and validate(config, robots, genes) are in config.hpp.

// What a finished run leaves (EmbodiedEvolution::run): the evolved population, as pagmo's evolve returns the
// population, and the run's counters.
struct EvolutionResult {
  std::vector<Genotype> final_population;  // final_subpopulation(r) of every robot, robot-major (N_sub x N_va)
  int num_robots = 0;                      // N_sub
  int num_virtual_agents = 0;              // N_va
  std::int64_t agent_steps = 0;            // EmbodiedEvolution::agent_steps()
  std::int64_t world_steps = 0;            // EmbodiedEvolution::world_steps()

  // Robot r's evolved subpopulation (index = agent index).
  [[nodiscard]] std::span<const Genotype> subpopulation(int r) const noexcept {
    const auto n = static_cast<std::size_t>(num_virtual_agents);
    return {final_population.data() + static_cast<std::size_t>(r) * n, n};
  }
};

// Algorithm 1 over a World's N_sub robots (the header comment maps every line); ReprodCond() and the observer are
// template parameters, called directly.
template <EmbodiedWorld World, class Reproduction = EnergyProportionalReproduction, class Observer = NullObserver>
  requires ReproductionCondition<Reproduction> && EvolutionObserver<Observer>
class EmbodiedEvolution {
 public:
  using Agent = typename World::Agent;
  using Slot = RobotSlot<Agent>;

  // Draws the initial genotypes (Algorithm 1 line 1) from the global stream, allocates N_sub x N_va agents
  // with world.make_agent({r, n}) (robot-major: robot 0's agents 0..N_va-1 first) and starts generation 0 in every
  // robot (world.begin_generation(r, 0) if the world has it, then begin_lifetime for each agent). The engines come
  // from `seed` as streams.hpp names them (robot r's: derive_seed(seed, r), as a world's own per-robot streams
  // would be if given the same seed: give the world another). The scheduler keeps a pointer to the world (it
  // must outlive the scheduler) and its own copy of the layout. Throws
  // InvalidField (a std::invalid_argument, config.hpp) for an invalid configuration:
  // validate(config, world.num_robots(), layout.size()).
  EmbodiedEvolution(World& world, GenotypeLayout layout, EmbodiedEvolutionConfig config, std::uint64_t seed,
                    Reproduction reproduction = {}, Observer observer = {})
      : world_(&world),
        layout_(std::move(layout)),
        config_(checked(config, static_cast<int>(world.num_robots()), layout_.size())),
        ops_(config_.genetic_operators),
        reproduction_(std::move(reproduction)),
        report_(config_.generations, std::move(observer)),
        num_robots_(static_cast<int>(world.num_robots())),
        global_rng_(evolution_streams::global_seed(seed)) {
    const int n_va = config_.num_virtual_agents;
    const auto total = static_cast<std::size_t>(num_robots_) * static_cast<std::size_t>(n_va);

    genotypes_.reserve(total);
    for (std::size_t i = 0; i < total; ++i) genotypes_.push_back(layout_.random(global_rng_));
    agents_.reserve(total);
    for (int r = 0; r < num_robots_; ++r) {
      for (int n = 0; n < n_va; ++n) agents_.push_back(world_->make_agent(AgentId{r, n}));
    }
    energy_.assign(total, config_.initial_energy);
    alive_.assign(total, 1);
    stats_.assign(total, AgentStats{});
    order_.assign(total, 0);
    fitness_.assign(total, 0.0);
    final_genotypes_.resize(total);

    robots_.resize(static_cast<std::size_t>(num_robots_));
    offspring_.resize(static_cast<std::size_t>(num_robots_));
    slots_.resize(static_cast<std::size_t>(num_robots_));
    for (int r = 0; r < num_robots_; ++r) {
      robot(r).rng = Rng(evolution_streams::robot_seed(seed, r));
      if (config_.selection == SelectionScheme::embodied) {
        offspring_[static_cast<std::size_t>(r)].reserve(static_cast<std::size_t>(4 * n_va));
      }
      start_generation(r);
    }
  }

  // The same with the default ReprodCond() (Eq. 11) and an observer: no placeholder for the reproduction
  // condition. `EmbodiedEvolution evo(world, layout, config, seed, observer)` deduces the observer's type.
  EmbodiedEvolution(World& world, GenotypeLayout layout, EmbodiedEvolutionConfig config, std::uint64_t seed,
                    Observer observer)
    requires(!std::same_as<Observer, Reproduction>)
      : EmbodiedEvolution(world, std::move(layout), std::move(config), seed, Reproduction{}, std::move(observer)) {}

  // Replaces the initial genotypes (Algorithm 1 line 1) with given ones, robot-major (robot r's agents are
  // population[r * N_va .. (r + 1) * N_va)), and restarts generation 0 in every robot. Only before the first
  // step. Used to continue an evolution elsewhere (Section 5: two subpopulations moved to a smaller arena).
  // Throws std::logic_error after the first step, and std::invalid_argument (changing nothing) unless there are
  // N_sub x N_va genotypes, each of the layout's size with every gene inside its bounds (not NaN).
  void set_population(std::span<const Genotype> population) {
    if (agent_steps_ != 0) throw std::logic_error("EmbodiedEvolution::set_population: only before the first step");
    if (population.size() != genotypes_.size()) {
      throw std::invalid_argument("EmbodiedEvolution::set_population: expected N_sub x N_va = " +
                                  std::to_string(genotypes_.size()) + " genotypes (got " +
                                  std::to_string(population.size()) + ")");
    }
    for (std::size_t i = 0; i < population.size(); ++i) check_genes(i, population[i]);
    std::copy(population.begin(), population.end(), genotypes_.begin());
    for (int r = 0; r < num_robots_; ++r) start_generation(r);
  }

  EmbodiedEvolution(const EmbodiedEvolution&) = delete;
  EmbodiedEvolution& operator=(const EmbodiedEvolution&) = delete;
  EmbodiedEvolution(EmbodiedEvolution&&) = default;  // the world is referred to, never owned
  EmbodiedEvolution& operator=(EmbodiedEvolution&&) = default;

  // One step of every robot (Algorithm 1 lines 12-18 in each robot), then the time-sharing bookkeeping
  // (lines 8-11) and, for robots whose agents are all done, the end of the generation (lines 19-21).
  // Throws std::logic_error, before changing any energy, count or list, if the world reported for a controlled
  // robot a NaN energy_delta or a mating_partner that is not -1 or the index of another, controlled robot.
  void run_step() {
    const double e_max = config_.max_energy;

    // Every robot acts under its current agent (robots act simultaneously).
    for (int r = 0; r < num_robots_; ++r) {
      Slot& slot = slots_[static_cast<std::size_t>(r)];
      const int n = robot(r).current;
      if (n >= 0) {
        const std::size_t i = flat(r, n);
        slot.agent = &agents_[i];
        slot.genotype = &genotypes_[i];
        slot.energy = energy_[i];
        slot.first_step = robot(r).first_step;
      } else {
        slot.agent = nullptr;
        slot.genotype = nullptr;
        slot.energy = 0.0;
        slot.first_step = false;
      }
      slot.max_energy = e_max;
      slot.outcome = StepOutcome{};
    }
    world_->step(std::span<Slot>(slots_));
    ++world_steps_;
    // What the world reported, checked in every build before anything changes (world.hpp).
    for (std::size_t r = 0; r < slots_.size(); ++r) {
      if (slots_[r].agent != nullptr) check_step_outcome(std::span<const Slot>(slots_), r, "EmbodiedEvolution");
    }

    // UpdateEnergy, reproduction and death. No genotype changes here, so every G_rec read below is the
    // genotype that controlled the partner robot during this step.
    for (int r = 0; r < num_robots_; ++r) {
      const Slot& slot = slots_[static_cast<std::size_t>(r)];
      if (slot.agent == nullptr) continue;
      RobotState& rs = robot(r);
      const std::size_t i = flat(r, rs.current);
      const StepOutcome& out = slot.outcome;

      ++agent_steps_;
      AgentStats& st = stats_[i];
      ++st.steps_lived;
      st.task_events += out.task_events;
      st.reward_sum += out.reward;

      double& energy = energy_[i];
      energy = updated_energy(energy, out.energy_delta, e_max);  // Algorithm 2 line 13

      if (out.mating_partner >= 0) {  // ExistGen(G_rec), Algorithm 1 line 13
        const Genotype& received = *slots_[static_cast<std::size_t>(out.mating_partner)].genotype;  // checked
        ++st.matings;
        if (reproduction_(energy, e_max, rs.rng)) {  // ReprodCond(), line 13
          ++st.reproductive_matings;
          if (config_.selection == SelectionScheme::embodied) {
            offspring_[static_cast<std::size_t>(r)].append(genotypes_[i], received, ops_, layout_, rs.rng);
          }
        }
      }

      if (energy_depleted(energy)) alive_[i] = 0;  // lines 16-17
    }

    // Time-sharing bookkeeping, only for the robots that acted in this step.
    for (int r = 0; r < num_robots_; ++r) {
      if (slots_[static_cast<std::size_t>(r)].agent == nullptr) continue;
      RobotState& rs = robot(r);
      rs.first_step = false;
      --rs.steps_left;
      if (rs.steps_left == 0 || alive_[flat(r, rs.current)] == 0) next_time_sharing(r);  // line 18: break
    }
    if (config_.selection == SelectionScheme::centralized && all_robots_waiting()) centralized_turnover();
  }

  // True when every robot has completed config().generations generations.
  [[nodiscard]] bool finished() const noexcept { return completed_generations_ >= config_.generations; }

  // Runs to termination; returns the evolved population (final_population()) and the counters.
  EvolutionResult run() {
    while (!finished()) run_step();
    return result();
  }

  // Runs to termination, calling progress(completed_generations, agent_steps) each time every robot has
  // completed one more generation; returns what run() returns.
  template <class Progress>
  EvolutionResult run(Progress&& progress) {
    int reported = completed_generations_;
    while (!finished()) {
      run_step();
      if (completed_generations_ != reported) {
        reported = completed_generations_;
        progress(std::min(reported, config_.generations), agent_steps_);
      }
    }
    return result();
  }

  // The run's whole state between two steps, for checkpoints (checkpoint/state_stream.hpp): the engines, every
  // genotype, energy, alive flag and counter, each robot's time-sharing order and position, the offspring lists,
  // the final subpopulations saved so far, the pending generation summaries and the observer's state, every
  // agent's controller state (World::save_agent) and the world's (World::save_state). A scheduler built with the
  // same world configuration, layout, config and seed, given the saved state by load_state, continues bit for bit
  // as the saved one would have: the same steps, draws, records and result.
  void save_state(StateWriter& out) const
    requires CheckpointableWorld<World>
  {
    static_assert(std::is_trivially_copyable_v<Reproduction> || std::is_empty_v<Reproduction>,
                  "save_state writes ReprodCond() as its bytes");
    out.put(kStateFormat);
    out.put(num_robots_);
    out.put(config_.num_virtual_agents);
    out.put(layout_.size());
    out.put(global_rng_);
    for (const Genotype& g : genotypes_) out.put_span(std::span<const double>(g));
    for (const Genotype& g : final_genotypes_) out.put_span(std::span<const double>(g));
    out.put_raw(std::span<const double>(energy_));
    out.put_raw(std::span<const unsigned char>(alive_));
    out.put_raw(std::span<const AgentStats>(stats_));
    out.put_raw(std::span<const int>(order_));
    for (const RobotState& rs : robots_) rs.save_state(out);
    for (const OffspringList& o : offspring_) o.save_state(out);
    out.put(completed_generations_);
    out.put(agent_steps_);
    out.put(world_steps_);
    if constexpr (!std::is_empty_v<Reproduction>) out.put(reproduction_);
    report_.save_state(out);
    for (const Agent& a : agents_) world_->save_agent(a, out);
    world_->save_state(out);
  }

  // Restores what save_state wrote (see there). Throws StateError if the state is of another number of robots,
  // agents or genes, or short; the scheduler is then unusable.
  void load_state(StateReader& in)
    requires CheckpointableWorld<World>
  {
    expect_saved(in.get<int>("EmbodiedEvolution format"), kStateFormat, "EmbodiedEvolution format");
    expect_saved(in.get<int>("EmbodiedEvolution robots"), num_robots_, "EmbodiedEvolution robots");
    expect_saved(in.get<int>("EmbodiedEvolution agents"), config_.num_virtual_agents, "EmbodiedEvolution agents");
    expect_saved(in.get<int>("EmbodiedEvolution genes"), layout_.size(), "EmbodiedEvolution genes");
    in.get_into(global_rng_, "EmbodiedEvolution");
    const auto genes = static_cast<std::size_t>(layout_.size());
    for (Genotype& g : genotypes_) in.get_exact(std::span<double>(g), "EmbodiedEvolution genotype");
    for (Genotype& g : final_genotypes_) in.get_vector(g, genes, "EmbodiedEvolution final genotype");
    in.get_raw(std::span<double>(energy_), "EmbodiedEvolution energies");
    in.get_raw(std::span<unsigned char>(alive_), "EmbodiedEvolution alive flags");
    in.get_raw(std::span<AgentStats>(stats_), "EmbodiedEvolution counters");
    in.get_raw(std::span<int>(order_), "EmbodiedEvolution orders");
    for (RobotState& rs : robots_) rs.load_state(in);
    for (OffspringList& o : offspring_) o.load_state(in, genes);
    in.get_into(completed_generations_, "EmbodiedEvolution");
    in.get_into(agent_steps_, "EmbodiedEvolution");
    in.get_into(world_steps_, "EmbodiedEvolution");
    if constexpr (!std::is_empty_v<Reproduction>) in.get_into(reproduction_, "EmbodiedEvolution");
    report_.load_state(in);
    for (int r = 0; r < num_robots_; ++r) {
      for (int n = 0; n < config_.num_virtual_agents; ++n) {
        const std::size_t i = flat(r, n);
        world_->load_agent(agents_[i], genotypes_[i], AgentId{r, n}, in);
      }
    }
    world_->load_state(in);
  }

  // N_sub, the world's num_robots().
  [[nodiscard]] int num_robots() const noexcept { return num_robots_; }
  // The configuration and the genotype layout the scheduler was built with.
  [[nodiscard]] const EmbodiedEvolutionConfig& config() const noexcept { return config_; }
  [[nodiscard]] const GenotypeLayout& layout() const noexcept { return layout_; }
  // GenOps() with config().genetic_operators.
  [[nodiscard]] const GeneticOperators& genetic_operators() const noexcept { return ops_; }

  // Generations robot r has completed (the index of its current generation).
  [[nodiscard]] int generation(int r) const noexcept { return robot(r).generation; }
  // Generations every robot has completed (the minimum over the robots).
  [[nodiscard]] int completed_generations() const noexcept { return completed_generations_; }

  // Robot-steps executed under an agent (idle robots not counted), and calls of World::step.
  [[nodiscard]] std::int64_t agent_steps() const noexcept { return agent_steps_; }
  [[nodiscard]] std::int64_t world_steps() const noexcept { return world_steps_; }

  // The current genotypes of robot r's subpopulation (index = agent index), and of all robots (robot-major).
  [[nodiscard]] std::span<const Genotype> subpopulation(int r) const noexcept {
    return {genotypes_.data() + flat(r, 0), static_cast<std::size_t>(config_.num_virtual_agents)};
  }
  [[nodiscard]] std::span<const Genotype> population() const noexcept { return genotypes_; }

  // The subpopulation robot r created when it completed its last counted generation (the evolved population
  // after config().generations generations); empty until then.
  [[nodiscard]] std::span<const Genotype> final_subpopulation(int r) const noexcept {
    if (robot(r).generation < config_.generations) return {};
    return {final_genotypes_.data() + flat(r, 0), static_cast<std::size_t>(config_.num_virtual_agents)};
  }
  // Every robot's final_subpopulation, robot-major, once finished(); empty before.
  [[nodiscard]] std::span<const Genotype> final_population() const noexcept {
    if (!finished()) return {};
    return final_genotypes_;
  }

  // Robot r's current list of potential offspring O (always empty under centralized selection).
  [[nodiscard]] std::span<const Genotype> offspring(int r) const noexcept {
    return offspring_[static_cast<std::size_t>(r)].entries();
  }

  // The agent controlling robot r now (its index in the subpopulation), or -1 if the robot is idle.
  [[nodiscard]] int controlling_agent(int r) const noexcept { return robot(r).current; }
  // Agent n of robot r (as made by the world's make_agent({r, n})), its energy E and its alive flag A.
  [[nodiscard]] const Agent& agent(int r, int n) const noexcept { return agents_[flat(r, n)]; }
  [[nodiscard]] double energy(int r, int n) const noexcept { return energy_[flat(r, n)]; }
  [[nodiscard]] bool alive(int r, int n) const noexcept { return alive_[flat(r, n)] != 0; }
  // Robot r's agent n's reproductive matings in its current generation so far (matings for which ReprodCond()
  // held, Algorithm 1 line 13); reset when the robot starts a new generation.
  [[nodiscard]] int reproductive_matings(int r, int n) const noexcept {
    return stats_[flat(r, n)].reproductive_matings;
  }
  // The time-sharing round i (Algorithm 1 line 8) of robot r's current or, while idle, last time-sharing.
  [[nodiscard]] int round(int r) const noexcept { return robot(r).round; }

  // The observer given to the constructor (it receives the records and summaries).
  [[nodiscard]] Observer& observer() noexcept { return report_.observer(); }
  [[nodiscard]] const Observer& observer() const noexcept { return report_.observer(); }
  // ReprodCond() (Algorithm 1 line 13).
  [[nodiscard]] const Reproduction& reproduction() const noexcept { return reproduction_; }

 private:
  // Genotype i of set_population: the layout's size, every gene inside its segment's bounds (not NaN).
  void check_genes(std::size_t i, const Genotype& g) const {
    if (static_cast<int>(g.size()) != layout_.size()) {
      throw std::invalid_argument("EmbodiedEvolution::set_population: genotype " + std::to_string(i) + " has " +
                                  std::to_string(g.size()) + " genes, the layout " + std::to_string(layout_.size()));
    }
    if (layout_.within_bounds(g)) return;
    for (const Segment& seg : layout_.segments()) {
      for (int k = 0; k < seg.size; ++k) {
        const double x = g[static_cast<std::size_t>(seg.offset + k)];
        if (seg.bounds.contains(x)) continue;
        throw std::invalid_argument("EmbodiedEvolution::set_population: genotype " + std::to_string(i) + ", gene " +
                                    std::to_string(seg.offset + k) + " (segment '" + seg.name + "') is " +
                                    detail::format_double(x) + ", outside its bounds [" +
                                    detail::format_double(seg.bounds.lower) + ", " +
                                    detail::format_double(seg.bounds.upper) + "]");
      }
    }
  }

  struct AgentStats {
    int matings = 0;
    int reproductive_matings = 0;
    int task_events = 0;
    int steps_lived = 0;
    double reward_sum = 0.0;
  };

  struct RobotState {
    Rng rng;                         // time-sharing orders, ReprodCond(), GenOps(), selection from O
    int generation = 0;              // completed generations
    int round = 0;                   // time-sharing round i of Algorithm 1 line 8 (1..N_ts), 0 before the first
    int order_size = 0;              // live agents in this round's order
    int position = 0;                // next position in the order
    int steps_left = 0;              // steps left in the current time-sharing
    int current = -1;                // controlling agent, -1 when idle
    bool first_step = false;         // the next step is the first of a time-sharing

    // Field by field, so that no padding byte is written (a state saved twice gives the same bytes).
    void save_state(StateWriter& out) const {
      out.put(rng);
      for (const int v : {generation, round, order_size, position, steps_left, current}) out.put(v);
      out.put(first_step);
    }
    void load_state(StateReader& in) {
      in.get_into(rng, "EmbodiedEvolution robot");
      for (int* v : {&generation, &round, &order_size, &position, &steps_left, &current}) {
        in.get_into(*v, "EmbodiedEvolution robot");
      }
      in.get_into(first_step, "EmbodiedEvolution robot");
    }
  };

  static const EmbodiedEvolutionConfig& checked(const EmbodiedEvolutionConfig& config, int num_robots, int genes) {
    validate(config, num_robots, genes);
    return config;
  }

  [[nodiscard]] std::size_t flat(int r, int n) const noexcept {
    assert(r >= 0 && r < num_robots_ && n >= 0 && n < config_.num_virtual_agents);
    return static_cast<std::size_t>(r) * static_cast<std::size_t>(config_.num_virtual_agents) +
           static_cast<std::size_t>(n);
  }
  [[nodiscard]] RobotState& robot(int r) noexcept { return robots_[static_cast<std::size_t>(r)]; }
  [[nodiscard]] const RobotState& robot(int r) const noexcept { return robots_[static_cast<std::size_t>(r)]; }

  // Algorithm 1 lines 3-7, then the first time-sharing.
  void start_generation(int r) {
    RobotState& rs = robot(r);
    detail::begin_generation(*world_, r, rs.generation);
    for (int n = 0; n < config_.num_virtual_agents; ++n) {
      const std::size_t i = flat(r, n);
      world_->begin_lifetime(agents_[i], genotypes_[i], AgentId{r, n});  // Theta <- 0
      alive_[i] = 1;
      energy_[i] = config_.initial_energy;
      stats_[i] = AgentStats{};
    }
    offspring_[static_cast<std::size_t>(r)].clear();  // O <- []
    rs.round = 0;
    rs.order_size = 0;
    rs.position = 0;
    next_time_sharing(r);
  }

  // Lines 8-11: the next live agent of this round's random order; when the order is exhausted, a fresh random
  // order of the live agents for the next round; after round N_ts (or with no agent left alive), the end of
  // the generation.
  void next_time_sharing(int r) {
    RobotState& rs = robot(r);
    int* order = order_.data() + flat(r, 0);
    for (;;) {
      if (rs.position < rs.order_size) {
        // The order holds the agents alive at the start of the round, and an agent can only die during its
        // own time-sharing, so every agent still ahead in the order is alive.
        const int n = order[rs.position++];
        assert(alive_[flat(r, n)] != 0);
        rs.current = n;
        rs.steps_left = config_.time_sharing_steps;
        rs.first_step = true;
        return;
      }
      if (rs.round == config_.num_time_sharings) break;
      ++rs.round;
      rs.order_size = 0;
      rs.position = 0;
      for (int n = 0; n < config_.num_virtual_agents; ++n) {
        if (alive_[flat(r, n)] != 0) order[rs.order_size++] = n;
      }
      if (rs.order_size == 0) break;
      shuffle(order, order + rs.order_size, rs.rng);
    }
    end_generation(r);
  }

  void end_generation(int r) {
    RobotState& rs = robot(r);
    rs.current = -1;
    rs.first_step = false;
    report_generation(r);
    if (config_.selection == SelectionScheme::embodied) {
      // Lines 19-21 (offspring_list.hpp).
      const std::span<Genotype> subpopulation(genotypes_.data() + flat(r, 0),
                                              static_cast<std::size_t>(config_.num_virtual_agents));
      offspring_[static_cast<std::size_t>(r)].turn_over(subpopulation, layout_, rs.rng);
      ++rs.generation;
      if (rs.generation == config_.generations) save_final_subpopulation(r);
      update_completed_generations();
      start_generation(r);
    }
    // Centralized: the robot waits, idle, until every robot is done (run_step calls centralized_turnover).
  }

  // Section 3.6, once every robot is done: fitness = reproductive matings, selection over the whole
  // population, the new population placed in its (random) order; then every robot starts the next generation.
  void centralized_turnover() {
    for (std::size_t i = 0; i < stats_.size(); ++i) fitness_[i] = stats_[i].reproductive_matings;
    std::vector<Genotype> next = centralized_selection(std::span<const Genotype>(genotypes_),
                                                       std::span<const double>(fitness_), layout_, ops_,
                                                       config_.centralized, global_rng_);
    assert(next.size() == genotypes_.size());
    genotypes_.swap(next);
    for (int r = 0; r < num_robots_; ++r) {
      ++robot(r).generation;
      if (robot(r).generation == config_.generations) save_final_subpopulation(r);
    }
    update_completed_generations();
    for (int r = 0; r < num_robots_; ++r) start_generation(r);
  }

  [[nodiscard]] bool all_robots_waiting() const noexcept {
    return std::all_of(robots_.begin(), robots_.end(), [](const RobotState& rs) { return rs.current < 0; });
  }

  // One AgentRecord per agent of robot r's ending generation (generation_report.hpp drops a finished robot's
  // extra generations).
  void report_generation(int r) {
    const int g = robot(r).generation;
    if (g >= config_.generations) return;
    for (int n = 0; n < config_.num_virtual_agents; ++n) {
      const std::size_t i = flat(r, n);
      const AgentStats& st = stats_[i];
      report_.record(AgentRecord{r, n, g, st.matings, st.reproductive_matings, st.task_events, st.steps_lived,
                                 alive_[i] != 0, energy_[i], st.reward_sum, genotypes_[i]});
    }
  }

  // Emits the summaries of the generations that every robot has now completed.
  void update_completed_generations() {
    int completed = robot(0).generation;
    for (const RobotState& rs : robots_) completed = std::min(completed, rs.generation);
    completed_generations_ = completed;
    report_.complete(completed, agent_steps_);
  }

  void save_final_subpopulation(int r) {
    for (int n = 0; n < config_.num_virtual_agents; ++n) final_genotypes_[flat(r, n)] = genotypes_[flat(r, n)];
  }

  [[nodiscard]] EvolutionResult result() const {
    return EvolutionResult{final_genotypes_, num_robots_, config_.num_virtual_agents, agent_steps_, world_steps_};
  }

  static constexpr int kStateFormat = 1;  // save_state's layout; changed whenever it changes

  World* world_;
  GenotypeLayout layout_;
  EmbodiedEvolutionConfig config_;
  GeneticOperators ops_;
  Reproduction reproduction_;
  GenerationReport<Observer> report_;  // the observer and the pending generation summaries
  int num_robots_;
  Rng global_rng_;  // initial genotypes and centralized selection

  // Per agent, robot-major (index r * N_va + n).
  std::vector<Genotype> genotypes_;     // G
  std::vector<Agent> agents_;           // the world's controller state (Theta, ...)
  std::vector<double> energy_;          // E
  std::vector<unsigned char> alive_;    // A
  std::vector<AgentStats> stats_;
  std::vector<int> order_;              // each robot's N_va-slot time-sharing order
  std::vector<double> fitness_;         // centralized fitness scratch
  std::vector<Genotype> final_genotypes_;

  // Per robot.
  std::vector<RobotState> robots_;
  std::vector<OffspringList> offspring_;  // O (embodied selection)
  std::vector<Slot> slots_;

  int completed_generations_ = 0;
  std::int64_t agent_steps_ = 0;
  std::int64_t world_steps_ = 0;
};

}  // namespace embevo
