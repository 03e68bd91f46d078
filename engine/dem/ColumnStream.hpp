#pragma once
// Binary columns for the DEM checkpoint section: trivially copyable values through
// engine/graph/CheckpointStream.hpp, and Vec3 columns as their flat doubles (Eigen vectors are three
// contiguous doubles, but not formally trivially copyable). A column read back must have the length the
// caller expects (the parcel or pair count it belongs to), else the section is refused.
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "engine/dem/ParcelArrays.hpp"
#include "engine/graph/CheckpointStream.hpp"

namespace cgdem::dem::column {

template <class T>
void write(std::ostream& out, const std::vector<T>& values) {
    graph::checkpoint::writeVector(out, values);
}
inline void write(std::ostream& out, const std::vector<Vec3>& values) {
    graph::checkpoint::write<std::uint64_t>(out, 3 * values.size());   // a vector<double> of the flat values
    out.write(reinterpret_cast<const char*>(values.empty() ? nullptr : values.front().data()),
              static_cast<std::streamsize>(values.size() * 3 * sizeof(double)));
}

template <class T>
void read(std::istream& in, std::vector<T>& values) {
    values = graph::checkpoint::readVector<T>(in);
}
inline void read(std::istream& in, std::vector<Vec3>& values) {
    const std::vector<double> flat = graph::checkpoint::readVector<double>(in);
    if (flat.size() % 3 != 0) throw std::runtime_error("a vector column's length is not a multiple of 3");
    values.resize(flat.size() / 3);
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
}

// Reads a column that must hold `expected` entries (`what` names it in the error).
template <class T>
void readSized(std::istream& in, std::vector<T>& values, std::size_t expected, const char* what) {
    read(in, values);
    if (values.size() != expected)
        throw std::runtime_error(fmt::format("DEM column '{}' holds {} entries, expected {}", what, values.size(), expected));
}

} // namespace cgdem::dem::column
