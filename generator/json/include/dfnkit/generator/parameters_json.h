#pragma once
// The generator's parameter file (JSON, dfnWorks-like keys; docs/dfnconvert.md, "generate")
// and the --family spec strings, read into GeneratorParameters.

#include <string>

#include <nlohmann/json.hpp>

#include "dfnkit/generator/generate_network.h"
#include "dfnkit/generator/parameters.h"

namespace dfn::generator {

/// Reads a parameter file: {"domain", "seed", "min_distance", "max_attempts", "max_fractures",
/// "limit", "families": [...]}. Throws kernel::InputError naming the file and the key.
GeneratorParameters read_generator_file(const std::string& path);

/// A parameter file's text as JSON (comments allowed). Throws kernel::InputError naming the file.
nlohmann::json read_generator_json(const std::string& path);

/// The parameters from a parameter file's JSON object; `where` names it in messages (the
/// Python package's dfnkit.generate builds the object from its arguments).
GeneratorParameters generator_parameters_from_json(const nlohmann::json& root, const std::string& where);

/// A family from its JSON object (the keys of a "families" entry); `where` names it.
FamilySpec family_from_json(const nlohmann::json& object, const std::string& where);

/// "key=value,key=value" (the keys of a "families" entry) as a JSON object: numbers become
/// numbers, other values strings.
nlohmann::json family_spec_object(const std::string& spec);

/// A box from [x0, y0, z0, x1, y1, z1] or {"min": [...], "max": [...]}.
dfn::Box box_from_json(const nlohmann::json& value, const std::string& where);

/// What a run of the generator did, as JSON: counts, rejections by reason, per family
/// (`dfnconvert generate --report` and dfnkit.generate's report).
nlohmann::json report_json(const GeneratorReport& report);

}  // namespace dfn::generator
