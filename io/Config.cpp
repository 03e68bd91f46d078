#include "io/Config.hpp"

#include "engine/dem/SizeDistribution.hpp"

#include "io/ConfigSchema.hpp"
#include "io/NearestName.hpp"
#include "mesh/InputError.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace cgdem::io {
namespace {

namespace fs = std::filesystem;

// Larger than any sensible case.toml; refusing it keeps a wrong path (a mesh, a log) from being slurped.
constexpr std::uintmax_t maxConfigBytes = 16u << 20;

[[noreturn]] void fail(const std::string& where, const std::string& what) { throw InputError(where + " " + what); }

// Where a node came from, for messages: "file:line:" or "--set KEY=VALUE:" for overridden nodes.
class Origins {
public:
    explicit Origins(std::string file) : file_(std::move(file)) {}

    const std::string& file() const { return file_; }
    void markOverride(const toml::node* node, const std::string& text) { overrides_[node] = text; }

    std::string of(const toml::node& node) const {
        if (auto found = overrides_.find(&node); found != overrides_.end()) return "--set " + found->second + ":";
        const auto line = node.source().begin.line;
        return line > 0 ? fmt::format("{}:{}:", file_, line) : file_ + ":";
    }
    int lineOf(const toml::node& node) const {
        return overrides_.count(&node) ? 0 : static_cast<int>(node.source().begin.line);
    }

private:
    std::string file_;
    std::map<const toml::node*, std::string> overrides_;
};

std::string nodeTypeName(const toml::node& node) {
    switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return fmt::format("an array of {} elements", node.as_array()->size());
    case toml::node_type::string: return fmt::format("the string \"{}\"", node.as_string()->get());
    case toml::node_type::integer: return fmt::format("the integer {}", node.as_integer()->get());
    case toml::node_type::floating_point: return fmt::format("the float {}", node.as_floating_point()->get());  // inf, nan too
    case toml::node_type::boolean: return node.as_boolean()->get() ? "the boolean true" : "the boolean false";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
    }
}

std::optional<double> finiteNumber(const toml::node& node) {
    double number = 0.0;
    if (const auto* integer = node.as_integer()) number = static_cast<double>(integer->get());
    else if (const auto* real = node.as_floating_point()) number = real->get();
    else return std::nullopt;
    if (!std::isfinite(number)) return std::nullopt;
    return number;
}

template <std::size_t N>
std::optional<std::array<double, N>> numberArray(const toml::node& node) {
    const auto* array = node.as_array();
    if (!array || array->size() != N) return std::nullopt;
    std::array<double, N> numbers{};
    for (std::size_t i = 0; i < N; ++i) {
        const auto number = finiteNumber(*array->get(i));
        if (!number) return std::nullopt;
        numbers[i] = *number;
    }
    return numbers;
}

// The node as a value of the key's type, or none if it has another type. Integers are accepted for
// floats (TOML users write `end = 20`), nothing else is coerced.
std::optional<ConfigValue> convert(const toml::node& node, ValueType type) {
    switch (type) {
    case ValueType::Float:
        if (auto number = finiteNumber(node)) return *number;
        return std::nullopt;
    case ValueType::Integer:
        if (const auto* integer = node.as_integer()) return static_cast<long long>(integer->get());
        return std::nullopt;
    case ValueType::Boolean:
        if (const auto* flag = node.as_boolean()) return flag->get();
        return std::nullopt;
    case ValueType::String:
        if (const auto* text = node.as_string()) return text->get();
        return std::nullopt;
    case ValueType::Vector3:
        if (auto numbers = numberArray<3>(node)) return *numbers;
        return std::nullopt;
    case ValueType::Cubic:
        if (auto numbers = numberArray<4>(node)) return *numbers;
        return std::nullopt;
    case ValueType::FloatOrAuto:
        if (auto number = finiteNumber(node)) return *number;
        if (const auto* text = node.as_string(); text && text->get() == "auto") return std::string("auto");
        return std::nullopt;
    }
    return std::nullopt;
}

std::string headerOf(const SectionSchema& schema, const std::string& displayPath) {
    return schema.kind == SectionKind::TableArray ? "[[" + schema.path + "]]" : "[" + displayPath + "]";
}

std::string lastComponent(const std::string& path) { return path.substr(path.rfind('.') + 1); }

// One section's values after type checks and validation, defaults filled in. Each reader below takes
// every value exactly once; a value left over or taken twice is a programming error, so no key can be
// accepted and then ignored.
class Section {
public:
    Section(const SectionSchema& schema, std::string displayPath, std::string where, int line)
        : schema_(&schema), path_(std::move(displayPath)), where_(std::move(where)), line_(line) {}

    const std::string& path() const { return path_; }
    const std::string& where() const { return where_; }
    int line() const { return line_; }
    bool given(const std::string& name) const { return keyWhere_.count(name) > 0; }
    bool anyGiven() const { return !keyWhere_.empty(); }
    const std::string& whereKey(const std::string& name) const {
        auto found = keyWhere_.find(name);
        return found == keyWhere_.end() ? where_ : found->second;
    }
    std::string dotted(const std::string& name) const { return path_ + "." + name; }
    const std::map<std::string, ConfigValue>& values() const { return values_; }

    void set(const std::string& name, ConfigValue value, std::string where) {
        values_[name] = std::move(value);
        if (!where.empty()) keyWhere_[name] = std::move(where);
    }
    void setDefault(const std::string& name, ConfigValue value) { values_.emplace(name, std::move(value)); }

