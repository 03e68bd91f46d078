#include "engine/graph/FieldStore.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <istream>
#include <ostream>
#include <sstream>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "engine/graph/CheckpointStream.hpp"

namespace cgdem::graph {

const char* locationName(Location location) {
    switch (location) {
        case Location::Cell: return "cell";
        case Location::Face: return "face";
        case Location::InternalFace: return "internal face";
        case Location::BoundaryFace: return "boundary face";
        case Location::Parcel: return "parcel";
        case Location::ContactPair: return "contact pair";
        case Location::Global: return "global";
    }
    return "?";
}

const char* stencilName(Stencil stencil) {
    switch (stencil) {
        case Stencil::OwnCell: return "own cell";
        case Stencil::FaceNeighbours: return "face neighbours";
        case Stencil::VertexNeighbours: return "vertex neighbours";
    }
    return "?";
}

namespace detail {

constexpr std::size_t kAnyCount = static_cast<std::size_t>(-1);   // a load that takes the saved length (pairs)

template <class T>
struct Column final : ColumnBase {
    std::vector<T> owned;        // the storage of a declared field; an adopted one lives with its owner
    std::vector<T>* storage;
    T initial;
    Column(std::size_t size, T init) : owned(size, init), storage(&owned), initial(init) {}
    Column(std::vector<T>& external, T init) : storage(&external), initial(init) {}
    std::vector<T>& values() const { return *storage; }
    void rebind(void* external) override { storage = static_cast<std::vector<T>*>(external); }

    // Elements as raw bytes: Eigen's fixed vectors are their contiguous doubles, the others trivially copyable.
    const char* bytes() const { return reinterpret_cast<const char*>(values().data()); }
    std::size_t size() const override { return values().size(); }
    std::size_t capacityBytes() const override { return values().capacity() * sizeof(T); }
    std::size_t elementBytes() const override { return sizeof(T); }
    int components() const override { return ElementTraits<T>::components; }
    bool integer() const override { return !std::is_same_v<T, double> && !std::is_same_v<T, Eigen::Vector3d>; }
    const char* typeName() const override { return ElementTraits<T>::name; }
    void appendDefault(std::size_t count) override { values().insert(values().end(), count, initial); }
    void reserve(std::size_t count) override { values().reserve(count); }
    void compact(const std::vector<char>& keep) override {
        std::size_t out = 0;
        for (std::size_t i = 0; i < values().size(); ++i)
            if (keep[i]) values()[out++] = values()[i];
        values().resize(out);
    }
    void permute(const std::vector<std::size_t>& order) override {
        const std::vector<T> copy = values();
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, order.size(), 4096), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t k = r.begin(); k < r.end(); ++k) values()[k] = copy[order[k]];
        });
    }
    void save(std::ostream& out) const override {
        checkpoint::write<std::uint64_t>(out, values().size());
        out.write(bytes(), static_cast<std::streamsize>(values().size() * sizeof(T)));
    }
    void load(std::istream& in, std::size_t expected, const std::string& name) override {
        const auto count = checkpoint::read<std::uint64_t>(in);
        if (expected != kAnyCount && count != expected)
            throw std::runtime_error(fmt::format("field '{}' holds {} entries in the checkpoint, this scene has {}", name, count, expected));
        std::vector<char> raw(static_cast<std::size_t>(count) * sizeof(T));
        if (!in.read(raw.data(), static_cast<std::streamsize>(raw.size()))) throw std::runtime_error("checkpoint section ends early");
        values().resize(static_cast<std::size_t>(count));
        if (!raw.empty()) std::memcpy(static_cast<void*>(values().data()), raw.data(), raw.size());
    }
    std::span<const double> real(std::vector<double>& buffer) const override {
        if constexpr (std::is_same_v<T, double>) {
            return {values().data(), values().size()};
        } else if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
            return {values().empty() ? nullptr : values().front().data(), 3 * values().size()};
        } else {
            buffer.assign(values().begin(), values().end());
            return buffer;
        }
    }
    std::span<const std::int64_t> integers(std::vector<std::int64_t>& buffer) const override {
        if constexpr (std::is_same_v<T, std::int64_t>) {
            return {values().data(), values().size()};
        } else if constexpr (std::is_integral_v<T>) {
            buffer.assign(values().begin(), values().end());
            return buffer;
        } else {
            buffer.clear();
            return buffer;
        }
    }
};

