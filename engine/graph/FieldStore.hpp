#pragma once
// The field store: the quantities of a run that live on mesh entities or parcels, each declared once by the
// effect that owns it, with where it lives and what it is for (FieldSpec); held by the store (declare) or
// kept as a member of its owner and adopted (Uintah's DataWarehouse, AMReX's particle containers with
// runtime components). Because every parcel column is in one table, insertion, removal and the spatial sort move all of them together: no effect keeps its own
// per-parcel vectors aligned by hand. Output, checkpoints and memory reporting iterate over the fields'
// flags instead of per-subsystem registration lists.
//
// A task reaches a field through a typed handle (Field<T>) resolved once when the effect is built; inner
// loops work on the plain vector or span it gives. The task graph names the fields a task reads and writes;
// in a checking run (FieldStore::checking, CGDEM_CHECK_FIELDS=1 in the environment) the graph runs its tasks
// one at a time and a handle refuses, naming the task and the field, a read or write the running task did
// not declare (FieldAccessError).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <typeinfo>
#include <vector>

#include <Eigen/Core>

namespace cgdem::graph {

enum class Location { Cell, Face, InternalFace, BoundaryFace, Parcel, ContactPair, Global };   // Face: every face, internal first
const char* locationName(Location location);

// How a task that reads a cell field reaches it: its own cell, the cells across its faces, or the cells
// sharing a vertex (what a distributed run must exchange as a halo).
enum class Stencil { OwnCell, FaceNeighbours, VertexNeighbours };
const char* stencilName(Stencil stencil);

struct FieldSpec {
    std::string name;            // "dem.velocity": the name tasks declare
    std::string owner;           // the effect that declares it ("dem", "coupling.drag", ...)
    Location location = Location::Global;
    std::string outputName;      // array name in the VTK files; empty = not written
    bool checkpointed = false;   // carried from step to step: saved and restored by checkpoints
    Stencil stencil = Stencil::OwnCell;
    bool writesNeighbours = false;   // a task writes into other cells than its own (a distributed run's reverse halo)
    std::string unit;            // SI unit of one component, for `cgdem graph --fields`
};

// The spec of a field in one line (the flags a declaration most often sets).
inline FieldSpec fieldSpec(std::string name, std::string owner, Location location, std::string unit,
                           std::string outputName = "", bool checkpointed = false) {
    FieldSpec spec;
    spec.name = std::move(name);
    spec.owner = std::move(owner);
    spec.location = location;
    spec.unit = std::move(unit);
    spec.outputName = std::move(outputName);
    spec.checkpointed = checkpointed;
    return spec;
}

class FieldAccessError : public std::logic_error {
public:
    using std::logic_error::logic_error;
};

namespace detail {
// One stored field: a std::vector of its element type behind a type-erased interface for the operations the
// store applies to every field (parcel moves, checkpoints, output views, sizes).
struct ColumnBase {
    virtual ~ColumnBase() = default;
    virtual std::size_t size() const = 0;
    virtual std::size_t capacityBytes() const = 0;
    virtual std::size_t elementBytes() const = 0;
    virtual int components() const = 0;
    virtual bool integer() const = 0;
    virtual const char* typeName() const = 0;
    virtual void appendDefault(std::size_t count) = 0;
    virtual void reserve(std::size_t count) = 0;
    virtual void compact(const std::vector<char>& keep) = 0;
    virtual void permute(const std::vector<std::size_t>& order) = 0;
    virtual void save(std::ostream& out) const = 0;
    virtual void load(std::istream& in, std::size_t expected, const std::string& name) = 0;
    // The values as doubles (components per element) or as 64-bit integers, for output.
    virtual std::span<const double> real(std::vector<double>& buffer) const = 0;
    virtual std::span<const std::int64_t> integers(std::vector<std::int64_t>& buffer) const = 0;
    virtual void rebind(void* storage) = 0;   // an adopted field's owner moved its storage
};

template <class T> struct ElementTraits;
template <> struct ElementTraits<double> { static constexpr int components = 1; static constexpr const char* name = "f64"; };
template <> struct ElementTraits<Eigen::Vector3d> { static constexpr int components = 3; static constexpr const char* name = "f64x3"; };
template <> struct ElementTraits<std::int32_t> { static constexpr int components = 1; static constexpr const char* name = "i32"; };
template <> struct ElementTraits<std::int64_t> { static constexpr int components = 1; static constexpr const char* name = "i64"; };
template <> struct ElementTraits<std::uint16_t> { static constexpr int components = 1; static constexpr const char* name = "u16"; };
template <> struct ElementTraits<std::uint32_t> { static constexpr int components = 1; static constexpr const char* name = "u32"; };
template <> struct ElementTraits<std::uint8_t> { static constexpr int components = 1; static constexpr const char* name = "u8"; };

template <class T>
struct Column;   // FieldStore.cpp instantiates the supported element types
template <class T>
struct ObjectColumn;   // an adopted object: Eigen::VectorXd and n x 3 column-major matrices (cell fields)
} // namespace detail

using CellScalars = Eigen::VectorXd;                        // one value per cell (or face)
using CellVectors = Eigen::Matrix<double, Eigen::Dynamic, 3>;   // n x 3, column-major: one array per component

class FieldStore;

// A typed handle on one field, resolved when the effect is built. values() is the storage itself (for the
// owner's inner loops and for parcel columns also size and growth through the store); read() and write()
// check, in a checking run, that the running task declared the access.
template <class T>
class Field {
public:
    Field() = default;
    bool valid() const { return values_ != nullptr; }
    int id() const { return id_; }
    std::vector<T>& values() const { return *values_; }
    std::span<const T> read() const;
    std::span<T> write() const;

private:
    friend class FieldStore;
    Field(FieldStore* store, int id, std::vector<T>* values) : store_(store), id_(id), values_(values) {}
    FieldStore* store_ = nullptr;
    int id_ = -1;
    std::vector<T>* values_ = nullptr;
};

// A handle on a field held as one object (a cell field as an Eigen vector or n x 3 matrix).
template <class T>
class Value {
public:
    Value() = default;
    bool valid() const { return value_ != nullptr; }
    int id() const { return id_; }
    T& get() const { return *value_; }
    const T& read() const;
    T& write() const;

private:
    friend class FieldStore;
    Value(FieldStore* store, int id, T* value) : store_(store), id_(id), value_(value) {}
    FieldStore* store_ = nullptr;
    int id_ = -1;
    T* value_ = nullptr;
};

// What one task may touch, by field id (TaskGraph resolves a task's declared names against the store).
struct TaskAccess {
    enum Mode : std::uint8_t { None = 0, Read = 1, ReadPrevious = 2, Write = 4 };
    std::string task;
    std::vector<std::uint8_t> modes;   // by field id; ids beyond the end: not declared
};

class FieldStore {
public:
    FieldStore();
    ~FieldStore();
    FieldStore(const FieldStore&) = delete;
    FieldStore& operator=(const FieldStore&) = delete;