    // The value of a key whose condition (if any) holds or that has a default.
    template <class T>
    T take(const std::string& name) {
        auto value = takeOptional<T>(name);
        if (!value) throw std::logic_error("config reader: no value for " + dotted(name));
        return *value;
    }
    template <class T>
    std::optional<T> takeOptional(const std::string& name) {
        if (!findKey(*schema_, name)) throw std::logic_error("config reader: " + dotted(name) + " is not in the schema");
        if (!taken_.insert(name).second) throw std::logic_error("config reader: " + dotted(name) + " read twice");
        auto found = values_.find(name);
        if (found == values_.end()) return std::nullopt;
        if constexpr (std::is_same_v<T, ConfigValue>) {
            return found->second;
        } else {
            const T* value = std::get_if<T>(&found->second);
            if (!value) throw std::logic_error("config reader: " + dotted(name) + " read as the wrong type");
            return *value;
        }
    }
    // An enum choice: the schema has checked the name against the same table (engine/graph/CaseParams.hpp).
    template <NamedChoice E>
    E takeChoice(const std::string& name) {
        const std::string text = take<std::string>(name);
        const std::optional<E> value = choiceOf<E>(text);
        if (!value) throw std::logic_error("config reader: " + dotted(name) + " = \"" + text + "\" is not in its name table");
        return *value;
    }
    // A registered model's name: the schema has checked it against the registry's names.
    std::string takeModel(const std::string& name) { return take<std::string>(name); }
    void expectAllTaken() const {
        for (const auto& [name, value] : values_)
            if (!taken_.count(name)) throw std::logic_error("config reader: " + dotted(name) + " is never read");
    }

private:
    const SectionSchema* schema_;
    std::string path_, where_;
    int line_ = 0;
    std::map<std::string, ConfigValue> values_;
    std::map<std::string, std::string> keyWhere_;
    std::set<std::string> taken_;
};

std::string conditionValue(const std::map<std::string, ConfigValue>& values, const Condition& condition) {
    auto found = values.find(condition.key);
    if (found == values.end()) return "";
    if (const auto* text = std::get_if<std::string>(&found->second)) return *text;
    return formatValue(found->second);
}

bool holds(const std::map<std::string, ConfigValue>& values, const std::optional<Condition>& condition) {
    if (!condition) return true;
    const std::string value = conditionValue(values, *condition);
    return std::find(condition->values.begin(), condition->values.end(), value) != condition->values.end();
}

std::string describeCondition(const Condition& condition) {
    return fmt::format("{} is \"{}\"", condition.key, fmt::join(condition.values, "\" or \""));
}

// Resolved sections of a whole file.
struct Resolved {
    std::map<std::string, Section> tables;                 // by schema path: "gas", "time", ...
    std::vector<Section> boundaries;                       // [boundary.<name>]
    std::map<std::string, std::vector<Section>> arrays;    // "output.probe" -> entries
};

class SchemaWalker {
public:
    explicit SchemaWalker(const Origins& origins) : origins_(origins) {}

    Resolved run(const toml::table& root) {
        Resolved resolved;
        const auto topLevel = childSections("");
        for (auto&& [name, node] : root) {
            const std::string key(name.str());
            const SectionSchema* schema = nullptr;
            for (const auto* candidate : topLevel)
                if (candidate->path == key) schema = candidate;
            if (!schema) {
                std::vector<std::string> names;
                for (const auto* candidate : topLevel) names.push_back(candidate->path);
                fail(origins_.of(node), fmt::format("unknown section [{}]{}; sections are {}", key, suggestion(key, names),
                                                    fmt::join(names, ", ")));
            }
            const auto* table = node.as_table();
            if (!table) fail(origins_.of(node), fmt::format("{}: expected a table [{}], got {}", key, key, nodeTypeName(node)));
            if (schema->kind == SectionKind::NamedTables) {
                for (auto&& [entryName, entry] : *table) {
                    const std::string path = key + "." + std::string(entryName.str());
                    const auto* entryTable = entry.as_table();
                    if (!entryTable)
                        fail(origins_.of(entry), fmt::format("{}: expected a table [{}] for the mesh group '{}', got {}",
                                                             path, path, entryName.str(), nodeTypeName(entry)));
                    resolved.boundaries.push_back(resolveTable(*entryTable, *schema, path, resolved));
                }
            } else {
                resolved.tables.emplace(schema->path, resolveTable(*table, *schema, schema->path, resolved));
            }
        }
        // Absent sections resolve to their defaults, so readers see one shape whether or not the
        // section was written.
        const toml::table empty;
        for (const auto* schema : topLevel) {
            if (schema->kind != SectionKind::Table || resolved.tables.count(schema->path)) continue;
            if (schema->required)
                fail(origins_.file() + ":", fmt::format("missing required section [{}] ({})", schema->path, schema->help));
            resolved.tables.emplace(schema->path, resolveTable(empty, *schema, schema->path, resolved, false));
        }
        return resolved;
    }

private:
    std::string suggestion(const std::string& word, const std::vector<std::string>& candidates) const {
        if (auto nearest = nearestName(word, candidates)) return fmt::format(" (did you mean '{}'?)", *nearest);
        return "";
    }