// A field that is one Eigen object of its owner: rows are the entries (cells or faces), columns the components.
template <class T>
struct ObjectColumn final : ColumnBase {
    T* storage;   // the owner's object
    long extent;   // the declared number of entries, which a checkpoint must hold; declared empty: sized on demand (the owner checks)
    explicit ObjectColumn(T* external) : storage(external), extent(static_cast<long>(external->rows())) {}
    T& value() const { return *storage; }
    void rebind(void* external) override { storage = static_cast<T*>(external); }

    std::size_t size() const override { return static_cast<std::size_t>(value().rows()); }
    std::size_t capacityBytes() const override { return static_cast<std::size_t>(value().size()) * sizeof(double); }
    std::size_t elementBytes() const override { return static_cast<std::size_t>(T::ColsAtCompileTime) * sizeof(double); }
    int components() const override { return T::ColsAtCompileTime; }
    bool integer() const override { return false; }
    const char* typeName() const override { return T::ColsAtCompileTime == 1 ? "f64" : "f64x3 by component"; }
    [[noreturn]] static void notParcel() { throw std::logic_error("field store: an object field does not move with parcels"); }
    void appendDefault(std::size_t) override { notParcel(); }
    void reserve(std::size_t) override {}
    void compact(const std::vector<char>&) override { notParcel(); }
    void permute(const std::vector<std::size_t>&) override { notParcel(); }
    void save(std::ostream& out) const override {
        checkpoint::write<std::uint64_t>(out, static_cast<std::uint64_t>(value().rows()));
        out.write(reinterpret_cast<const char*>(value().data()), static_cast<std::streamsize>(value().size() * sizeof(double)));
    }
    void load(std::istream& in, std::size_t, const std::string& name) override {
        const auto rows = checkpoint::read<std::uint64_t>(in);
        if (extent != 0 && static_cast<long>(rows) != extent)
            throw std::runtime_error(fmt::format("field '{}' holds {} entries in the checkpoint, this scene has {}", name, rows, extent));
        value().resize(static_cast<long>(rows), T::ColsAtCompileTime);
        if (!in.read(reinterpret_cast<char*>(value().data()), static_cast<std::streamsize>(value().size() * sizeof(double))))
            throw std::runtime_error("checkpoint section ends early");
    }
    std::span<const double> real(std::vector<double>& buffer) const override {
        if constexpr (T::ColsAtCompileTime == 1) {
            return {value().data(), static_cast<std::size_t>(value().size())};
        } else {
            // Output interleaves the components (x0 y0 z0 x1 ...).
            buffer.resize(static_cast<std::size_t>(value().size()));
            for (long r = 0; r < value().rows(); ++r)
                for (int d = 0; d < T::ColsAtCompileTime; ++d) buffer[T::ColsAtCompileTime * r + d] = value()(r, d);
            return buffer;
        }
    }
    std::span<const std::int64_t> integers(std::vector<std::int64_t>& buffer) const override {
        buffer.clear();
        return buffer;
    }
};

} // namespace detail

namespace {
bool checkingFromEnvironment() {
    const char* value = std::getenv("CGDEM_CHECK_FIELDS");
    return value && std::string(value) != "0" && std::string(value) != "";
}
} // namespace

FieldStore::FieldStore() : checking_(checkingFromEnvironment()) {}
FieldStore::~FieldStore() = default;

template <class T>
std::unique_ptr<detail::ColumnBase> FieldStore::makeColumn(std::size_t size, T initial, void** values) {
    auto column = std::make_unique<detail::Column<T>>(size, initial);
    *values = column->storage;
    return column;
}

template <class T>
std::unique_ptr<detail::ColumnBase> FieldStore::adoptColumn(std::vector<T>& external, T initial) {
    return std::make_unique<detail::Column<T>>(external, initial);
}