    // Declares a stored field. A parcel field starts with one `initial` per parcel already present and grows
    // with the table; other locations start with `size` entries (cells, faces, pairs, ...). Throws
    // std::logic_error on a second field of the same name.
    template <class T>
    Field<T> declare(FieldSpec spec, std::size_t size = 0, T initial = T{});
    // Declares a field whose storage its owner keeps as a member (the owner's inner loops then see no
    // indirection): the store moves, saves and reports it like its own. A parcel column is brought to one
    // `initial` per parcel. The owner must outlive the store's use of it, and call rebind when it moves it.
    template <class T>
    Field<T> adopt(FieldSpec spec, std::vector<T>& column, T initial = T{});
    template <class T>
    Value<T> adoptValue(FieldSpec spec, T& object);
    void rebind(int id, void* storage);
    // The handles of a field another effect declared, by name: std::logic_error naming the field when it is
    // absent or of another type. Resolve once, when the tasks are made or at their first run (an effect
    // built before the owner: FieldRef).
    template <class T>
    Field<T> field(const std::string& name);
    template <class T>
    Value<T> value(const std::string& name);
    // A field computed from others when it is written (output only, never stored between steps): `fill`
    // gives its values as doubles, `components` per element.
    void declareDerived(FieldSpec spec, int components, std::function<std::span<const double>()> fill);