    Section resolveTable(const toml::table& table, const SectionSchema& schema, const std::string& displayPath,
                         Resolved& resolved, bool present = true) {
        const std::string where = present ? origins_.of(table) : origins_.file() + ":";
        Section section(schema, displayPath, where, present ? origins_.lineOf(table) : 0);
        const auto children = childSections(schema.path);

        // Types first, so that conditions below can look at the values.
        for (auto&& [name, node] : table) {
            const std::string key(name.str());
            const std::string dotted = displayPath + "." + key;
            if (const KeySchema* keySchema = findKey(schema, key)) {
                auto value = convert(node, keySchema->type);
                if (!value)
                    fail(origins_.of(node), fmt::format("{}: expected {}, got {}", dotted, describeType(keySchema->type),
                                                        nodeTypeName(node)));
                section.set(key, std::move(*value), origins_.of(node));
                continue;
            }
            if (std::any_of(children.begin(), children.end(), [&](auto* child) { return lastComponent(child->path) == key; }))
                continue;
            std::vector<std::string> names;
            for (const auto& candidate : schema.keys) names.push_back(candidate.name);
            for (const auto* child : children) names.push_back(lastComponent(child->path));
            fail(origins_.of(node), fmt::format("unknown key '{}' in {}{}", dotted, headerOf(schema, displayPath),
                                                suggestion(key, names)));
        }
        for (const auto& key : schema.keys)
            if (key.defaultValue) section.setDefault(key.name, *key.defaultValue);

        for (const auto& key : schema.keys) {
            const bool applies = holds(section.values(), key.appliesWhen);
            const std::string dotted = displayPath + "." + key.name;
            if (section.given(key.name)) {
                if (!applies)
                    fail(section.whereKey(key.name),
                         fmt::format("{} applies only when {} (it is \"{}\")", dotted, describeCondition(*key.appliesWhen),
                                     conditionValue(section.values(), *key.appliesWhen)));
                if (auto error = validationError(key, section.values().at(key.name)))
                    fail(section.whereKey(key.name),
                         fmt::format("{} = {}: {}", dotted, formatValue(section.values().at(key.name)), *error));
            } else if (key.required && applies && present) {
                const std::string reason = key.appliesWhen ? " with " + describeCondition(*key.appliesWhen) : "";
                // A key required by a model switch: blame the switch if an override made it.
                const bool switchedByOverride = key.appliesWhen && section.given(key.appliesWhen->key) &&
                                                section.whereKey(key.appliesWhen->key).rfind("--set ", 0) == 0;
                fail(switchedByOverride ? section.whereKey(key.appliesWhen->key) : where, fmt::format("{} is missing the required key '{}'{} ({}{})", headerOf(schema, displayPath),
                                        key.name, reason, key.help, key.unit.empty() || key.unit == "-" ? "" : " [" + key.unit + "]"));
            }
        }

        for (const auto* child : children) {
            const toml::node* node = table.get(lastComponent(child->path));
            if (!node) continue;
            const std::string dotted = displayPath + "." + lastComponent(child->path);
            if (!holds(section.values(), child->appliesWhen))
                fail(origins_.of(*node), fmt::format("{} applies only when {} (it is \"{}\")", headerOf(*child, dotted),
                                                     describeCondition(*child->appliesWhen),
                                                     conditionValue(section.values(), *child->appliesWhen)));
            if (child->kind == SectionKind::TableArray) {
                const auto* array = node->as_array();
                if (!array || !array->is_array_of_tables())
                    fail(origins_.of(*node), fmt::format("{}: expected an array of tables [[{}]], got {}", dotted, child->path,
                                                         nodeTypeName(*node)));
                auto& entries = resolved.arrays[child->path];
                for (std::size_t i = 0; i < array->size(); ++i)
                    entries.push_back(resolveTable(*array->get(i)->as_table(), *child, fmt::format("{}[{}]", dotted, i + 1),
                                                   resolved));
            } else {
                const auto* childTable = node->as_table();
                if (!childTable)
                    fail(origins_.of(*node), fmt::format("{}: expected a table [{}], got {}", dotted, dotted, nodeTypeName(*node)));
                resolved.tables.emplace(child->path, resolveTable(*childTable, *child, dotted, resolved));
            }
        }
        return section;
    }

    const Origins& origins_;
};

// --- Overrides ----------------------------------------------------------------------------------------

// "--set KEY=VALUE" into the parsed document, before validation, so overrides are checked like the file.
void applyOverride(toml::table& root, const std::string& text, Origins& origins) {
    const auto equals = text.find('=');
    if (equals == std::string::npos || equals == 0)
        fail("--set " + text + ":", "expected KEY=VALUE with a dotted key, e.g. coarse_graining.scale_factor=3");
    const std::string dottedKey = text.substr(0, equals);
    const std::string valueText = text.substr(equals + 1);
    const std::string where = "--set " + dottedKey + ":";

    std::vector<std::string> parts;
    for (std::size_t begin = 0;;) {
        const auto dot = dottedKey.find('.', begin);
        parts.push_back(dottedKey.substr(begin, dot - begin));
        if (dot == std::string::npos) break;
        begin = dot + 1;
    }
    if (std::any_of(parts.begin(), parts.end(), [](const std::string& part) { return part.empty(); }))
        fail(where, "empty component in the dotted key");

    // Find the schema entry first: an unknown key is refused before anything is inserted.
    std::vector<std::string> sectionNames;
    for (const auto* section : childSections("")) sectionNames.push_back(section->path);
    const SectionSchema* section = findSection(parts[0]);
    if (!section) {
        const auto nearest = nearestName(parts[0], sectionNames);
        fail(where, fmt::format("unknown key '{}': no section [{}]{}", dottedKey, parts[0],
                                nearest ? fmt::format(" (did you mean '{}'?)", *nearest) : ""));
    }
    std::size_t keyIndex = 1;
    if (section->kind == SectionKind::NamedTables) keyIndex = 2;
    if (parts.size() >= 2)
        if (const SectionSchema* child = findSection(parts[0] + "." + parts[1]); child && child->kind == SectionKind::TableArray)
            fail(where, fmt::format("entries of [[{}]] cannot be set from the command line", child->path));
    if (parts.size() != keyIndex + 1) {
        fail(where, fmt::format("unknown key '{}': expected {}", dottedKey,
                                section->kind == SectionKind::NamedTables ? parts[0] + ".<name>.<key>" : parts[0] + ".<key>"));
    }
    const KeySchema* key = findKey(*section, parts[keyIndex]);
    if (!key) {
        std::vector<std::string> names;
        for (const auto& candidate : section->keys) names.push_back(candidate.name);
        const auto nearest = nearestName(parts[keyIndex], names);
        fail(where, fmt::format("unknown key '{}'{}", dottedKey, nearest ? fmt::format(" (did you mean '{}'?)", *nearest) : ""));
    }

    // The value as TOML if it is one (3, [0,0,1.6], "x", true), else the bare text as a string.
    toml::table parsedValue;
    bool parsed = false;
    try {
        parsedValue = toml::parse("value = " + valueText);
        parsed = parsedValue.size() == 1 && parsedValue.contains("value");
    } catch (const toml::parse_error&) {
        parsed = false;
    }

    toml::table* table = &root;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
        toml::node* existing = table->get(parts[i]);
        if (!existing) {
            table->insert(parts[i], toml::table{});
            existing = table->get(parts[i]);
            origins.markOverride(existing, text);
        }
        table = existing->as_table();
        if (!table) fail(where, fmt::format("'{}' is not a table in the config file", parts[i]));
    }
    if (parsed) table->insert_or_assign(parts.back(), *parsedValue.get("value"));
    else table->insert_or_assign(parts.back(), valueText);
    origins.markOverride(table->get(parts.back()), text);
}

// --- Readers: one per section, each taking every key of its section exactly once ------------------------

MeshParams readMesh(Section& section) {
    MeshParams mesh;
    mesh.file = section.take<std::string>("file");
    mesh.size = section.take<double>("size");
    mesh.elements = section.takeChoice<MeshElements>("elements");
    mesh.renumber = section.take<bool>("renumber");
    section.expectAllTaken();
    if (mesh.file.extension() == ".msh")
        for (const char* meshingKey : {"size", "elements"})
            if (section.given(meshingKey))
                fail(section.whereKey(meshingKey), fmt::format("{} applies only to .geo files; {} is already meshed",
                                                               section.dotted(meshingKey), mesh.file.string()));
    return mesh;
}

