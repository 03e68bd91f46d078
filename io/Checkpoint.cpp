#include "io/Checkpoint.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "engine/graph/CheckpointStream.hpp"
#include "io/AtomicFile.hpp"
#include "io/Config.hpp"
#include "io/Crc32.hpp"
#include "mesh/InputError.hpp"

namespace cgdem::io {

namespace {

constexpr char kMagic[8] = {'C', 'G', 'D', 'E', 'M', 'C', 'K', 'P'};

// FNV-1a 64 (Fowler, Noll, Vo): a fast hash of the mesh arrays; a fingerprint, not a security measure.
class Fnv1a {
public:
    template <class T>
    void add(const std::vector<T>& values) {
        const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
        for (std::size_t i = 0; i < values.size() * sizeof(T); ++i) hash_ = (hash_ ^ bytes[i]) * 0x100000001b3ull;
    }
    std::uint64_t value() const { return hash_; }

private:
    std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

struct Section {
    std::string name;
    std::string payload;
};

template <class T>
void append(std::string& out, const T& value) {
    out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

std::string meshPayload(const MeshFingerprint& m) {
    std::string out;
    append(out, m.cells);
    append(out, m.faces);
    append(out, m.hash);
    return out;
}

// Reads the sections of a checkpoint image, refusing anything malformed.
class Reader {
public:
    Reader(std::string image, std::string file) : image_(std::move(image)), file_(std::move(file)) {}

    std::vector<Section> sections() {
        if (image_.size() < sizeof(kMagic) || std::memcmp(image_.data(), kMagic, sizeof(kMagic)) != 0)
            fail("not a cgdem checkpoint (no CGDEMCKP magic at the start)");
        position_ = sizeof(kMagic);
        const auto version = take<std::uint32_t>("the format version");
        if (version != kCheckpointVersion)
            fail(fmt::format("checkpoint format version {}, this cgdem reads version {}", version, kCheckpointVersion));
        if (image_.size() < position_ + 4 + sizeof(std::uint32_t))
            fail(fmt::format("truncated: {} bytes, too short for a checkpoint", image_.size()));
        std::uint32_t stored = 0;
        std::memcpy(&stored, image_.data() + image_.size() - 4, 4);
        if (Crc32::of(std::string_view(image_).substr(0, image_.size() - 4)) != stored)
            fail(fmt::format("truncated or corrupted: the file checksum does not match ({} bytes)", image_.size()));
        const std::size_t end = image_.size() - 4;
        const auto count = take<std::uint32_t>("the section count");
        std::vector<Section> out;
        for (std::uint32_t s = 0; s < count; ++s) {
            Section section;
            const auto nameLength = take<std::uint32_t>("a section name length");
            section.name = takeBytes(nameLength, "a section name");
            const auto length = take<std::uint64_t>(fmt::format("the length of section '{}'", section.name));
            section.payload = takeBytes(length, fmt::format("section '{}'", section.name));
            const auto crc = take<std::uint32_t>(fmt::format("the checksum of section '{}'", section.name));
            if (Crc32::of(section.payload) != crc) fail(fmt::format("section '{}' is corrupted (checksum mismatch)", section.name));
            out.push_back(std::move(section));
        }
        if (position_ != end) fail(fmt::format("{} unexpected bytes after the last section", end - position_));
        return out;
    }

    [[noreturn]] void fail(const std::string& what) const { throw InputError(fmt::format("{}: {}", file_, what)); }

private:
    template <class T>
    T take(const std::string& what) {
        T value{};
        std::memcpy(&value, takeBytes(sizeof(T), what).data(), sizeof(T));
        return value;
    }
    std::string takeBytes(std::uint64_t length, const std::string& what) {
        if (length > image_.size() - position_)
            fail(fmt::format("truncated: {} needs {} bytes, {} remain", what, length, image_.size() - position_));
        std::string bytes = image_.substr(position_, static_cast<std::size_t>(length));
        position_ += static_cast<std::size_t>(length);
        return bytes;
    }

    std::string image_;
    std::string file_;
    std::size_t position_ = 0;
};

// The whole file, after a look at its first bytes: a folder, a file of another kind or of another format
// version is refused before anything is allocated for its size (a wrong path can name a huge file).
std::string readImage(const std::filesystem::path& path) {
    const std::string file = path.string();
    auto fail = [&](const std::string& what) -> void { throw InputError(fmt::format("{}: {}", file, what)); };
    std::error_code error;
    if (std::filesystem::is_directory(path, error))
        fail("is a folder; expected a checkpoint file (checkpoint_a.bin / checkpoint_b.bin of an earlier run)");
    std::ifstream in(path, std::ios::binary);
    if (!in) fail("cannot open (expected a checkpoint_a.bin / checkpoint_b.bin of an earlier run)");
    const std::uintmax_t size = std::filesystem::file_size(path, error);
    if (error) fail(fmt::format("cannot read the file size: {}", error.message()));
    std::string head(std::min<std::uintmax_t>(size, sizeof(kMagic) + 4), '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    if (head.size() >= sizeof(kMagic) + 4 && std::memcmp(head.data(), kMagic, sizeof(kMagic)) == 0) {
        std::uint32_t version = 0;
        std::memcpy(&version, head.data() + sizeof(kMagic), 4);
        if (version != kCheckpointVersion)
            fail(fmt::format("checkpoint format version {}, this cgdem reads version {}", version, kCheckpointVersion));
    } else if (head.size() < sizeof(kMagic) || std::memcmp(head.data(), kMagic, sizeof(kMagic)) != 0) {
        fail("not a cgdem checkpoint (no CGDEMCKP magic at the start)");
    }
    std::string image;
    try {
        image.resize(static_cast<std::size_t>(size));
    } catch (const std::exception&) {
        fail(fmt::format("{} bytes: too large to load into memory", size));
    }
    in.seekg(0);
    in.read(image.data(), static_cast<std::streamsize>(image.size()));
    if (static_cast<std::uintmax_t>(in.gcount()) != size) fail(fmt::format("read error after {} of {} bytes", in.gcount(), size));
    return image;
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
}

// The keys whose values differ between two fingerprints, "key: A in the checkpoint, B here".
std::string describeDifference(const std::string& saved, const std::string& current) {
    auto split = [](const std::string& text) {
        std::map<std::string, std::string> values;
        for (const std::string& line : lines(text)) {
            const auto eq = line.find(" = ");
            if (eq != std::string::npos) values[line.substr(0, eq)] = line.substr(eq + 3);
        }
        return values;
    };
    const auto a = split(saved), b = split(current);
    std::set<std::string> keys;
    for (const auto& [k, v] : a) keys.insert(k);
    for (const auto& [k, v] : b) keys.insert(k);
    std::vector<std::string> differences;
    for (const std::string& key : keys) {
        const auto x = a.find(key), y = b.find(key);
        const std::string was = x == a.end() ? "absent" : x->second, now = y == b.end() ? "absent" : y->second;
        if (was != now) differences.push_back(fmt::format("{} = {} in the checkpoint, {} in this case", key, was, now));
    }
    if (differences.empty()) return "the order of sections differs";
    const std::size_t shown = std::min<std::size_t>(differences.size(), 4);
    return fmt::format("{}{}", fmt::join(differences.begin(), differences.begin() + static_cast<long>(shown), "; "),
                       differences.size() > shown ? fmt::format("; and {} more", differences.size() - shown) : "");
}

} // namespace

std::string physicsFingerprint(const CaseParams& params) {
    // Reset what a restart may change, then keep the resolved config's key lines outside [case] and [output].
    CaseParams physics = params;
    physics.name = "case";
    physics.output = OutputParams{};
    physics.time.end = 1.0;
    std::string out, section;
    std::map<std::string, int> arrayCounts;
    for (std::string line : lines(resolvedToml(physics))) {
        if (line.empty() || line[0] == '#') continue;
        if (line[0] == '[') {
            const bool array = line.rfind("[[", 0) == 0;
            section = line.substr(array ? 2 : 1, line.size() - (array ? 4 : 2));
            if (array) section += fmt::format("[{}]", arrayCounts[section]++);
            continue;
        }
        if (section == "case" || section.rfind("output", 0) == 0 || section.empty()) continue;
        // Drop the unit comment the resolved config aligns after the value.
        if (const auto unit = line.find(" # ["); unit != std::string::npos) line = line.substr(0, unit);
        while (!line.empty() && line.back() == ' ') line.pop_back();
        if (section == "time" && line.rfind("end = ", 0) == 0) continue;
        out += section + "." + line + "\n";
    }
    return out;
}

MeshFingerprint meshFingerprint(const mesh::Mesh& mesh) {
    Fnv1a hash;
    hash.add(mesh.points);
    hash.add(mesh.cellPoints);
    hash.add(mesh.owner);
    hash.add(mesh.neighbour);
    return {static_cast<std::uint64_t>(mesh.nCells()), static_cast<std::uint64_t>(mesh.nFaces()), hash.value()};
}

std::filesystem::path checkpointPath(const std::filesystem::path& outDir, int slot) {
    return outDir / (slot % 2 == 0 ? "checkpoint_a.bin" : "checkpoint_b.bin");
}

void writeCheckpoint(const std::filesystem::path& path, const graph::SimulationState& state, const std::string& physicsConfig) {
    std::vector<Section> sections;
    sections.push_back({"mesh", meshPayload(state.mesh ? meshFingerprint(*state.mesh) : MeshFingerprint{})});
    sections.push_back({"config", physicsConfig});
    std::string timeLoop;
    append(timeLoop, static_cast<std::int64_t>(state.step));
    append(timeLoop, state.time);
    sections.push_back({"time_loop", timeLoop});
    for (const auto& hook : state.checkpointSections) {
        std::ostringstream payload(std::ios::binary);
        hook.save(payload);
        if (!payload) throw OutputError(fmt::format("{}: section '{}' could not be serialised", path.string(), hook.name));
        sections.push_back({hook.name, std::move(payload).str()});
    }
    std::string image(kMagic, sizeof(kMagic));
    append(image, kCheckpointVersion);
    append(image, static_cast<std::uint32_t>(sections.size()));
    for (const Section& section : sections) {
        append(image, static_cast<std::uint32_t>(section.name.size()));
        image += section.name;
        append(image, static_cast<std::uint64_t>(section.payload.size()));
        image += section.payload;
        append(image, Crc32::of(section.payload));
    }
    append(image, Crc32::of(image));
    writeFileAtomically(path, image);
}

CheckpointInfo readCheckpoint(const std::filesystem::path& path, graph::SimulationState& state, const std::string& physicsConfig) {
    const std::string file = path.string();
    Reader reader(readImage(path), file);
    const std::vector<Section> sections = reader.sections();

    // Layout: the three own sections, then exactly the registered ones in registration order.
    std::vector<std::string> expected{"mesh", "config", "time_loop"};
    for (const auto& hook : state.checkpointSections) expected.push_back(hook.name);
    std::vector<std::string> found;
    for (const Section& s : sections) found.push_back(s.name);
    if (found != expected)
        reader.fail(fmt::format("holds sections [{}], this case's scene needs [{}] (written by another scene or build)",
                                fmt::join(found, ", "), fmt::join(expected, ", ")));

    const MeshFingerprint here = state.mesh ? meshFingerprint(*state.mesh) : MeshFingerprint{};
    if (sections[0].payload != meshPayload(here)) {
        MeshFingerprint saved;
        if (sections[0].payload.size() == 24) {
            std::memcpy(&saved.cells, sections[0].payload.data(), 8);
            std::memcpy(&saved.faces, sections[0].payload.data() + 8, 8);
            std::memcpy(&saved.hash, sections[0].payload.data() + 16, 8);
        }
        if (saved.cells != here.cells || saved.faces != here.faces)
            reader.fail(fmt::format("checkpoint of another mesh: {} cells and {} faces in the checkpoint, {} and {} in this case",
                                    saved.cells, saved.faces, here.cells, here.faces));
        reader.fail(fmt::format("checkpoint of another mesh: same {} cells and {} faces but different points or "
                                "connectivity (hash {:016x} in the checkpoint, {:016x} here)",
                                here.cells, here.faces, saved.hash, here.hash));
    }
    if (sections[1].payload != physicsConfig)
        reader.fail("checkpoint of an incompatible config: " + describeDifference(sections[1].payload, physicsConfig));
    if (sections[2].payload.size() != 16) reader.fail("section 'time_loop' has the wrong size");

    CheckpointInfo info;
    std::int64_t step = 0;
    std::memcpy(&step, sections[2].payload.data(), 8);
    std::memcpy(&info.time, sections[2].payload.data() + 8, 8);
    info.step = static_cast<long>(step);
    for (std::size_t k = 0; k < state.checkpointSections.size(); ++k) {
        const auto& hook = state.checkpointSections[k];
        std::istringstream payload(sections[3 + k].payload, std::ios::binary);
        try {
            hook.load(payload);
        } catch (const InputError&) {
            throw;
        } catch (const std::exception& error) {
            reader.fail(fmt::format("section '{}' could not be restored: {}", hook.name, error.what()));
        }
        if (payload.fail()) reader.fail(fmt::format("section '{}' is shorter than its reader expects", hook.name));
        if (payload.peek() != std::char_traits<char>::eof())
            reader.fail(fmt::format("section '{}' holds bytes its reader did not consume", hook.name));
    }
    state.step = info.step;
    state.time = info.time;
    return info;
}

} // namespace cgdem::io
