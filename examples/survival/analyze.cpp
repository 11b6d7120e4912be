// analyze: turns the populations a survival run saved into the data behind Figures 5-7 (Sections 4.2-4.3):
// the module-selection policy as mating energy thresholds in the five state types (Figure 5), and the average
// shaping potentials of the foraging (Figure 6) and mating (Figure 7) modules, evaluated with the library's
// own RbfPotential on the genotypes' parameters. Writes OUT/analysis/*.csv; scripts/plot_figures.py draws them.
#include "survival/config/survival_config.hpp"
#include "survival/config/config_file.hpp"
#include "survival/experiment/command_line.hpp"
#include "survival/experiment/program_options.hpp"
#include "survival/input/population_file.hpp"
#include "survival/input/read_file.hpp"
#include "survival/output/atomic_file.hpp"
#include "survival/output/output_folder.hpp"

#include <embevo/evolution/genotype.hpp>
#include <embevo/features/feature_state.hpp>
#include <embevo/features/rbf_potential.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace {

struct Population {
  std::string selection;
  int run = 0;
  int generation = 0;
  std::vector<embevo::Genotype> genotypes;
  double matings_mean = 0.0;
};

std::vector<Population> load_populations(const std::filesystem::path& dir, const embevo::GenotypeLayout& layout) {
  std::vector<Population> all;
  std::error_code error;
  if (!std::filesystem::is_directory(dir, error)) {
    throw survival::InputError(survival::printable(dir.string(), 300) +
                               ": expected the populations folder of a survival run, but there is none");
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    if (entry.path().extension() == ".json" && !survival::is_temporary_name(entry.path().filename().string())) {
      files.push_back(entry.path());
    }
  }
  if (error) {
    throw survival::InputError(survival::printable(dir.string(), 300) +
                               ": expected a readable folder, cannot list it (" + error.message() + ")");
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    survival::PopulationFile file = survival::read_population_file(f, layout);
    Population p{file.selection, file.run, file.generation, std::move(file.genotypes), 0.0};
    double matings = 0.0;
    for (const int m : file.matings) matings += m;
    p.matings_mean = p.genotypes.empty() ? 0.0 : matings / static_cast<double>(p.genotypes.size());
    all.push_back(std::move(p));
  }
  return all;
}

// Figure 5: for one agent, the energy (in energy units) up to which it selects foraging: the measure of
// {e in [0, 1] : w . x(e) <= 0} times E_max. With w2 > 0 this is exactly the paper's threshold E_m.
double foraging_energy(std::span<const double> w, double x3, double x4, double x5, double e_max) {
  const double c = w[0] + w[2] * x3 + w[3] * x4 + w[4] * x5;  // w . x without the energy term
  const double b = w[1];                                      // coefficient of E / E_max
  double measure = 0.0;
  if (b == 0.0) {
    measure = c <= 0.0 ? 1.0 : 0.0;
  } else {
    const double root = -c / b;  // c + b e <= 0  <=>  e <= root (b > 0)  or  e >= root (b < 0)
    measure = b > 0 ? std::clamp(root, 0.0, 1.0) : 1.0 - std::clamp(root, 0.0, 1.0);
  }
  return measure * e_max;
}

}  // namespace