BoundaryParams readBoundary(Section& section, bool hasParticles) {
    BoundaryParams boundary;
    boundary.name = section.path().substr(section.path().find('.') + 1);
    boundary.type = section.takeChoice<BoundaryType>("type");
    if (auto velocity = section.takeOptional<Vector3>("velocity")) boundary.velocity = *velocity;
    boundary.normalVelocity = section.takeOptional<double>("normal_velocity");
    boundary.massFlow = section.takeOptional<double>("mass_flow");
    boundary.pressure = section.take<double>("pressure");
    boundary.wallYoungsModulus = section.takeOptional<double>("youngs_modulus");
    boundary.wallPoissonRatio = section.takeOptional<double>("poisson_ratio");
    boundary.wallRestitution = section.takeOptional<double>("restitution");
    boundary.wallFriction = section.takeOptional<double>("friction");
    boundary.wallRollingFriction = section.takeOptional<double>("rolling_friction");
    boundary.line = section.line();
    if (!hasParticles)
        for (const char* wallKey : {"youngs_modulus", "poisson_ratio", "restitution", "friction", "rolling_friction"})
            if (section.given(wallKey))
                fail(section.whereKey(wallKey), fmt::format("{}: a parcel-wall contact property, but the case has no "
                                                            "[particles] section", section.dotted(wallKey)));
    section.expectAllTaken();
    if (boundary.type == BoundaryType::VelocityInlet && boundary.velocity.has_value() == boundary.normalVelocity.has_value())
        fail(section.where(), fmt::format("[{}] of type velocity_inlet needs exactly one of 'velocity' (vector) or "
                                          "'normal_velocity' (speed into the domain) [m/s]", section.path()));
    return boundary;
}

GasParams readGas(Section& section) {
    GasParams gas;
    gas.density = section.take<double>("density");
    gas.viscosity = section.take<double>("viscosity");
    gas.dt = section.take<double>("dt");
    gas.forceDt = section.take<bool>("force_dt");
    gas.turbulence = section.takeChoice<TurbulenceModel>("turbulence");
    gas.turbulenceIntensity = section.take<double>("turbulence_intensity");
    gas.turbulenceLengthScale = section.take<double>("turbulence_length_scale");
    gas.momentumModel = section.takeChoice<MomentumModel>("momentum_model");
    gas.voidage = section.take<double>("voidage");
    gas.convection = section.takeChoice<ConvectionScheme>("convection");
    gas.gradient = section.takeChoice<GradientChoice>("gradient");
    gas.velocityUpdate = section.takeChoice<VelocityUpdate>("velocity_update");
    gas.timeScheme = section.takeChoice<TimeScheme>("time_scheme");
    gas.momentumPredictor = section.takeChoice<MomentumPredictor>("momentum_predictor");
    gas.correctors = static_cast<int>(section.take<long long>("correctors"));
    gas.outerCorrectors = static_cast<int>(section.take<long long>("outer_correctors"));
    gas.nonOrthogonalCorrectors = static_cast<int>(section.take<long long>("non_orthogonal_correctors"));
    gas.velocityRelaxation = section.take<double>("velocity_relaxation");
    gas.pressureRelaxation = section.take<double>("pressure_relaxation");
    gas.pressureTolerance = section.take<double>("pressure_tolerance");
    gas.pressureReduction = section.take<double>("pressure_reduction");
    gas.pressurePreconditioner = section.takeChoice<PressurePreconditioner>("pressure_preconditioner");
    section.expectAllTaken();
    return gas;
}

ParticleParams readParticles(Section& section, std::vector<Section>& classSections) {
    ParticleParams particles;
    particles.density = section.take<double>("density");
    particles.diameter = section.takeOptional<double>("diameter").value_or(0.0);
    particles.sizeDistribution = section.takeChoice<SizeDistributionKind>("size_distribution");
    particles.diameterIs = section.takeChoice<CharacteristicDiameter>("diameter_is");
    particles.distributionBasis = section.takeChoice<DistributionBasis>("distribution_basis");
    particles.geometricStd = section.takeOptional<double>("geometric_std").value_or(0.0);
    particles.sizeCutoff = section.take<double>("size_cutoff");
    particles.count = section.take<long long>("count");
    particles.countOf = section.takeChoice<CountOf>("count_of");
    particles.fill = section.take<std::string>("fill");
    particles.fillWhere = section.whereKey("fill");
    particles.fillPattern = section.takeChoice<FillPattern>("fill_pattern");
    particles.fillSolidsFraction = section.take<double>("fill_solids_fraction");
    particles.contact = section.takeModel("contact");
    particles.youngsModulus = section.take<double>("youngs_modulus");
    particles.poissonRatio = section.take<double>("poisson_ratio");
    particles.restitution = section.take<double>("restitution");
    particles.friction = section.take<double>("friction");
    particles.rollingFriction = section.take<double>("rolling_friction");
    particles.rollingModel = section.takeModel("rolling_model");
    particles.rollingDamping = section.take<double>("rolling_damping");
    particles.rotation = section.take<bool>("rotation");
    particles.characteristicVelocity = section.takeOptional<double>("characteristic_velocity").value_or(0.0);
    particles.seed = static_cast<unsigned>(section.take<long long>("seed"));
    particles.neighbourSkin = section.take<double>("neighbour_skin");
    section.expectAllTaken();
    for (auto& entry : classSections) {
        SizeClassParams sizeClass;
        sizeClass.diameter = entry.take<double>("diameter");
        sizeClass.fraction = entry.take<double>("fraction");
        sizeClass.scaleFactor = entry.takeOptional<double>("scale_factor");
        entry.expectAllTaken();
        for (const SizeClassParams& earlier : particles.sizeClasses)
            if (earlier.diameter == sizeClass.diameter)
                fail(entry.whereKey("diameter"), fmt::format("{}.diameter = {}: that diameter has a class already; give "
                                                             "each class once", entry.path(), sizeClass.diameter));
        particles.sizeClasses.push_back(sizeClass);
    }
    if (particles.sizeDistribution == SizeDistributionKind::Classes) {
        if (particles.sizeClasses.empty())
            fail(section.whereKey("size_distribution"),
                 "particles.size_distribution = \"classes\" needs [[particles.size_class]] entries (diameter, fraction)");
        double total = 0.0;
        for (const SizeClassParams& sizeClass : particles.sizeClasses) total += sizeClass.fraction;
        if (std::abs(total - 1.0) > 1e-6)
            fail(classSections.front().whereKey("fraction"),
                 fmt::format("[[particles.size_class]]: the {} fractions of the {} classes sum to {:.9g}, expected 1",
                             nameOf(particles.distributionBasis), particles.sizeClasses.size(), total));
        particles.diameter = dem::SizeDistribution::fromParams(particles).sauterDiameter();   // the table's d32
    }
    return particles;
}

