// scene: runs the survival world for a while under evolving agents and writes one snapshot of the arena as
// JSON (robot poses, LEDs, what each robot sees, battery packs, the geometry), for scripts/plot_scene.py to
// draw (docs/MODEL.md's picture). Usage: scene [--steps N] [--seed S] [--config FILE] [--file FILE.json] [--force]
#include "survival/config/survival_config.hpp"
#include "survival/experiment/command_line.hpp"
#include "survival/experiment/evolution_run.hpp"
#include "survival/experiment/preflight.hpp"
#include "survival/experiment/program_options.hpp"
#include "survival/input/read_file.hpp"
#include "survival/output/atomic_file.hpp"
#include "survival/task/survival_world.hpp"

#include <embevo/evolution/embodied_evolution.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <string>

int main(int argc, char** argv) {
  return survival::run_program("scene", [&](survival::ProgramState& state) {
    survival::ProgramOptions o;
    survival::CommandLine cli("scene", survival::program_description("scene"));
    survival::define_program("scene", cli, o);
    if (!cli.parse(argc, argv)) return 0;
    const survival::SurvivalConfig config = cli.resolve();
    survival::check_runnable(config);
    const long steps = o.steps;
    const std::string file = o.file;
    // The snapshot never replaces a file unless asked to (--force), and its folder must exist.
    {
      std::error_code error;
      const auto status = std::filesystem::symlink_status(file, error);
      if (status.type() == std::filesystem::file_type::directory) {
        throw survival::InputError(survival::printable(file, 300) + ": is a folder, expected a file name for --file");
      }
      if (std::filesystem::exists(status) && !o.replace_file) {
        throw survival::InputError(survival::printable(file, 300) + ": expected a new --file, but it exists; add "
                                   "--force to replace it, or choose another --file");
      }
      const auto parent = std::filesystem::path(file).parent_path();
      if (!parent.empty() && !std::filesystem::is_directory(parent, error)) {
        throw survival::InputError(survival::printable(file, 300) + ": expected a --file in an existing folder");
      }
    }
    const auto layout = survival::paper_genotype_layout(config.genotype);
    const std::uint64_t seed = survival::run_seed(config.run.seed, 0);
    survival::SurvivalWorld world(config, layout, survival::world_seed(seed));
    embevo::EmbodiedEvolution<survival::SurvivalWorld> evolution(world, layout, config.evolution,
                                                                 survival::evolution_seed(seed));
    for (long t = 0; t < steps; ++t) evolution.run_step();

    nlohmann::ordered_json j;
    j["step"] = steps;
    j["arena"] = {{"width", config.arena.width}, {"height", config.arena.height}};
    const auto& g = config.robot;
    j["geometry"] = {{"body_radius", g.body_radius},  {"camera", {g.camera.x, g.camera.y}},
                     {"ir_port", {g.ir_port.x, g.ir_port.y}}, {"face", {g.face.x, g.face.y}},
                     {"tail_led", {g.tail_led.x, g.tail_led.y}}, {"jaw", {g.jaw.x, g.jaw.y}}};
    j["vision"] = {{"fov_deg", config.vision.field_of_view_half_angle * 180 / std::numbers::pi},
                   {"full_range_deg", config.vision.full_range_half_angle * 180 / std::numbers::pi},
                   {"battery_range", config.vision.battery_range}, {"face_range", config.vision.face_range},
                   {"edge_range", config.vision.edge_range}};
    j["infrared"] = {{"range", config.infrared.range},
                     {"half_angle_deg", config.infrared.half_angle * 180 / std::numbers::pi}};
    j["battery_radius"] = config.batteries.radius;
    auto& robots = j["robots"] = nlohmann::ordered_json::array();
    for (int r = 0; r < world.num_robots(); ++r) {
      const auto& p = world.poses()[static_cast<std::size_t>(r)];
      const auto& seen = world.percept(r);
      const auto sighting = [](const survival::Sighting& s) {
        return nlohmann::ordered_json{{"visible", s.visible}, {"angle_deg", s.angle * 180 / std::numbers::pi},
                                      {"distance", s.distance}};
      };
      robots.push_back({{"x", p.position.x}, {"y", p.position.y}, {"heading_deg", p.heading * 180 / std::numbers::pi},
                        {"tail_led_on", world.tail_led_on(r)}, {"agent", evolution.controlling_agent(r)},
                        {"generation", evolution.generation(r)},
                        {"sees", {{"battery", sighting(seen.battery)}, {"tail_led", sighting(seen.tail)},
                                  {"face", sighting(seen.face)}}}});
    }
    auto& batteries = j["batteries"] = nlohmann::ordered_json::array();
    for (const auto& b : world.batteries().positions()) batteries.push_back({b.x, b.y});
    state.started = true;
    survival::write_file_atomically(file, j.dump(1) + "\n");
    std::fprintf(stderr, "scene: step %ld written to %s\n", steps, survival::printable(file, 300).c_str());
    return 0;
  });
}