#define CGDEM_FIELD_TYPE(T)                                                                          \
    template std::unique_ptr<detail::ColumnBase> FieldStore::makeColumn<T>(std::size_t, T, void**); \
    template std::unique_ptr<detail::ColumnBase> FieldStore::adoptColumn<T>(std::vector<T>&, T);
CGDEM_FIELD_TYPE(double)
CGDEM_FIELD_TYPE(Eigen::Vector3d)
CGDEM_FIELD_TYPE(std::int32_t)
CGDEM_FIELD_TYPE(std::int64_t)
CGDEM_FIELD_TYPE(std::uint16_t)
CGDEM_FIELD_TYPE(std::uint32_t)
CGDEM_FIELD_TYPE(std::uint8_t)
#undef CGDEM_FIELD_TYPE

template <class T>
std::unique_ptr<detail::ColumnBase> FieldStore::adoptObject(T& external) {
    return std::make_unique<detail::ObjectColumn<T>>(&external);
}
template std::unique_ptr<detail::ColumnBase> FieldStore::adoptObject<CellScalars>(CellScalars&);
template std::unique_ptr<detail::ColumnBase> FieldStore::adoptObject<CellVectors>(CellVectors&);

void FieldStore::rebind(int id, void* storage) {
    Entry& e = fields_.at(id);
    if (!e.column) throw std::logic_error(fmt::format("field store: '{}' is derived, it has no storage", e.spec.name));
    e.column->rebind(storage);
    e.values = storage;
}

void* FieldStore::lookup(const std::string& name, const std::type_info& type, const char* kind, int* id) {
    const auto found = find(name);
    if (!found)
        throw std::logic_error(fmt::format("field store: no field '{}' (is the effect that declares it in the scene?)", name));
    const Entry& e = fields_[*found];
    if (!e.column || !e.type || *e.type != type)
        throw std::logic_error(fmt::format("field store: the field '{}' is {}, not {}", name, typeName(*found), kind));
    *id = *found;
    return e.values;
}

int FieldStore::add(Entry entry) {
    if (find(entry.spec.name)) throw std::logic_error(fmt::format("field store: the field '{}' is declared twice", entry.spec.name));
    if (entry.spec.owner.empty()) throw std::logic_error(fmt::format("field store: the field '{}' has no owner", entry.spec.name));
    fields_.push_back(std::move(entry));
    return static_cast<int>(fields_.size()) - 1;
}

void FieldStore::declareDerived(FieldSpec spec, int components, std::function<std::span<const double>()> fill) {
    Entry entry;
    entry.spec = std::move(spec);
    entry.derivedComponents = components;
    entry.fill = std::move(fill);
    add(std::move(entry));
}

std::optional<int> FieldStore::find(const std::string& name) const {
    for (std::size_t k = 0; k < fields_.size(); ++k)
        if (fields_[k].spec.name == name) return static_cast<int>(k);
    return std::nullopt;
}

std::size_t FieldStore::bytes(int id) const {
    const Entry& e = fields_.at(id);
    return e.column ? e.column->capacityBytes() : 0;
}

std::size_t FieldStore::totalBytes() const {
    std::size_t sum = 0;
    for (int id = 0; id < size(); ++id) sum += bytes(id);
    return sum;
}

std::string FieldStore::typeName(int id) const {
    const Entry& e = fields_.at(id);
    if (!e.column) return e.derivedComponents == 1 ? "derived f64" : fmt::format("derived f64x{}", e.derivedComponents);
    return e.column->typeName();
}

int FieldStore::components(int id) const {
    const Entry& e = fields_.at(id);
    return e.column ? e.column->components() : e.derivedComponents;
}

std::size_t FieldStore::entries(int id) const {
    const Entry& e = fields_.at(id);
    return e.column ? e.column->size() : 0;
}