    int size() const { return static_cast<int>(fields_.size()); }
    std::optional<int> find(const std::string& name) const;
    const FieldSpec& spec(int id) const { return fields_.at(id).spec; }
    bool derived(int id) const { return fields_.at(id).column == nullptr; }
    std::size_t bytes(int id) const;             // heap bytes (capacity) of a stored field, 0 for derived ones
    std::size_t totalBytes() const;
    std::string typeName(int id) const;          // "f64x3", ... ("derived f64xN" for derived fields)
    int components(int id) const;
    std::size_t entries(int id) const;

    // --- the parcel table: every Parcel field has one entry per parcel
    std::size_t parcelCount() const { return parcelCount_; }
    // Appends `count` parcels with every column's initial value; returns the index of the first.
    std::size_t appendParcels(std::size_t count = 1);
    void reserveParcels(std::size_t count);
    // Keeps the parcels with keep[i] set, in their order. Removal hooks run first, on the full table.
    void compactParcels(const std::vector<char>& keep);
    // New index k holds old parcel order[k].
    void permuteParcels(const std::vector<std::size_t>& order);
    // Called with the mask before parcels are removed (an effect handing on what a leaving parcel carried).
    // Hooks and derived fields refer to their owners: a store must not outlive the subsystems that declared
    // fields in it (a run's store is destroyed after them, SimulationState).
    void onParcelRemoval(std::function<void(const std::vector<char>& keep)> hook) { removalHooks_.push_back(std::move(hook)); }
    // Increases whenever parcels are removed or reordered: state indexed by parcel compares it to know
    // that its indices are stale.
    std::uint64_t parcelOrderVersion() const { return parcelOrderVersion_; }
    // Bytes one more parcel costs in the stored parcel columns.
    std::size_t bytesPerParcel() const;

    // --- output: the fields with an output name at one location, in declaration order
    struct OutputView {
        std::string name;
        int components = 1;
        std::function<std::span<const double>()> real;           // set for real fields
        std::function<std::span<const std::int64_t>()> integer;  // set for integer fields
    };
    std::vector<OutputView> outputViews(Location location) const;

    // --- checkpoints: every checkpointed field, by name, type and length. Loading refuses a set of fields,
    // a type or a length that differs from this scene's (std::runtime_error naming the field).
    void saveCheckpoint(std::ostream& out) const;
    void loadCheckpoint(std::istream& in);

    // --- access checking
    // A checking store: graphs built on it run sequentially and tell it the running task. Defaults to
    // CGDEM_CHECK_FIELDS=1 in the environment.
    bool checking() const { return checking_; }
    void setChecking(bool on) { checking_ = on; }
    void setRunning(const TaskAccess* access) { running_ = access; }
    const TaskAccess* running() const { return running_; }
    void requireAccess(int id, std::uint8_t mode) const;   // throws FieldAccessError when the running task lacks it

    std::string describe() const;   // one line per field: name, owner, location, type, entries, bytes, flags

private:
    struct Entry {
        FieldSpec spec;
        const std::type_info* type = nullptr;         // std::vector<T> for columns, T for objects
        std::unique_ptr<detail::ColumnBase> column;   // null for derived fields
        void* values = nullptr;                        // the std::vector<T> inside column
        int derivedComponents = 0;
        std::function<std::span<const double>()> fill;
    };
    int add(Entry entry);
    void requireAlignedParcels() const;   // std::logic_error naming a parcel column of another length
    void* valuesOf(int id) { return fields_[id].values; }
    template <class T>
    std::unique_ptr<detail::ColumnBase> makeColumn(std::size_t size, T initial, void** values);
    template <class T>
    std::unique_ptr<detail::ColumnBase> adoptColumn(std::vector<T>& external, T initial);
    template <class T>
    std::unique_ptr<detail::ColumnBase> adoptObject(T& external);
    void* lookup(const std::string& name, const std::type_info& type, const char* kind, int* id);

