#pragma once
// A run-time selection table per model family (OpenFOAM's runTimeSelectionTable, LAMMPS' style table):
// each model file registers its factory under its config name with CGDEM_REGISTER_MODEL, so adding a
// model adds a file and edits no central switch. An unknown name is an InputError that starts with the
// config key and lists the valid names. The registry is the one list of its family's names: the config
// schema offers names() as the key's choices (io/ConfigSchema.cpp), so a case naming an unregistered
// model is refused when it is read.
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "mesh/InputError.hpp"

namespace cgdem::dem {

template <class Base>
class ModelRegistry {
public:
    using Factory = std::function<std::unique_ptr<Base>()>;

    static ModelRegistry& instance() {
        static ModelRegistry registry;   // function-local: safe against static-initialisation order
        return registry;
    }
    void add(const std::string& name, Factory factory) {
        if (!factories_.emplace(name, std::move(factory)).second)
            throw std::logic_error("model registered twice: " + name);
    }
    // `key` names the config entry for the message, e.g. "particles.contact".
    std::unique_ptr<Base> create(const std::string& name, const std::string& key) const {
        auto it = factories_.find(name);
        if (it == factories_.end())
            throw InputError(key + ": unknown " + Base::family() + " model '" + name + "'; valid: " + validNames());
        return it->second();
    }
    bool contains(const std::string& name) const { return factories_.count(name) > 0; }
    // Every registered name, sorted.
    std::vector<std::string> names() const {
        std::vector<std::string> list;
        for (const auto& [name, factory] : factories_) list.push_back(name);
        return list;
    }
    std::string validNames() const {
        std::string names;
        for (const auto& [name, factory] : factories_) names += (names.empty() ? "" : ", ") + name;
        return names;
    }

private:
    std::map<std::string, Factory> factories_;   // sorted: the listed valid names are reproducible
};

namespace detail {
template <class Base, class Model>
struct ModelRegistrar {
    explicit ModelRegistrar(const std::string& name) {
        ModelRegistry<Base>::instance().add(name, [] { return std::make_unique<Model>(); });
    }
};
} // namespace detail

} // namespace cgdem::dem

#define CGDEM_MODEL_CONCAT_INNER(a, b) a##b
#define CGDEM_MODEL_CONCAT(a, b) CGDEM_MODEL_CONCAT_INNER(a, b)
// CGDEM_REGISTER_MODEL(NormalContactModel, HertzMindlin, "hertz_mindlin")
#define CGDEM_REGISTER_MODEL(Base, Model, name)                                                              \
    static const ::cgdem::dem::detail::ModelRegistrar<Base, Model> CGDEM_MODEL_CONCAT(cgdemModelRegistrar_,    \
                                                                                      __LINE__)(name)