void FieldStore::requireAlignedParcels() const {
    for (const Entry& e : fields_)
        if (e.column && e.spec.location == Location::Parcel && e.column->size() != parcelCount_)
            throw std::logic_error(fmt::format("field store: the parcel column '{}' holds {} entries for {} parcels (grown "
                                               "or shrunk outside the parcel table)", e.spec.name, e.column->size(), parcelCount_));
}

std::size_t FieldStore::appendParcels(std::size_t count) {
    requireAlignedParcels();
    const std::size_t first = parcelCount_;
    for (Entry& e : fields_)
        if (e.column && e.spec.location == Location::Parcel) e.column->appendDefault(count);
    parcelCount_ += count;
    return first;
}

void FieldStore::reserveParcels(std::size_t count) {
    for (Entry& e : fields_)
        if (e.column && e.spec.location == Location::Parcel) e.column->reserve(count);
}

void FieldStore::compactParcels(const std::vector<char>& keep) {
    if (keep.size() != parcelCount_)
        throw std::logic_error(fmt::format("field store: a removal mask of {} entries for {} parcels", keep.size(), parcelCount_));
    requireAlignedParcels();
    for (const auto& hook : removalHooks_) hook(keep);
    std::size_t kept = 0;
    for (const char k : keep) kept += k ? 1 : 0;
    for (Entry& e : fields_)
        if (e.column && e.spec.location == Location::Parcel) e.column->compact(keep);
    parcelCount_ = kept;
    ++parcelOrderVersion_;
}

void FieldStore::permuteParcels(const std::vector<std::size_t>& order) {
    if (order.size() != parcelCount_)
        throw std::logic_error(fmt::format("field store: an order of {} entries for {} parcels", order.size(), parcelCount_));
    requireAlignedParcels();
    for (Entry& e : fields_)
        if (e.column && e.spec.location == Location::Parcel) e.column->permute(order);
    ++parcelOrderVersion_;
}

std::size_t FieldStore::bytesPerParcel() const {
    std::size_t bytes = 0;
    for (const Entry& e : fields_)
        if (e.column && e.spec.location == Location::Parcel) bytes += e.column->elementBytes();
    return bytes;
}

std::vector<FieldStore::OutputView> FieldStore::outputViews(Location location) const {
    std::vector<OutputView> views;
    for (const Entry& e : fields_) {
        if (e.spec.location != location || e.spec.outputName.empty()) continue;
        OutputView view;
        view.name = e.spec.outputName;
        if (!e.column) {
            view.components = e.derivedComponents;
            view.real = e.fill;
        } else {
            view.components = e.column->components();
            const detail::ColumnBase* column = e.column.get();
            if (column->integer()) {
                auto buffer = std::make_shared<std::vector<std::int64_t>>();
                view.integer = [column, buffer] { return column->integers(*buffer); };
            } else {
                auto buffer = std::make_shared<std::vector<double>>();
                view.real = [column, buffer] { return column->real(*buffer); };
            }
        }
        views.push_back(std::move(view));
    }
    return views;
}

namespace {
constexpr std::uint32_t kFieldSectionLayout = 1;
}

void FieldStore::saveCheckpoint(std::ostream& out) const {
    checkpoint::write(out, kFieldSectionLayout);
    checkpoint::write<std::uint64_t>(out, parcelCount_);
    std::uint64_t count = 0;
    for (const Entry& e : fields_) count += (e.column && e.spec.checkpointed) ? 1 : 0;
    checkpoint::write(out, count);
    for (const Entry& e : fields_) {
        if (!e.column || !e.spec.checkpointed) continue;
        checkpoint::writeString(out, e.spec.name);
        checkpoint::writeString(out, e.column->typeName());
        e.column->save(out);
    }
}

