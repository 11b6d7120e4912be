// A sweep (survival --sweep FILE, docs/CLUSTER.md): named points, each a set of config overrides applied over the
// resolved configuration (the paper's, --config, the model flags), times the runs per point:
//
//   {"runs": 8,
//    "points": [{"name": "paper", "config": {}},
//               {"name": "cooldown_answers", "config": {"task": {"cooldown_answers": true}}}]}
//
// "runs" (optional) sets run.runs of every point; without it each point keeps its own. The sweep's folder holds
// sweep.json (this file, normalized) and one sub-folder per point, named after it, which is exactly the folder
// of a survival job with the point's configuration and the sweep's flags; --shard K/N takes slice K/N of every
// point, and --resume, --merge and survival_mpi work point by point.
#pragma once

#include "survival/config/config_binder.hpp"
#include "survival/config/config_file.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/config/validation.hpp"
#include "survival/input/json_document.hpp"
#include "survival/input/read_file.hpp"
#include "survival/input/text.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace survival {

struct SweepPoint {
  std::string name;
  nlohmann::ordered_json overrides = nlohmann::ordered_json::object();  // a partial config, as --config takes
};

struct Sweep {
  int runs = 0;  // run.runs of every point; 0: each point's own
  std::vector<SweepPoint> points;
};

inline constexpr std::size_t kMaxSweepPoints = 10000;
inline constexpr std::size_t kMaxSweepFileBytes = std::size_t{16} << 20;

// Whether `name` can name a point's folder: 1 to 64 of A-Z a-z 0-9 _ . - + ("slide+occlusion"), not starting
// with '.', and not a name a job's folder uses itself.
inline bool valid_point_name(const std::string& name) {
  if (name.empty() || name.size() > 64 || name[0] == '.') return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '.' || c == '-' || c == '+';
    if (!ok) return false;
  }
  for (const char* reserved : {"runs", "populations", "analysis", "figures"}) {
    if (name == reserved) return false;
  }
  return true;
}

// Parses a sweep file's `text` (`label` names it). Throws ConfigError naming the file and the key.
inline Sweep parse_sweep(const std::string& text, const std::string& label) {
  nlohmann::json j;
  JsonDocumentError error;
  if (!parse_json_document(text, j, error)) throw ConfigError(error.key, error.detail, label);
  nlohmann::ordered_json o = nlohmann::ordered_json::parse(text);  // the same text, its keys in file order
  if (!o.is_object()) throw ConfigError("", "expected a JSON object with \"points\" (and \"runs\")", label);
  for (const auto& [key, value] : o.items()) {
    if (key != "runs" && key != "points") {
      throw ConfigError(key, "unknown key: expected \"runs\" or \"points\"", label);
    }
  }
  Sweep sweep;
  if (o.contains("runs")) {
    const auto& r = o["runs"];
    if (!r.is_number_unsigned() || r.get<unsigned long long>() < 1 || r.get<unsigned long long>() > 10000) {
      throw ConfigError("runs",
                        "expected an integer in [1, 10000] (runs per point), got " + describe_json_value(j["runs"]),
                        label);
    }
    sweep.runs = r.get<int>();
  }
  if (!o.contains("points") || !o["points"].is_array() || o["points"].empty() ||
      o["points"].size() > kMaxSweepPoints) {
    throw ConfigError("points", "expected an array of 1 to " + std::to_string(kMaxSweepPoints) +
                                    " points {\"name\": ..., \"config\": {...}}",
                      label);
  }
  for (std::size_t i = 0; i < o["points"].size(); ++i) {
    const auto& p = o["points"][i];
    const std::string key = "points[" + std::to_string(i) + "]";
    if (!p.is_object()) throw ConfigError(key, "expected an object {\"name\": ..., \"config\": {...}}", label);
    for (const auto& [k, v] : p.items()) {
      if (k != "name" && k != "config") {
        throw ConfigError(key + "." + k, "unknown key: expected \"name\" or \"config\"", label);
      }
    }
    SweepPoint point;
    if (!p.contains("name") || !p["name"].is_string() || !valid_point_name(p["name"].get<std::string>())) {
      throw ConfigError(key + ".name",
                        "expected a folder name of 1 to 64 of A-Z a-z 0-9 _ . - + (not starting with '.', not runs, "
                        "populations, analysis or figures)",
                        label);
    }
    point.name = p["name"].get<std::string>();
    for (const auto& earlier : sweep.points) {
      if (earlier.name == point.name) {
        throw ConfigError(key + ".name", "expected a name of its own, \"" + point.name + "\" is taken", label);
      }
    }
    if (p.contains("config")) {
      if (!p["config"].is_object()) throw ConfigError(key + ".config", "expected an object (a partial config)", label);
      point.overrides = p["config"];
    }
    sweep.points.push_back(std::move(point));
  }
  return sweep;
}

inline Sweep read_sweep_file(const std::string& file) {
  return parse_sweep(read_input_file(file, "sweep file", kMaxSweepFileBytes), file);
}

// sweep.json: the sweep as the job ran it.
inline std::string sweep_json(const Sweep& sweep) {
  nlohmann::ordered_json j;
  j["program"] = "survival";
  j["format"] = 1;
  if (sweep.runs > 0) j["runs"] = sweep.runs;
  auto& points = j["points"] = nlohmann::ordered_json::array();
  for (const auto& p : sweep.points) points.push_back({{"name", p.name}, {"config", p.overrides}});
  return j.dump(2) + "\n";
}

// Reads FOLDER/sweep.json as sweep_json() wrote it. Throws InputError / ConfigError naming the file.
inline Sweep read_sweep_folder(const std::string& folder) {
  const std::string file = folder + "/sweep.json";
  nlohmann::ordered_json j;
  try {
    j = nlohmann::ordered_json::parse(read_input_file(file, "sweep file", kMaxSweepFileBytes));
  } catch (const nlohmann::json::exception&) {
    throw InputError(printable(file, 300) + ": expected valid JSON (the sweep.json a survival sweep writes)");
  }
  if (!j.is_object() || j.value("program", "") != "survival" || j.value("format", 0) != 1) {
    throw InputError(printable(file, 300) + ": expected \"program\": \"survival\" and \"format\": 1");
  }
  j.erase("program");
  j.erase("format");
  return parse_sweep(j.dump(), file);
}

// The configuration of `point`: `base` with the point's overrides and the sweep's runs, validated. Throws
// ConfigError naming the sweep file, the point and the key.
inline SurvivalConfig point_config(const SurvivalConfig& base, const Sweep& sweep, const SweepPoint& point,
                                   const std::string& label) {
  SurvivalConfig c = base;
  const std::string where = label + " (point " + point.name + ")";
  if (point.overrides.contains("run") && point.overrides["run"].is_object() &&
      point.overrides["run"].contains("threads")) {
    throw ConfigError("run.threads", "not set by a point: --threads (or the base config) sets it for the whole sweep",
                      where);
  }
  merge_config_text(c, point.overrides.dump(), where);
  if (sweep.runs > 0) c.run.runs = sweep.runs;
  try {
    validate(c);
  } catch (const ConfigError& e) {
    throw e.in_file(where);
  }
  return c;
}

}  // namespace survival