CoarseGrainingParams readCoarseGraining(Section& section, const std::optional<ParticleParams>& particles) {
    CoarseGrainingParams coarse;
    coarse.scaleFactor = section.take<double>("scale_factor");
    coarse.contactScaling = section.takeChoice<ContactScaling>("contact_scaling");
    coarse.timeStepBasis = section.takeChoice<TimeStepBasis>("time_step_basis");
    coarse.parcelVoidage = section.takeOptional<double>("parcel_voidage").value_or(0.0);
    coarse.propertyScaling = section.takeChoice<PropertyScaling>("property_scaling");
    section.expectAllTaken();
    if (section.anyGiven() && !particles)
        fail(section.where(), "[coarse_graining] needs a [particles] section to coarse-grain");
    // Lu & Benyahia: e_CG = sqrt(1 + (e0^2 - 1) l (1 - eps_C)^(1/3)) exists only for a positive argument.
    if (particles && (coarse.contactScaling == ContactScaling::Restitution ||
                      coarse.contactScaling == ContactScaling::RestitutionL3)) {
        const double e0 = particles->restitution;
        const double argument = 1.0 + (e0 * e0 - 1.0) * coarse.scaleFactor * std::cbrt(1.0 - coarse.parcelVoidage);
        if (argument <= 0.0)
            fail(section.whereKey("scale_factor"),
                 fmt::format("coarse_graining.scale_factor = {}: restitution scaling gives 1 + (e^2 - 1) l (1 - eps_C)^(1/3) "
                             "= {} <= 0 for restitution = {}, parcel_voidage = {}; use a smaller scale_factor or "
                             "contact_scaling = \"l3\"", coarse.scaleFactor, argument, e0, coarse.parcelVoidage));
    }
    return coarse;
}

EmmsBandParams readEmmsBand(Section& section) {
    EmmsBandParams band;
    band.voidageMin = section.take<double>("voidage_min");
    band.voidageMax = section.take<double>("voidage_max");
    band.a = section.take<std::array<double, 4>>("a");
    band.b = section.take<std::array<double, 4>>("b");
    band.c = section.take<std::array<double, 4>>("c");
    section.expectAllTaken();
    if (band.voidageMin >= band.voidageMax)
        fail(section.whereKey("voidage_max"), fmt::format("{}: expected voidage_min < voidage_max, got {} >= {}",
                                                          section.path(), band.voidageMin, band.voidageMax));
    return band;
}

