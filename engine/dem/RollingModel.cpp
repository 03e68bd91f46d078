#include "engine/dem/RollingModel.hpp"

namespace cgdem::dem {

std::unique_ptr<RollingModel> makeRollingModel(const std::string& name, const std::string& key) {
    return RollingModelRegistry::instance().create(name, key);
}

} // namespace cgdem::dem
