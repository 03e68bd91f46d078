#pragma once
// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, the checksum of zlib, PNG and gzip), table-driven.
// Own implementation so that checkpoints need no extra library; crc32("123456789") = 0xCBF43926.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace cgdem::io {

class Crc32 {
public:
    void update(const void* data, std::size_t size) {
        const auto* bytes = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < size; ++i) state_ = table()[(state_ ^ bytes[i]) & 0xFFu] ^ (state_ >> 8);
    }
    void update(std::string_view text) { update(text.data(), text.size()); }
    std::uint32_t value() const { return state_ ^ 0xFFFFFFFFu; }

    static std::uint32_t of(std::string_view text) {
        Crc32 crc;
        crc.update(text);
        return crc.value();
    }

private:
    static const std::array<std::uint32_t, 256>& table() {
        static const std::array<std::uint32_t, 256> entries = [] {
            std::array<std::uint32_t, 256> t{};
            for (std::uint32_t n = 0; n < 256; ++n) {
                std::uint32_t c = n;
                for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
                t[n] = c;
            }
            return t;
        }();
        return entries;
    }
    std::uint32_t state_ = 0xFFFFFFFFu;
};

} // namespace cgdem::io