CouplingParams readCoupling(Section& section, std::vector<Section>& bandSections, bool gasAndParticles) {
    CouplingParams coupling;
    coupling.drag = section.takeModel("drag");
    if (std::string correction = section.takeModel("drag_correction"); correction != kNoDragCorrection)
        coupling.dragCorrection = std::move(correction);
    coupling.voidage = section.takeChoice<VoidageModel>("voidage");
    coupling.smoothing = section.takeChoice<VoidageSmoothing>("smoothing");
    coupling.gasVelocityAtParcel = section.takeChoice<GasVelocityAtParcel>("gas_velocity_at_parcel");
    coupling.voidageRate = section.takeChoice<VoidageRate>("voidage_rate");
    coupling.scheme = section.takeChoice<CouplingScheme>("scheme");
    coupling.clusterSize = section.take<double>("cluster_size");
    coupling.clusterCells = static_cast<int>(section.take<long long>("cluster_cells"));
    coupling.bandwidth = section.takeOptional<double>("bandwidth").value_or(0.0);
    coupling.minVoidage = section.take<double>("min_voidage");
    coupling.emmsScale = section.take<double>("emms_scale");
    coupling.emmsFile = section.takeOptional<std::string>("emms_file").value_or("");
    section.expectAllTaken();
    for (auto& band : bandSections) coupling.emmsBands.push_back(readEmmsBand(band));

    if ((section.anyGiven() || !bandSections.empty()) && !gasAndParticles)
        fail(section.where(), "[coupling] needs both a [gas] and a [particles] section (coupling couples the two)");
    if (section.given("cluster_size") && section.given("cluster_cells") && coupling.clusterSize > 0.0)
        fail(section.whereKey("cluster_cells"),
             "coupling.cluster_cells: give cluster_size (metres) or cluster_cells, not both");
    if (coupling.dragCorrection == "table" && coupling.emmsFile.empty() == coupling.emmsBands.empty())
        fail(section.where(), "[coupling] with drag_correction = \"table\" needs exactly one of emms_file "
                              "(CSV) or [[coupling.emms_band]] entries");
    for (std::size_t i = 1; i < coupling.emmsBands.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (coupling.emmsBands[i].voidageMin < coupling.emmsBands[j].voidageMax &&
                coupling.emmsBands[j].voidageMin < coupling.emmsBands[i].voidageMax)
                fail(bandSections[i].where(), fmt::format("{} overlaps {} in voidage", bandSections[i].path(),
                                                          bandSections[j].path()));
    return coupling;
}

TimeParams readTime(Section& section) {
    TimeParams time;
    time.end = section.take<double>("end");
    const auto demDt = section.take<ConfigValue>("dem_dt");
    if (const auto* step = std::get_if<double>(&demDt)) time.demDt = *step;
    time.forceDt = section.take<bool>("force_dt");
    section.expectAllTaken();
    return time;
}

OutputParams readOutput(Section& section, std::vector<Section>& probeSections, std::vector<Section>& dropSections,
                        const TimeParams& time) {
    OutputParams output;
    output.vtkInterval = section.take<double>("vtk_interval");
    output.statisticsFrom = section.take<double>("statistics_from");
    output.probeInterval = section.take<double>("probe_interval");
    output.checkpointInterval = section.take<double>("checkpoint_interval");
    output.profileBins = static_cast<int>(section.take<long long>("profile_bins"));
    output.vtkEncoding = section.takeChoice<VtkEncoding>("vtk_encoding");
    section.expectAllTaken();
    if (output.statisticsFrom >= time.end)
        fail(section.whereKey("statistics_from"),
             fmt::format("output.statistics_from = {}: expected a start before time.end = {} [s]", output.statisticsFrom, time.end));

    // Probe and pressure-drop names share the columns of probes.csv and summary.json, so one namespace.
    std::map<std::string, std::string> columns;  // name -> where defined
    auto claim = [&](const Section& entry, const std::string& name) {
        if (auto [it, inserted] = columns.emplace(name, entry.whereKey("name")); !inserted)
            fail(entry.whereKey("name"), fmt::format("{}.name = \"{}\": duplicate name (already used at {})", entry.path(),
                                                     name, it->second.substr(0, it->second.size() - 1)));
    };
    for (auto& entry : probeSections) {
        ProbeParams probe;
        probe.name = entry.take<std::string>("name");
        probe.point = entry.take<Vector3>("point");
        entry.expectAllTaken();
        claim(entry, probe.name);
        output.probes.push_back(probe);
    }
    for (auto& entry : dropSections) {
        PressureDropParams drop;
        drop.name = entry.take<std::string>("name");
        drop.from = entry.take<std::string>("from");
        drop.to = entry.take<std::string>("to");
        entry.expectAllTaken();
        claim(entry, drop.name);
        for (const auto& [keyName, probeName] : {std::pair{"from", drop.from}, std::pair{"to", drop.to}}) {
            const std::string& wanted = probeName;   // clang 14 cannot capture a structured binding
            const bool known = std::any_of(output.probes.begin(), output.probes.end(),
                                           [&](const ProbeParams& probe) { return probe.name == wanted; });
            if (!known) {
                std::vector<std::string> names;
                for (const auto& probe : output.probes) names.push_back(probe.name);
                const auto nearest = nearestName(probeName, names);
                fail(entry.whereKey(keyName),
                     fmt::format("{}.{} = \"{}\": no [[output.probe]] of that name{}{}", entry.path(), keyName, probeName,
                                 nearest ? fmt::format(" (did you mean '{}'?)", *nearest) : "",
                                 names.empty() ? "; no probes are defined" : fmt::format("; probes: {}", fmt::join(names, ", "))));
            }
        }
        if (drop.from == drop.to)
            fail(entry.whereKey("to"), fmt::format("{}: from and to name the same probe \"{}\"", entry.path(), drop.to));
        output.pressureDrops.push_back(drop);
    }
    return output;
}

std::vector<Section> takeArray(Resolved& resolved, const std::string& path) {
    auto found = resolved.arrays.find(path);
    if (found == resolved.arrays.end()) return {};
    return std::move(found->second);
}

// --- Reading the file ---------------------------------------------------------------------------------

std::string readText(const fs::path& file, const std::string& display) {
    std::error_code error;
    if (!fs::exists(file, error)) fail(display + ":", "cannot open the config file: no such file");
    if (fs::is_directory(file, error)) fail(display + ":", "is a folder, expected a .toml file");
    const auto size = fs::file_size(file, error);
    if (!error && size > maxConfigBytes)
        fail(display + ":", fmt::format("{} bytes is too large for a case config; is this the right file?", size));
    std::ifstream stream(file, std::ios::binary);
    if (!stream) fail(display + ":", "cannot open the config file for reading");
    std::ostringstream content;
    content << stream.rdbuf();
    if (stream.bad()) fail(display + ":", "read error");
    std::string text = content.str();
    if (const auto nul = text.find('\0'); nul != std::string::npos) {
        const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n');
        fail(fmt::format("{}:{}:", display, line), "binary file (NUL byte); expected a UTF-8 TOML text");
    }
    return text;
}

toml::table parseText(const std::string& text, const std::string& display) {
    try {
        return toml::parse(text, display);
    } catch (const toml::parse_error& error) {
        std::string description(error.description());
        if (description.find("utf-8") != std::string::npos) description += " (binary or non-UTF-8 file? expected UTF-8 TOML)";
        if (description.find("end-of-file") != std::string::npos) description += " (truncated file?)";
        throw InputError(fmt::format("{}:{}:{}: {}", display, error.source().begin.line, error.source().begin.column,
                                     description));
    }
}

// --- Writing ------------------------------------------------------------------------------------------

using Values = std::map<std::string, ConfigValue>;

// An enum choice as the config writes it (the name table of engine/graph/CaseParams.hpp).
template <NamedChoice E>
ConfigValue named(E value) {
    return std::string(nameOf(value));
}

Values meshValues(const MeshParams& mesh) {
    // size and elements apply to .geo files only; the reader refuses them for a .msh.
    if (mesh.file.extension() == ".msh") return {{"file", mesh.file.generic_string()}, {"renumber", mesh.renumber}};
    return {{"file", mesh.file.generic_string()}, {"size", mesh.size}, {"elements", named(mesh.elements)}, {"renumber", mesh.renumber}};
}

Values boundaryValues(const BoundaryParams& boundary) {
    Values values{{"type", named(boundary.type)}, {"pressure", boundary.pressure}};
    if (boundary.velocity) values["velocity"] = *boundary.velocity;
    if (boundary.normalVelocity) values["normal_velocity"] = *boundary.normalVelocity;
    if (boundary.massFlow) values["mass_flow"] = *boundary.massFlow;
    if (boundary.wallYoungsModulus) values["youngs_modulus"] = *boundary.wallYoungsModulus;
    if (boundary.wallPoissonRatio) values["poisson_ratio"] = *boundary.wallPoissonRatio;
    if (boundary.wallRestitution) values["restitution"] = *boundary.wallRestitution;
    if (boundary.wallFriction) values["friction"] = *boundary.wallFriction;
    if (boundary.wallRollingFriction) values["rolling_friction"] = *boundary.wallRollingFriction;
    return values;
}

Values gasValues(const GasParams& gas) {
    return {{"density", gas.density}, {"viscosity", gas.viscosity}, {"dt", gas.dt}, {"force_dt", gas.forceDt},
            {"turbulence", named(gas.turbulence)},
            {"turbulence_intensity", gas.turbulenceIntensity}, {"turbulence_length_scale", gas.turbulenceLengthScale},
            {"momentum_model", named(gas.momentumModel)}, {"voidage", gas.voidage},
            {"convection", named(gas.convection)}, {"gradient", named(gas.gradient)},
            {"velocity_update", named(gas.velocityUpdate)}, {"time_scheme", named(gas.timeScheme)},
            {"momentum_predictor", named(gas.momentumPredictor)},
            {"correctors", static_cast<long long>(gas.correctors)},
            {"outer_correctors", static_cast<long long>(gas.outerCorrectors)},
            {"non_orthogonal_correctors", static_cast<long long>(gas.nonOrthogonalCorrectors)},
            {"velocity_relaxation", gas.velocityRelaxation}, {"pressure_relaxation", gas.pressureRelaxation},
            {"pressure_tolerance", gas.pressureTolerance}, {"pressure_reduction", gas.pressureReduction},
            {"pressure_preconditioner", named(gas.pressurePreconditioner)}};
}

Values particleValues(const ParticleParams& particles) {
    return {{"density", particles.density}, {"diameter", particles.diameter},
            {"size_distribution", named(particles.sizeDistribution)}, {"diameter_is", named(particles.diameterIs)},
            {"distribution_basis", named(particles.distributionBasis)}, {"geometric_std", particles.geometricStd},
            {"size_cutoff", particles.sizeCutoff}, {"count", particles.count},
            {"count_of", named(particles.countOf)}, {"fill", particles.fill}, {"fill_pattern", named(particles.fillPattern)},
            {"fill_solids_fraction", particles.fillSolidsFraction}, {"contact", particles.contact},
            {"youngs_modulus", particles.youngsModulus}, {"poisson_ratio", particles.poissonRatio},
            {"restitution", particles.restitution}, {"friction", particles.friction},
            {"rolling_friction", particles.rollingFriction}, {"rolling_model", particles.rollingModel},
            {"rolling_damping", particles.rollingDamping}, {"rotation", particles.rotation},
            {"characteristic_velocity", particles.characteristicVelocity},
            {"seed", static_cast<long long>(particles.seed)}, {"neighbour_skin", particles.neighbourSkin}};
}

Values coarseGrainingValues(const CoarseGrainingParams& coarse) {
    return {{"scale_factor", coarse.scaleFactor}, {"contact_scaling", named(coarse.contactScaling)},
            {"time_step_basis", named(coarse.timeStepBasis)}, {"parcel_voidage", coarse.parcelVoidage},
            {"property_scaling", named(coarse.propertyScaling)}};
}

Values couplingValues(const CouplingParams& coupling) {
    Values values{{"drag", coupling.drag},
                  {"drag_correction", coupling.dragCorrection.value_or(kNoDragCorrection)},
                  {"voidage", named(coupling.voidage)}, {"smoothing", named(coupling.smoothing)},
                  {"gas_velocity_at_parcel", named(coupling.gasVelocityAtParcel)},
                  {"voidage_rate", named(coupling.voidageRate)}, {"scheme", named(coupling.scheme)},
                  {"cluster_size", coupling.clusterSize}, {"bandwidth", coupling.bandwidth},
                  {"min_voidage", coupling.minVoidage}, {"emms_scale", coupling.emmsScale}};
    // cluster_cells only counts when no cluster_size is given; the reader refuses both together.
    if (coupling.clusterSize == 0.0) values["cluster_cells"] = static_cast<long long>(coupling.clusterCells);
    if (!coupling.emmsFile.empty()) values["emms_file"] = coupling.emmsFile.generic_string();
    return values;
}

Values timeValues(const TimeParams& time) {
    return {{"end", time.end},
            {"dem_dt", time.demDt ? ConfigValue(*time.demDt) : ConfigValue(std::string("auto"))},
            {"force_dt", time.forceDt}};
}

Values outputValues(const OutputParams& output) {
    return {{"vtk_interval", output.vtkInterval}, {"statistics_from", output.statisticsFrom},
            {"probe_interval", output.probeInterval}, {"checkpoint_interval", output.checkpointInterval},
            {"profile_bins", static_cast<long long>(output.profileBins)},
            {"vtk_encoding", named(output.vtkEncoding)}};
}

// TOML text of one value. Floats are written in their shortest round-trip form (toml++'s own writer
// uses 17 digits, which reads 0.3 back exactly but prints 0.29999999999999999).
std::string tomlNumber(double number) {
    std::string text = fmt::format("{}", number);
    if (text.find_first_of(".eEn") == std::string::npos) text += ".0";  // "3" would read back as an integer
    return text;
}

std::string tomlValue(const ConfigValue& value) {
    struct Writer {
        std::string operator()(double number) const { return tomlNumber(number); }
        std::string operator()(long long number) const { return std::to_string(number); }
        std::string operator()(bool flag) const { return flag ? "true" : "false"; }
        std::string operator()(const std::string& text) const {
            std::ostringstream quoted;
            quoted << toml::value<std::string>(text);  // toml++ does the quoting and escaping
            return quoted.str();
        }
        std::string operator()(const std::array<double, 3>& v) const { return list(v.begin(), v.end()); }
        std::string operator()(const std::array<double, 4>& v) const { return list(v.begin(), v.end()); }
        static std::string list(const double* begin, const double* end) {
            std::vector<std::string> items;
            for (auto it = begin; it != end; ++it) items.push_back(tomlNumber(*it));
            return fmt::format("[{}]", fmt::join(items, ", "));
        }
    };
    return std::visit(Writer{}, value);
}

std::string tomlKey(const std::string& name) {
    const bool bare = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    return bare ? name : tomlValue(name);
}

// One table: its header, then the keys that apply (their condition holds) and have a value, in schema
// order with their units: exactly what loadConfig accepts.
void writeTable(std::ostringstream& out, const std::string& header, const std::string& schemaPath, const Values& values) {
    const SectionSchema* schema = findSection(schemaPath);
    if (!schema) throw std::logic_error("resolvedToml: no schema for " + schemaPath);
    for (const auto& [name, value] : values)
        if (!findKey(*schema, name)) throw std::logic_error("resolvedToml: " + schemaPath + "." + name + " is not in the schema");
    out << "\n" << header << "\n";
    for (const auto& key : schema->keys) {
        auto found = values.find(key.name);
        if (found == values.end() || !holds(values, key.appliesWhen)) continue;
        const std::string line = key.name + " = " + tomlValue(found->second);
        if (key.unit.empty() || key.unit == "-") out << line << "\n";
        else out << fmt::format("{:<40} # [{}]\n", line, key.unit);
    }
}

} // namespace

