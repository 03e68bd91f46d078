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

namespace cgdem::io {

enum class ValueType {
    Float,        // TOML float or integer, finite
    Integer,
    Boolean,
    String,
    Vector3,      // array of exactly three numbers
    Cubic,        // array of exactly four numbers (polynomial coefficients, constant term first)
    FloatOrAuto,  // a positive float or the string "auto"
};

// A key's value after type checking. "auto" of FloatOrAuto is the string alternative.
using ConfigValue = std::variant<double, long long, bool, std::string, std::array<double, 3>, std::array<double, 4>>;

struct Bound {
    double value;
    bool inclusive;
};

// The key's value must satisfy every part that is set.
struct Validator {
    std::optional<Bound> lower;
    std::optional<Bound> upper;
    std::vector<std::string> choices;                               // model names, for strings
    std::function<std::optional<std::string>(const std::string&)> text;  // custom string check: error or none
    std::string textRule;                                           // what `text` accepts, for the help
};

// A key (or a sub-section) that only makes sense when another key of the same section has one of
// `values`, e.g. cluster_size only with smoothing = "cell_clusters". Given otherwise, it is an error.
struct Condition {
    std::string key;
    std::vector<std::string> values;
};

struct KeySchema {
    std::string name;
    ValueType type = ValueType::Float;
    std::optional<ConfigValue> defaultValue;  // none and !required: optional, absent stays absent
    bool required = false;                    // (when its condition holds)
    Validator validator;
    std::string unit;                         // SI unit, "-" for dimensionless, "" for names/flags
    std::string help;
    std::optional<Condition> appliesWhen;
};

enum class SectionKind {
    Table,        // [gas]
    NamedTables,  // [boundary.<name>]: any number of tables with user-chosen names
    TableArray,   // [[output.probe]]
};

struct SectionSchema {
    std::string path;      // dotted: "gas", "boundary", "output.probe"
    SectionKind kind = SectionKind::Table;
    bool required = false;
    std::string help;
    std::vector<KeySchema> keys;
    std::optional<Condition> appliesWhen;  // on a key of the parent section
};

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
