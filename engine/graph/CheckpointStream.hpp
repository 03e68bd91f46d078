#pragma once
// Raw binary helpers for SimulationState::CheckpointSection hooks: trivially copyable values and vectors
// of them, in the machine's own byte order (a checkpoint restarts on the machine family that wrote it;
// io/Checkpoint refuses a file whose checksum or lengths do not match, so a foreign file is caught there).
// A vector is its element count (u64) followed by its bytes.
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace cgdem::graph::checkpoint {

template <class T>
void write(std::ostream& out, const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <class T>
T read(std::istream& in) {
    static_assert(std::is_trivially_copyable_v<T>);
    T value{};
    if (!in.read(reinterpret_cast<char*>(&value), sizeof(T))) throw std::runtime_error("checkpoint section ends early");
    return value;
}

template <class T>
void writeVector(std::ostream& out, const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    write<std::uint64_t>(out, values.size());
    out.write(reinterpret_cast<const char*>(values.data()), static_cast<std::streamsize>(values.size() * sizeof(T)));
}

// Reads a vector written by writeVector. The file checksum is verified before any section is read;
// `maxCount` is a second line of defence against a length that would allocate the machine away.
template <class T>
std::vector<T> readVector(std::istream& in, std::uint64_t maxCount = std::uint64_t(1) << 40) {
    const auto count = read<std::uint64_t>(in);
    if (count > maxCount) throw std::runtime_error("checkpoint section holds an implausible array length");
    // A length beyond the bytes left in the section is refused before the array is allocated (a corrupt
    // length would otherwise allocate, and zero-fill, terabytes).
    const auto here = in.tellg();
    if (here >= 0 && in.seekg(0, std::ios::end)) {
        const auto end = in.tellg();
        in.seekg(here);
        const auto left = static_cast<std::uint64_t>(end - here);
        if (count > left / sizeof(T))
            throw std::runtime_error("checkpoint section holds an array of " + std::to_string(count) + " entries of " +
                                     std::to_string(sizeof(T)) + " bytes, but only " + std::to_string(left) +
                                     " bytes remain");
    }
    in.clear();
    std::vector<T> values(static_cast<std::size_t>(count));
    if (!in.read(reinterpret_cast<char*>(values.data()), static_cast<std::streamsize>(count * sizeof(T))))
        throw std::runtime_error("checkpoint section ends early");
    return values;
}

inline void writeString(std::ostream& out, const std::string& text) {
    writeVector(out, std::vector<char>(text.begin(), text.end()));
}
inline std::string readString(std::istream& in) {
    const auto chars = readVector<char>(in);
    return std::string(chars.begin(), chars.end());
}

} // namespace cgdem::graph::checkpoint
