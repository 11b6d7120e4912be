// scene: runs the survival world for a while under evolving agents and writes one snapshot of the arena as
// JSON (robot poses, LEDs, what each robot sees, battery packs, the geometry), for scripts/plot_scene.py to
// draw (docs/MODEL.md's picture). Usage: scene [--steps N] [--seed S] [--config FILE] [--file FILE.json]
#include "survival/config/survival_config.hpp"
#include "survival/experiment/command_line.hpp"
#include "survival/experiment/evolution_run.hpp"
#include "survival/output/atomic_file.hpp"
#include "survival/task/survival_world.hpp"

#include <embevo/evolution/embodied_evolution.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  try {
    survival::SurvivalConfig config;
    long steps = 20000;
    std::string file = "scene.json";
    survival::parse_command_line(argc, argv, config, "usage: scene [--steps N] [--seed S] [--config FILE] [--file F]\n",
                                 [&](const std::string& flag, auto&& value) {
                                   if (flag == "--steps") {
                                     steps = survival::parse_integer(flag, value(), 0, 1000000000);
                                   } else if (flag == "--file") {
                                     file = value();
                                   } else {
                                     return false;
                                   }
                                   return true;
                                 });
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
    j["infrared"] = {{"range", config.infrared.range}, {"half_angle_deg", config.infrared.half_angle * 180 / std::numbers::pi}};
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
    survival::write_file_atomically(file, j.dump(1) + "\n");
    std::fprintf(stderr, "scene: step %ld written to %s\n", steps, file.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scene: error: %s\n", e.what());
    return 2;
  }
}
