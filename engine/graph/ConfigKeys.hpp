#pragma once
// The description of config keys (type, default, validator, unit, help; Lethe/deal.II style parameter
// declarations), used by io/ConfigSchema for the built-in sections and by effects that own a section of
// their own: an effect registers it with CGDEM_REGISTER_CONFIG_SECTION in its file, the config reader
// validates it like any other (type, range, unknown keys with the nearest name), the generated key reference
// (`cgdem check --help-config`, cases/README.md) lists it, and the effect reads the validated values from
// CaseParams::effectSections. Free of toml++.
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace cgdem::config {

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

// Builders, so that each key reads as one declaration.
inline KeySchema key(std::string name, ValueType type, std::optional<ConfigValue> defaultValue, Validator validator,
                     std::string unit, std::string help, std::optional<Condition> appliesWhen = std::nullopt) {
    KeySchema schema;
    schema.name = std::move(name);
    schema.type = type;
    schema.defaultValue = std::move(defaultValue);
    schema.validator = std::move(validator);
    schema.unit = std::move(unit);
    schema.help = std::move(help);
    schema.appliesWhen = std::move(appliesWhen);
    return schema;
}
inline KeySchema required(KeySchema schema) {
    schema.required = true;
    schema.defaultValue.reset();
    return schema;
}
inline Validator textCheck(std::function<std::optional<std::string>(const std::string&)> check, std::string rule) {
    Validator validator;
    validator.text = std::move(check);
    validator.textRule = std::move(rule);
    return validator;
}

// Sections declared by effects, in registration order (each effect's file, at static initialisation).
// `effect` names the effect whose keys they are: a section given in a case whose scene lacks that effect is
// refused (engine/graph/Simulation.cpp), never silently ignored.
class SectionRegistry {
public:
    static SectionRegistry& instance();
    void add(SectionSchema section, std::string effect);   // throws std::logic_error on a second section of the same path
    const std::vector<SectionSchema>& sections() const { return sections_; }
    const std::string& effectOf(const std::string& path) const;   // "" for a path no effect registered

private:
    std::vector<SectionSchema> sections_;
    std::vector<std::string> effects_;
};

namespace detail {
struct SectionRegistrar {
    SectionRegistrar(SectionSchema section, std::string effect) {
        SectionRegistry::instance().add(std::move(section), std::move(effect));
    }
};
} // namespace detail

} // namespace cgdem::config

#define CGDEM_CONFIG_CONCAT_INNER(a, b) a##b
#define CGDEM_CONFIG_CONCAT(a, b) CGDEM_CONFIG_CONCAT_INNER(a, b)
#define CGDEM_REGISTER_CONFIG_SECTION(...)                                                                    \
    static const ::cgdem::config::detail::SectionRegistrar CGDEM_CONFIG_CONCAT(cgdemSectionRegistrar_, __LINE__)( \
        __VA_ARGS__)