void FieldStore::loadCheckpoint(std::istream& in) {
    const auto layout = checkpoint::read<std::uint32_t>(in);
    if (layout != kFieldSectionLayout)
        throw std::runtime_error(fmt::format("field section layout {}, this cgdem reads layout {}", layout, kFieldSectionLayout));
    const auto parcels = static_cast<std::size_t>(checkpoint::read<std::uint64_t>(in));
    std::vector<const Entry*> expected;
    for (const Entry& e : fields_) if (e.column && e.spec.checkpointed) expected.push_back(&e);
    const auto count = checkpoint::read<std::uint64_t>(in);
    std::vector<std::string> saved;
    for (std::uint64_t k = 0; k < count; ++k) {
        const std::string name = checkpoint::readString(in);
        const std::string type = checkpoint::readString(in);
        saved.push_back(name);
        const auto id = find(name);
        if (!id || !fields_[*id].column || !fields_[*id].spec.checkpointed)
            throw std::runtime_error(fmt::format("the checkpoint holds the field '{}', which this scene does not carry "
                                                 "(another physics set-up: a restart needs the config that wrote it)", name));
        Entry& e = fields_[*id];
        if (type != e.column->typeName())
            throw std::runtime_error(fmt::format("field '{}' is {} in the checkpoint, {} here", name, type, e.column->typeName()));
        // Parcel fields have the saved parcel count, contact-pair and global ones the saved length (the owner
        // checks it against its own state), mesh fields the mesh's.
        const bool sized = e.spec.location == Location::ContactPair || e.spec.location == Location::Global;
        const std::size_t entries = e.spec.location == Location::Parcel ? parcels : sized ? detail::kAnyCount : e.column->size();
        e.column->load(in, entries, name);
    }
    for (const Entry* e : expected)
        if (std::find(saved.begin(), saved.end(), e->spec.name) == saved.end())
            throw std::runtime_error(fmt::format("this scene carries the field '{}', which the checkpoint does not hold "
                                                 "(another physics set-up: a restart needs the config that wrote it)", e->spec.name));
    // Parcel fields not carried across steps follow the restored count with their initial values.
    for (Entry& e : fields_)
        if (e.column && e.spec.location == Location::Parcel && !e.spec.checkpointed) {
            std::vector<char> none(e.column->size(), 0);
            e.column->compact(none);
            e.column->appendDefault(parcels);
        }
    parcelCount_ = parcels;
    ++parcelOrderVersion_;
}

void FieldStore::requireAccess(int id, std::uint8_t mode) const {
    const TaskAccess* access = running_;
    if (!access) return;
    const std::uint8_t declared = id >= 0 && static_cast<std::size_t>(id) < access->modes.size() ? access->modes[id] : 0;
    if (declared & mode) return;
    const bool write = mode == TaskAccess::Write;
    throw FieldAccessError(fmt::format("task '{}' {} the field '{}' (owned by '{}') without declaring {} of it", access->task,
                                       write ? "writes" : "reads", fields_.at(id).spec.name, fields_.at(id).spec.owner,
                                       write ? "a write" : "a read"));
}

std::string FieldStore::describe() const {
    std::ostringstream out;
    std::size_t total = 0;
    out << fmt::format("fields ({}):\n", fields_.size());
    for (int id = 0; id < size(); ++id) {
        const Entry& e = fields_[id];
        std::string flags;
        auto flag = [&](const std::string& f) { flags += (flags.empty() ? "" : ", ") + f; };
        if (e.spec.checkpointed) flag("checkpointed");
        if (!e.spec.outputName.empty()) flag("output \"" + e.spec.outputName + "\"");
        if (e.spec.location == Location::Parcel && e.column) flag("moves with parcels");
        if (e.spec.location == Location::Cell && e.spec.stencil != Stencil::OwnCell) flag(std::string("read over ") + stencilName(e.spec.stencil));
        if (e.spec.writesNeighbours) flag("writes neighbours' cells");
        if (!e.column) flag("computed for output");
        out << fmt::format("  {:<34} {:<23} {:<13} {:<18} {:>9} entries {:>12} B", e.spec.name, e.spec.owner,
                           locationName(e.spec.location), typeName(id), entries(id), bytes(id));
        if (!e.spec.unit.empty()) out << "  [" << e.spec.unit << "]";
        if (!flags.empty()) out << "  " << flags;
        out << "\n";
        total += bytes(id);
    }
    out << fmt::format("  total {} B in stored fields\n", total);
    return out.str();
}

} // namespace cgdem::graph
