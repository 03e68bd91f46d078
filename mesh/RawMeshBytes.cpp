#include "mesh/RawMeshBytes.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

namespace cgdem::mesh {
namespace {

class Writer {
public:
    template <class T>
    void value(const T& item) {
        static_assert(std::is_trivially_copyable_v<T>);
        bytes_.append(reinterpret_cast<const char*>(&item), sizeof(T));
    }
    template <class T>
    void vector(const std::vector<T>& items) {
        static_assert(std::is_trivially_copyable_v<T>);
        value<std::uint64_t>(items.size());
        if (!items.empty()) bytes_.append(reinterpret_cast<const char*>(items.data()), items.size() * sizeof(T));
    }
    void string(const std::string& text) {
        value<std::uint64_t>(text.size());
        bytes_.append(text);
    }
    std::string take() { return std::move(bytes_); }

private:
    std::string bytes_;
};

class Reader {
public:
    explicit Reader(std::string_view bytes) : bytes_(bytes) {}
    template <class T>
    T value() {
        T item{};
        std::memcpy(&item, take(sizeof(T)), sizeof(T));
        return item;
    }
    template <class T>
    std::vector<T> vector() {
        const auto count = value<std::uint64_t>();
        if (count > (bytes_.size() - at_) / sizeof(T)) fail();
        std::vector<T> items(static_cast<std::size_t>(count));
        if (count > 0) std::memcpy(items.data(), take(items.size() * sizeof(T)), items.size() * sizeof(T));
        return items;
    }
    std::string string() {
        const auto count = value<std::uint64_t>();
        if (count > bytes_.size() - at_) fail();
        return std::string(take(static_cast<std::size_t>(count)), static_cast<std::size_t>(count));
    }
    bool atEnd() const { return at_ == bytes_.size(); }

private:
    [[noreturn]] static void fail() { throw std::runtime_error("corrupt mesh bytes from the mesh-reading child process"); }
    const char* take(std::size_t count) {
        if (count > bytes_.size() - at_) fail();
        const char* start = bytes_.data() + at_;
        at_ += count;
        return start;
    }
    std::string_view bytes_;
    std::size_t at_ = 0;
};

} // namespace

std::string encodeRawMesh(const RawMesh& mesh) {
    Writer out;
    out.string(mesh.source);
    std::vector<double> coordinates;   // Eigen vectors are not guaranteed trivially copyable
    coordinates.reserve(3 * mesh.points.size());
    for (const Vec3& point : mesh.points) coordinates.insert(coordinates.end(), {point.x(), point.y(), point.z()});
    out.vector(coordinates);
    out.vector(mesh.pointTags);
    out.vector(mesh.cellTypes);
    out.vector(mesh.cellPointOffsets);
    out.vector(mesh.cellPoints);
    out.vector(mesh.cellTags);
    out.value<std::uint64_t>(mesh.surfaceGroups.size());
    for (const SurfaceGroup& group : mesh.surfaceGroups) {
        out.string(group.name);
        out.value(group.tag);
        out.vector(group.facePointOffsets);
        out.vector(group.facePoints);
        out.vector(group.elementTags);
    }
    return out.take();
}

RawMesh decodeRawMesh(std::string_view bytes) {
    Reader in(bytes);
    RawMesh mesh;
    mesh.source = in.string();
    const std::vector<double> coordinates = in.vector<double>();
    if (coordinates.size() % 3 != 0) throw std::runtime_error("corrupt mesh bytes from the mesh-reading child process");
    mesh.points.reserve(coordinates.size() / 3);
    for (std::size_t k = 0; k < coordinates.size(); k += 3)
        mesh.points.emplace_back(coordinates[k], coordinates[k + 1], coordinates[k + 2]);
    mesh.pointTags = in.vector<std::int64_t>();
    mesh.cellTypes = in.vector<CellType>();
    mesh.cellPointOffsets = in.vector<Index>();
    mesh.cellPoints = in.vector<Index>();
    mesh.cellTags = in.vector<std::int64_t>();
    const auto groups = in.value<std::uint64_t>();
    for (std::uint64_t k = 0; k < groups; ++k) {
        SurfaceGroup group;
        group.name = in.string();
        group.tag = in.value<int>();
        group.facePointOffsets = in.vector<Index>();
        group.facePoints = in.vector<Index>();
        group.elementTags = in.vector<std::int64_t>();
        mesh.surfaceGroups.push_back(std::move(group));
    }
    if (!in.atEnd()) throw std::runtime_error("corrupt mesh bytes from the mesh-reading child process");
    return mesh;
}

} // namespace cgdem::mesh
