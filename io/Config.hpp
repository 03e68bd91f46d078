#pragma once
// Reading a case: case.toml (or any .toml) plus command-line overrides into the typed CaseParams the
// engine uses, validated against io/ConfigSchema. Bad input throws cgdem::InputError whose message starts
// with "file:line:" of the offending node (or "--set KEY=VALUE:" for an override).
#include "engine/graph/CaseParams.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace cgdem::io {

// caseOrToml: a folder holding case.toml, or a .toml file. overrides: "dotted.key=value" (the value is
// read as TOML, or as a bare string when it is not valid TOML), applied before validation.
CaseParams loadConfig(const std::filesystem::path& caseOrToml, const std::vector<std::string>& overrides = {});

// The complete config of `params` with every default written out, as TOML; loading it again (from the
// same folder) gives identical CaseParams up to configFile and the boundaries' config lines.
std::string resolvedToml(const CaseParams& params);

} // namespace cgdem::io