    std::vector<Entry> fields_;
    std::size_t parcelCount_ = 0;
    std::uint64_t parcelOrderVersion_ = 0;
    std::vector<std::function<void(const std::vector<char>&)>> removalHooks_;
    const TaskAccess* running_ = nullptr;
    bool checking_;
};

template <class T>
std::span<const T> Field<T>::read() const {
    if (store_->running()) store_->requireAccess(id_, TaskAccess::Read | TaskAccess::ReadPrevious | TaskAccess::Write);
    return {values_->data(), values_->size()};
}

template <class T>
std::span<T> Field<T>::write() const {
    if (store_->running()) store_->requireAccess(id_, TaskAccess::Write);
    return {values_->data(), values_->size()};
}

template <class T>
const T& Value<T>::read() const {
    if (store_->running()) store_->requireAccess(id_, TaskAccess::Read | TaskAccess::ReadPrevious | TaskAccess::Write);
    return *value_;
}

template <class T>
T& Value<T>::write() const {
    if (store_->running()) store_->requireAccess(id_, TaskAccess::Write);
    return *value_;
}

template <class T>
Field<T> FieldStore::declare(FieldSpec spec, std::size_t size, T initial) {
    static_assert(detail::ElementTraits<T>::components > 0, "unsupported field element type");
    if (spec.location == Location::Parcel) size = parcelCount_;
    Entry entry;
    entry.spec = std::move(spec);
    entry.type = &typeid(std::vector<T>);
    entry.column = makeColumn<T>(size, initial, &entry.values);
    auto* values = static_cast<std::vector<T>*>(entry.values);
    const int id = add(std::move(entry));
    return Field<T>(this, id, values);
}

template <class T>
Field<T> FieldStore::adopt(FieldSpec spec, std::vector<T>& column, T initial) {
    static_assert(detail::ElementTraits<T>::components > 0, "unsupported field element type");
    if (spec.location == Location::Parcel) column.resize(parcelCount_, initial);
    Entry entry;
    entry.spec = std::move(spec);
    entry.type = &typeid(std::vector<T>);
    entry.column = adoptColumn<T>(column, initial);
    entry.values = &column;
    const int id = add(std::move(entry));
    return Field<T>(this, id, &column);
}

template <class T>
Value<T> FieldStore::adoptValue(FieldSpec spec, T& object) {
    if (spec.location == Location::Parcel) throw std::logic_error("field store: a parcel field is a column, not an object: " + spec.name);
    Entry entry;
    entry.spec = std::move(spec);
    entry.type = &typeid(T);
    entry.column = adoptObject<T>(object);
    entry.values = &object;
    const int id = add(std::move(entry));
    return Value<T>(this, id, &object);
}

template <class T>
Field<T> FieldStore::field(const std::string& name) {
    int id = -1;
    auto* values = static_cast<std::vector<T>*>(lookup(name, typeid(std::vector<T>), detail::ElementTraits<T>::name, &id));
    return Field<T>(this, id, values);
}

template <class T>
Value<T> FieldStore::value(const std::string& name) {
    int id = -1;
    auto* value = static_cast<T*>(lookup(name, typeid(T), "object", &id));
    return Value<T>(this, id, value);
}

// A field of another effect resolved at first use: for an effect built before the field's owner (effects
// are built in name order; the coupling's are built before the gas's).
template <class T>
class ValueRef {
public:
    ValueRef(FieldStore& store, std::string name) : store_(&store), name_(std::move(name)) {}
    const Value<T>& operator*() const {
        if (!value_.valid()) value_ = store_->value<T>(name_);
        return value_;
    }
    const Value<T>* operator->() const { return &**this; }

private:
    FieldStore* store_;
    std::string name_;
    mutable Value<T> value_;
};

template <class T>
class FieldRef {
public:
    FieldRef(FieldStore& store, std::string name) : store_(&store), name_(std::move(name)) {}
    const Field<T>& operator*() const {
        if (!field_.valid()) field_ = store_->field<T>(name_);
        return field_;
    }
    const Field<T>* operator->() const { return &**this; }

private:
    FieldStore* store_;
    std::string name_;
    mutable Field<T> field_;
};

} // namespace cgdem::graph