CaseParams loadConfig(const std::filesystem::path& caseOrToml, const std::vector<std::string>& overrides) {
    CaseParams params;
    std::error_code error;
    params.configFile = fs::is_directory(caseOrToml, error) ? caseOrToml / "case.toml" : caseOrToml;
    params.caseDir = params.configFile.parent_path().empty() ? fs::path(".") : params.configFile.parent_path();
    const std::string display = params.configFile.string();
    if (fs::is_directory(caseOrToml, error) && !fs::exists(params.configFile, error))
        fail(caseOrToml.string() + ":", "no case.toml in this folder (CASE is a folder holding case.toml or a .toml file)");

    const std::string text = readText(params.configFile, display);
    toml::table root = parseText(text, display);
    if (root.empty())
        fail(display + ":1:", "empty config: expected at least a [mesh] section with file = \"<mesh>.geo|.msh\"");

    Origins origins(display);
    for (const auto& override : overrides) applyOverride(root, override, origins);

    Resolved resolved = SchemaWalker(origins).run(root);

    Section& caseSection = resolved.tables.at("case");
    const auto name = caseSection.takeOptional<std::string>("name");
    params.gravity = caseSection.take<Vector3>("gravity");
    caseSection.expectAllTaken();
    params.name = name ? *name : fs::weakly_canonical(fs::absolute(params.caseDir), error).filename().string();

    params.mesh = readMesh(resolved.tables.at("mesh"));
    // toml++ tables iterate in key order, so boundaries come sorted by name: stable across round trips.
    // Absent [gas] / [particles] were resolved from defaults only to keep one code path: nothing to read.
    const bool hasGas = root.contains("gas"), hasParticles = root.contains("particles");
    for (auto& section : resolved.boundaries) params.boundaries.push_back(readBoundary(section, hasParticles));

    Section& gasSection = resolved.tables.at("gas");
    Section& particleSection = resolved.tables.at("particles");
    if (hasGas) params.gas = readGas(gasSection);
    auto sizeClasses = takeArray(resolved, "particles.size_class");
    if (hasParticles) params.particles = readParticles(particleSection, sizeClasses);
    params.coarseGraining = readCoarseGraining(resolved.tables.at("coarse_graining"), params.particles);
    if (params.coarseGraining.propertyScaling == PropertyScaling::Pi && !hasGas)
        fail(resolved.tables.at("coarse_graining").whereKey("property_scaling"),
             "coarse_graining.property_scaling = \"pi\" scales the particle density against the gas's and the gas "
             "viscosity; it needs a [gas] section (a pure-DEM run coarse-grains with contact_scaling)");
    auto bands = takeArray(resolved, "coupling.emms_band");
    params.coupling = readCoupling(resolved.tables.at("coupling"), bands, hasGas && hasParticles);
    params.time = readTime(resolved.tables.at("time"));
    auto probes = takeArray(resolved, "output.probe");
    auto drops = takeArray(resolved, "output.pressure_drop");
    params.output = readOutput(resolved.tables.at("output"), probes, drops, params.time);
    // Sections of effects' own keys: validated by the walk like every other, kept as values for the effect.
    for (const SectionSchema& section : config::SectionRegistry::instance().sections()) {
        if (section.kind != SectionKind::Table)
            throw std::logic_error("config section [" + section.path + "] of an effect: only plain tables are supported");
        if (!root.contains(section.path)) continue;
        auto& values = params.effectSections[section.path];
        Section& read = resolved.tables.at(section.path);
        for (const KeySchema& key : section.keys)
            if (auto value = read.takeOptional<ConfigValue>(key.name)) values[key.name] = *value;
        read.expectAllTaken();
    }
    return params;
}

