#include "engine/dem/ContactModel.hpp"

namespace cgdem::dem {

std::unique_ptr<NormalContactModel> makeContactModel(const std::string& name, const std::string& key) {
    return ContactModelRegistry::instance().create(name, key);
}

} // namespace cgdem::dem
