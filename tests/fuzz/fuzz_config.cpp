// libFuzzer target: the case config reader (io/Config) on arbitrary bytes as case.toml. A config that
// loads must also round-trip: its resolved TOML loads again to the same resolved TOML (so the writer
// never emits what the reader refuses).
#include "FuzzSupport.hpp"
#include "io/Config.hpp"
#include "mesh/InputError.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace cgdem;
    const auto file = fuzz::writeInput("case.toml", data, size);
    try {
        const CaseParams params = io::loadConfig(file);
        const std::string resolved = io::resolvedToml(params);
        const auto again = fuzz::writeInput("resolved.toml", reinterpret_cast<const std::uint8_t*>(resolved.data()),
                                            resolved.size());
        std::string second;
        try {
            second = io::resolvedToml(io::loadConfig(again));
        } catch (const InputError& error) {
            fuzz::defect("the resolved config of a good config is refused", &error);
        }
        if (second != resolved) fuzz::defect("the resolved config does not round-trip", nullptr);
    } catch (const InputError&) {
    } catch (const std::exception& error) {
        fuzz::defect("not an InputError", &error);
    }
    return 0;
}
