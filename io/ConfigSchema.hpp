#pragma once
// The case config schema: for every section and key its type, default (or "required"), validator, unit
// and help text (Lethe/deal.II style parameter declarations). io/Config walks a parsed case.toml against
// it, so adding a key means adding one entry in ConfigSchema.cpp plus its line in the section's reader.
// Kept free of toml++ so the command line can print the schema without parsing anything.
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "engine/graph/ConfigKeys.hpp"

namespace cgdem::io {

// The schema's types live in the engine (engine/graph/ConfigKeys.hpp), so that an effect can declare the
// section of its own keys next to its code; configSchema() lists them after the built-in sections.
using config::Bound;
using config::Condition;
using config::ConfigValue;
using config::KeySchema;
using config::SectionKind;
using config::SectionSchema;
using config::Validator;
using config::ValueType;

// All sections, parents before their children.
const std::vector<SectionSchema>& configSchema();
const SectionSchema* findSection(const std::string& path);
const KeySchema* findKey(const SectionSchema& section, const std::string& name);
// Direct sub-sections of `path` ("" = the root), by their last path component.
std::vector<const SectionSchema*> childSections(const std::string& path);

// Why `value` breaks the key's validator ("expected 0 < value <= 1 [-]"), or none if it is valid.
std::optional<std::string> validationError(const KeySchema& key, const ConfigValue& value);
// "0 < value <= 1", "one of 'a', 'b'" ...: the rule the validator enforces, for messages and help.
std::string describeRule(const KeySchema& key);
std::string describeType(ValueType type);
// The value written as TOML would write it ("1.2", "\"gidaspow\"", "[0, 0, 1.2]").
std::string formatValue(const ConfigValue& value);
// Every section and key with type, default, rule, unit and help: for `cgdem check --help-config`.
std::string describeSchema();

} // namespace cgdem::io