int main(int argc, char** argv) {
  return survival::run_program("analyze", [&](survival::ProgramState& state) {
    survival::ProgramOptions o;
    survival::CommandLine cli("analyze", survival::program_description("analyze"));
    survival::define_program("analyze", cli, o);
    if (!cli.parse(argc, argv)) return 0;
    const std::filesystem::path out(o.folder);
    const survival::FolderReadLock reading(out);  // refused while a job still writes into the folder
    const survival::SurvivalConfig config = survival::load_config_file((out / "config.json").string());
    const auto layout = survival::paper_genotype_layout(config.genotype);
    const auto& w_seg = layout.segment(survival::paper_segment::w);
    const auto& vf_seg = layout.segment(survival::paper_segment::v_foraging);
    const auto& vm_seg = layout.segment(survival::paper_segment::v_mating);
    const auto populations = load_populations(out / "populations", layout);
    const double e_max = config.evolution.max_energy;
    const auto& enc = config.encoder;

    embevo::RbfPotential<2>::Config fc;
    fc.centres = {config.learning.angle_centres, config.learning.distance_centres};
    fc.sigma = config.learning.rbf_sigma;
    fc.specials = 3;
    const embevo::RbfPotential<2> foraging(fc);
    auto mc = fc;
    mc.selectors = 2;
    const embevo::RbfPotential<2> mating(mc);

    const auto norm_d = [](double d, double d_max) { return std::clamp(1.0 - d / d_max, 0.0, 1.0); };
    const double face_to_tail = (config.robot.face - config.robot.tail_led).norm();

    // Figure 5: mean threshold over all agents of all runs of a selection scheme and generation.
    std::string fig5 = "selection,generation,state_type,battery_cm,robot_cm,foraging_energy_mean\n";
    // Figure 6: mean foraging potential. Figure 7: mean mating potential of the best run (most matings).
    std::string fig6 = "selection,generation,angle_deg,distance_cm,phi_mean\n";
    std::string fig7 = "selection,run,generation,target,angle_deg,distance_cm,phi_mean\n";

    std::map<std::pair<std::string, int>, std::vector<const Population*>> by_generation;
    std::map<std::string, std::pair<int, double>> best_run;  // selection -> (run, final matings mean)
    std::map<std::string, int> last_generation;
    for (const auto& p : populations) {
      by_generation[{p.selection, p.generation}].push_back(&p);
      last_generation[p.selection] = std::max(last_generation[p.selection], p.generation);
    }
    for (const auto& p : populations) {
      if (p.generation != last_generation[p.selection]) continue;
      auto it = best_run.find(p.selection);
      if (it == best_run.end() || p.matings_mean > it->second.second) best_run[p.selection] = {p.run, p.matings_mean};
    }

    for (const auto& [key, list] : by_generation) {
      const auto& [selection, generation] = key;
      std::vector<const embevo::Genotype*> agents;
      for (const auto* p : list) {
        for (const auto& g : p->genotypes) agents.push_back(&g);
      }
      const double n = static_cast<double>(agents.size());
      // Figure 5, state types S1..S5 (Section 4.2): battery distance 0..120 cm, robot (face or tail) 0..120 cm.
      for (int type = 1; type <= 5; ++type) {
        const bool battery = type <= 3;
        for (int b_cm = 0; b_cm <= (battery ? 120 : 0); b_cm += 5) {
          const int robot_max = type == 3 ? 0 : (type == 1 || type == 5 ? 80 : 120);
          for (int r_cm = 0; r_cm <= robot_max; r_cm += 5) {
            const double x3 = battery ? norm_d(b_cm / 100.0, enc.battery_distance_max) : -1.0;
            double x4 = -1.0;
            double x5 = -1.0;
            if (type == 1 || type == 5) {  // face visible; the tail LED assumed visible behind it (Section 4.2)
              x5 = norm_d(r_cm / 100.0, enc.face_distance_max);
              x4 = norm_d(r_cm / 100.0 + face_to_tail, enc.tail_led_distance_max);
            } else if (type == 2 || type == 4) {
              x4 = norm_d(r_cm / 100.0, enc.tail_led_distance_max);
            }
            double sum = 0.0;
            for (const auto* g : agents) sum += foraging_energy(layout.view(*g, w_seg), x3, x4, x5, e_max);
            char line[160];
            std::snprintf(line, sizeof line, "%s,%d,%d,%d,%d,%.6g\n", selection.c_str(), generation, type, b_cm, r_cm,
                          sum / n);
            fig5 += line;
          }
        }
      }
      // Figure 6: foraging potential over angle -75..75 deg and distance 0..120 cm.
      for (int d_cm = 0; d_cm <= 120; d_cm += 5) {
        for (int a_deg = -75; a_deg <= 75; a_deg += 5) {
          const auto s = embevo::FeatureState<2>::continuous(
              {(a_deg + 75.0) / 150.0, norm_d(d_cm / 100.0, enc.battery_distance_max)});
          double sum = 0.0;
          for (const auto* g : agents) sum += foraging.value(s, layout.view(*g, vf_seg));
          char line[160];
          std::snprintf(line, sizeof line, "%s,%d,%d,%d,%.6g\n", selection.c_str(), generation, a_deg, d_cm, sum / n);
          fig6 += line;
        }
      }
      // Figure 7: the best run's mating potential, face (selector 0, 0..80 cm) and tail LED (selector 1, 0..120 cm).
      const auto best = best_run.find(selection);
      for (const auto* p : list) {
        if (best == best_run.end() || p->run != best->second.first) continue;
        for (int target = 0; target < 2; ++target) {
          const double d_max = target == 0 ? enc.face_distance_max : enc.tail_led_distance_max;
          for (int d_cm = 0; d_cm <= static_cast<int>(d_max * 100 + 0.5); d_cm += 5) {
            for (int a_deg = -75; a_deg <= 75; a_deg += 5) {
              const auto s = embevo::FeatureState<2>::continuous({(a_deg + 75.0) / 150.0, norm_d(d_cm / 100.0, d_max)},
                                                                 target);
              double sum = 0.0;
              for (const auto& g : p->genotypes) sum += mating.value(s, layout.view(g, vm_seg));
              char line[160];
              std::snprintf(line, sizeof line, "%s,%d,%d,%s,%d,%d,%.6g\n", selection.c_str(), p->run, generation,
                            target == 0 ? "face" : "tail_led", a_deg, d_cm,
                            sum / static_cast<double>(p->genotypes.size()));
              fig7 += line;
            }
          }
        }
      }
    }
    // analysis/ holds only these three files, each replaced whole: a second analyze of the same folder rewrites
    // them (the same bytes, unless the folder's populations changed).
    const auto dir = out / "analysis";
    std::error_code error;
    state.started = true;
    if (std::filesystem::create_directory(dir, error)) survival::sync_folder(out);
    if (error) {
      throw survival::OutputError(survival::printable(dir.string(), 300) + ": cannot create the folder (" +
                                  error.message() + ")");
    }
    survival::remove_stale_temporaries(dir);
    survival::write_file_atomically(dir / "fig5_selection_policy.csv", fig5);
    survival::write_file_atomically(dir / "fig6_foraging_potential.csv", fig6);
    survival::write_file_atomically(dir / "fig7_mating_potential.csv", fig7);
    std::fprintf(stderr, "analyze: %zu populations read; wrote %s\n", populations.size(),
                 survival::printable(dir.string(), 300).c_str());
    return 0;
  });
}