std::string resolvedToml(const CaseParams& params) {
    std::ostringstream out;
    out << "# Resolved configuration of case '" << params.name << "': every key with the value in effect.\n";
    writeTable(out, "[case]", "case", {{"name", params.name}, {"gravity", params.gravity}});
    writeTable(out, "[mesh]", "mesh", meshValues(params.mesh));
    for (const auto& boundary : params.boundaries)
        writeTable(out, "[boundary." + tomlKey(boundary.name) + "]", "boundary", boundaryValues(boundary));
    if (params.gas) writeTable(out, "[gas]", "gas", gasValues(*params.gas));
    if (params.particles) {
        writeTable(out, "[particles]", "particles", particleValues(*params.particles));
        for (const SizeClassParams& sizeClass : params.particles->sizeClasses) {
            Values values{{"diameter", sizeClass.diameter}, {"fraction", sizeClass.fraction}};
            if (sizeClass.scaleFactor) values["scale_factor"] = *sizeClass.scaleFactor;
            writeTable(out, "[[particles.size_class]]", "particles.size_class", values);
        }
        writeTable(out, "[coarse_graining]", "coarse_graining", coarseGrainingValues(params.coarseGraining));
    }
    if (params.gas && params.particles) {
        const Values values = couplingValues(params.coupling);
        writeTable(out, "[coupling]", "coupling", values);
        if (holds(values, findSection("coupling.emms_band")->appliesWhen))
            for (const auto& band : params.coupling.emmsBands)
                writeTable(out, "[[coupling.emms_band]]", "coupling.emms_band",
                           {{"voidage_min", band.voidageMin}, {"voidage_max", band.voidageMax}, {"a", band.a}, {"b", band.b},
                            {"c", band.c}});
    }
    for (const auto& [path, values] : params.effectSections)
        writeTable(out, "[" + path + "]", path, Values(values.begin(), values.end()));
    writeTable(out, "[time]", "time", timeValues(params.time));
    writeTable(out, "[output]", "output", outputValues(params.output));
    for (const auto& probe : params.output.probes)
        writeTable(out, "[[output.probe]]", "output.probe", {{"name", probe.name}, {"point", probe.point}});
    for (const auto& drop : params.output.pressureDrops)
        writeTable(out, "[[output.pressure_drop]]", "output.pressure_drop",
                   {{"name", drop.name}, {"from", drop.from}, {"to", drop.to}});
    return out.str();
}

} // namespace cgdem::io
