// A saved population read back (populations/*.json of a survival run; the format is population_json's in
// experiment/outputs.hpp, docs/OUTPUTS.md): its run, scheme and generation, and every agent's genotype and
// matings. Every value is checked before it is used: the genotype's length against the layout, every gene finite
// and inside its segment's bounds (a tau below 0 or an alpha above its range would otherwise stop a learner
// mid-run), the counts non-negative. Errors are one line "FILE: KEY: expected ..., got ...".
#pragma once

#include "survival/config/config_binder.hpp"
#include "survival/input/json_document.hpp"
#include "survival/input/read_file.hpp"

#include <embevo/evolution/config.hpp>
#include <embevo/evolution/genotype.hpp>

#include <nlohmann/json.hpp>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace survival {

// The largest population file read (the paper's 80 agents take about 60 KB).
inline constexpr std::size_t kMaxPopulationFileBytes = std::size_t{256} << 20;

struct PopulationFile {
  std::string selection;  // "embodied" or "centralized"
  int run = 0;
  int generation = 0;
  std::vector<embevo::Genotype> genotypes;
  std::vector<int> matings;  // per agent, in the order of genotypes
};

namespace detail {

inline const nlohmann::json& member(const nlohmann::json& object, const std::string& key, const std::string& where,
                                    const std::string& file) {
  const auto it = object.find(key);
  if (it == object.end()) throw ConfigError(where.empty() ? key : where + "." + key, "missing", file);
  return *it;
}

inline int population_integer(const nlohmann::json& v, const std::string& key, long long lo, long long hi,
                              const std::string& file) {
  const bool ok = (v.is_number_unsigned() && v.get<std::uint64_t>() <= static_cast<std::uint64_t>(hi) &&
                   static_cast<long long>(v.get<std::uint64_t>()) >= lo) ||
                  (v.is_number_integer() && !v.is_number_unsigned() && v.get<std::int64_t>() >= lo &&
                   v.get<std::int64_t>() <= hi);
  if (!ok) {
    throw ConfigError(key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                               describe_json_value(v), file);
  }
  return static_cast<int>(v.get<std::int64_t>());
}

}  // namespace detail

// Reads `file`; each genotype must fit `layout` (its length, and every gene inside its segment's bounds).
// Throws InputError (ConfigError for the content) naming the file.
inline PopulationFile read_population_file(const std::filesystem::path& file, const embevo::GenotypeLayout& layout) {
  const std::string name = file.string();
  const std::string text = read_input_file(file, "population file", kMaxPopulationFileBytes);
  nlohmann::json j;
  JsonDocumentError error;
  if (!parse_json_document(text, j, error, kMaxJsonDepth, true)) throw ConfigError(error.key, error.detail, name);
  if (!j.is_object()) {
    throw ConfigError("", "expected a population file (a JSON object), got " + describe_json_value(j), name);
  }
  PopulationFile p;
  const nlohmann::json& selection = detail::member(j, "selection", "", name);
  const auto known = [](const std::string& text) {
    return text == embevo::selection_scheme_name(embevo::SelectionScheme::embodied) ||
           text == embevo::selection_scheme_name(embevo::SelectionScheme::centralized);
  };
  if (!selection.is_string() || !known(selection.get_ref<const std::string&>())) {
    throw ConfigError("selection", "expected \"embodied\" or \"centralized\", got " + describe_json_value(selection),
                      name);
  }
  p.selection = selection.get<std::string>();
  p.run = detail::population_integer(detail::member(j, "run", "", name), "run", 0, 1000000, name);
  p.generation =
      detail::population_integer(detail::member(j, "generation", "", name), "generation", 1, 100000000, name);
  const nlohmann::json& agents = detail::member(j, "agents", "", name);
  if (!agents.is_array() || agents.empty()) {
    throw ConfigError("agents", "expected a non-empty array of agents, got " + describe_json_value(agents), name);
  }
  const auto genes = static_cast<std::size_t>(layout.size());
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const std::string where = "agents[" + std::to_string(i) + "]";
    const nlohmann::json& a = agents[i];
    if (!a.is_object()) throw ConfigError(where, "expected an agent (an object), got " + describe_json_value(a), name);
    p.matings.push_back(detail::population_integer(detail::member(a, "matings", where, name), where + ".matings", 0,
                                                   std::numeric_limits<int>::max(), name));
    const nlohmann::json& g = detail::member(a, "genotype", where, name);
    if (!g.is_array() || g.size() != genes) {
      throw ConfigError(where + ".genotype", "expected an array of " + std::to_string(genes) +
                                                 " genes (the configuration's genotype layout), got " +
                                                 describe_json_value(g), name);
    }
    embevo::Genotype genotype(genes);
    for (const embevo::Segment& s : layout.segments()) {
      for (int k = s.offset; k < s.offset + s.size; ++k) {
        const nlohmann::json& v = g[static_cast<std::size_t>(k)];
        const double lo = s.bounds.lower;
        const double hi = s.bounds.upper;
        const bool ok =
            v.is_number() && std::isfinite(v.get<double>()) && v.get<double>() >= lo && v.get<double>() <= hi;
        if (!ok) {
          throw ConfigError(where + ".genotype[" + std::to_string(k) + "]",
                            "expected a finite number in [" + format_number_brief(lo) + ", " + format_number_brief(hi) +
                                "] (segment " + s.name + "), got " + describe_json_value(v), name);
        }
        genotype[static_cast<std::size_t>(k)] = v.get<double>();
      }
    }
    p.genotypes.push_back(std::move(genotype));
  }
  return p;
}

// The same without a layout at hand: each genotype must have `genes` finite genes.
inline PopulationFile read_population_file(const std::filesystem::path& file, int genes) {
  embevo::GenotypeLayout layout;
  layout.add("genes", genes, embevo::GaussianInit{});
  return read_population_file(file, layout);
}

}  // namespace survival
