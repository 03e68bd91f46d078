// Bad checkpoints through the real `cgdem run --restart`: a
// checkpoint of another format version, mesh, config or scene, a truncated or corrupted one, and one whose
// checksums are right but whose contents lie (an absurd array length), each exit 1 with one stderr line
// naming the checkpoint file and what differs; none crashes, hangs or allocates for a length it was told.
// A restart from the good checkpoint they are all made from succeeds.
#include <cstdint>
#include <cstring>

#include "CliRun.hpp"
#include "io/Checkpoint.hpp"
#include "io/Crc32.hpp"

using namespace cgdem::inputtest;

namespace {

// A pure-DEM case in the one-tetrahedron mesh: 40 parcels, checkpoints at 2 ms and at the end.
const std::string kCase = R"([mesh]
file = "mesh.msh"

[boundary.walls]
type = "wall"

[particles]
density = 2500
diameter = 0.02
count = 40
count_of = "parcels"
fill = "box [0.05,0.05,0.05] [0.3,0.3,0.3]"

[time]
end = 0.004

[output]
vtk_interval = 0.002
checkpoint_interval = 0.002
)";

// The same tetrahedron stretched to twice the height: same cell and face counts, other points.
const std::string kTallTet = replaced(kTetMsh, "4 0 0 1\n", "4 0 0 2\n");

// The framing of io/Checkpoint.hpp, to make files whose checksums are right but whose contents are not.
struct Section {
    std::string name, payload;
};
struct Image {
    std::uint32_t version = 0;
    std::vector<Section> sections;
};

template <class T>
T get(const std::string& bytes, std::size_t& at) {
    T value{};
    std::memcpy(&value, bytes.data() + at, sizeof(T));
    at += sizeof(T);
    return value;
}
template <class T>
void put(std::string& out, T value) {
    out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

Image parse(const std::string& bytes) {
    Image image;
    std::size_t at = 8;
    image.version = get<std::uint32_t>(bytes, at);
    const auto count = get<std::uint32_t>(bytes, at);
    for (std::uint32_t s = 0; s < count; ++s) {
        Section section;
        const auto nameLength = get<std::uint32_t>(bytes, at);
        section.name = bytes.substr(at, nameLength);
        at += nameLength;
        const auto length = get<std::uint64_t>(bytes, at);
        section.payload = bytes.substr(at, length);
        at += length + 4;
        image.sections.push_back(section);
    }
    return image;
}

std::string serialise(const Image& image) {
    std::string out = "CGDEMCKP";
    put(out, image.version);
    put(out, static_cast<std::uint32_t>(image.sections.size()));
    for (const Section& section : image.sections) {
        put(out, static_cast<std::uint32_t>(section.name.size()));
        out += section.name;
        put(out, static_cast<std::uint64_t>(section.payload.size()));
        out += section.payload;
        put(out, cgdem::io::Crc32::of(section.payload));
    }
    put(out, cgdem::io::Crc32::of(out));
    return out;
}

Section& sectionNamed(Image& image, const std::string& name) {
    for (Section& section : image.sections)
        if (section.name == name) return section;
    ADD_FAILURE() << "no section " << name;
    return image.sections.front();
}

class CheckpointInput : public ::testing::Test {
protected:
    // Per test, not per suite: ctest runs each test as its own process, in parallel, so each makes its
    // own case folder and good checkpoint (a run of under a second).
    void SetUp() override {
        dir_ = makeCase(std::string("checkpoint_") + ::testing::UnitTest::GetInstance()->current_test_info()->name(), kCase);
        write(dir_ / "tall.msh", kTallTet);
        const Outcome first = runCgdem("run " + shellQuote(dir_.string()) + " --quiet --out " + shellQuote((dir_ / "out").string()));
        ASSERT_EQ(first.exitCode, 0) << first.err;
        good_ = readWholeFile(dir_ / "out" / "checkpoint_b.bin");   // the end of the run (2 ms: a, 4 ms: b)
        ASSERT_GT(good_.size(), 100u);
    }

    // `cgdem run --restart` from `bytes` written as bad.bin, into a fresh output folder.
    Outcome restartFrom(const std::string& name, const std::string& bytes, const std::string& extra = "") {
        const fs::path folder = dir_ / ("bad_" + name);
        fs::remove_all(folder);
        write(folder / "bad.bin", bytes);
        return runCgdem("run " + shellQuote(dir_.string()) + " --quiet --end 0.006 --out " + shellQuote((folder / "out").string()) +
                        " --restart " + shellQuote((folder / "bad.bin").string()) + " " + extra);
    }
    void expectRefusedAs(const std::string& name, const std::string& bytes, const std::vector<std::string>& pieces,
                                const std::string& extra = "") {
        std::vector<std::string> expected = pieces;
        expected.insert(expected.begin(), "error: " + (dir_ / ("bad_" + name) / "bad.bin").string() + ": ");
        expectRefused(restartFrom(name, bytes, extra), expected, name);
    }

    fs::path dir_;
    std::string good_;
};

} // namespace

TEST_F(CheckpointInput, TheGoodCheckpointRestarts) {
    const Outcome outcome = restartFrom("good", good_);
    EXPECT_EQ(outcome.exitCode, 0) << outcome.err;
}

TEST_F(CheckpointInput, WrongFormatVersion) {
    std::string bytes = good_;
    const std::uint32_t version = 99;
    std::memcpy(bytes.data() + 8, &version, 4);
    expectRefusedAs("version", bytes, {"checkpoint format version 99, this cgdem reads version " + std::to_string(cgdem::io::kCheckpointVersion)});
}

TEST_F(CheckpointInput, OtherMesh) {
    expectRefusedAs("other_mesh", good_,
                    {"checkpoint of another mesh: same 1 cells and 4 faces but different points or connectivity"},
                    "--set mesh.file=tall.msh");
}

TEST_F(CheckpointInput, OtherConfig) {
    expectRefusedAs("other_config", good_,
                    {"checkpoint of an incompatible config: particles.density = 2500.0 in the checkpoint, 2400.0 in this case"},
                    "--set particles.density=2400");
}

TEST_F(CheckpointInput, OtherScene) {
    // A gas phase adds the gas sections: the file holds the sections of a pure-DEM run.
    expectRefusedAs("other_scene", good_, {"holds sections [mesh, config, time_loop, fields, dem", "this case's scene needs ["},
                    "--set gas.density=1.2");
}

TEST_F(CheckpointInput, Truncated) {
    expectRefusedAs("half", good_.substr(0, good_.size() / 2), {"truncated or corrupted: the file checksum does not match"});
    expectRefusedAs("last_byte", good_.substr(0, good_.size() - 1), {"checksum does not match"});
    expectRefusedAs("header_only", good_.substr(0, 12), {"truncated: 12 bytes, too short for a checkpoint"});
    expectRefusedAs("magic_only", good_.substr(0, 8), {"truncated: the format version needs 4 bytes, 0 remain"});
    expectRefusedAs("empty", "", {"not a cgdem checkpoint"});
}

TEST_F(CheckpointInput, Corrupted) {
    for (const std::size_t at : {std::size_t{13}, good_.size() / 3, good_.size() / 2, good_.size() - 2}) {
        std::string bytes = good_;
        bytes[at] = static_cast<char>(bytes[at] ^ 0x20);
        expectRefusedAs("flip_" + std::to_string(at), bytes, {"checksum does not match"});
    }
    // A payload byte flipped and the file checksum recomputed: the section's own checksum catches it.
    std::string bytes = good_;
    const std::size_t at = bytes.size() / 2;
    bytes[at] = static_cast<char>(bytes[at] ^ 0x01);
    const std::uint32_t crc = cgdem::io::Crc32::of(std::string_view(bytes).substr(0, bytes.size() - 4));
    std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
    expectRefusedAs("section_crc", bytes, {"is corrupted (checksum mismatch)"});
    expectRefusedAs("text", "this is not a checkpoint\n", {"not a cgdem checkpoint (no CGDEMCKP magic at the start)"});
}

TEST_F(CheckpointInput, RightChecksumsWrongContents) {
    const Image good = parse(good_);
    ASSERT_TRUE(serialise(good) == good_) << "the test's idea of the framing is not the file's";

    Image lengths = good;
    // The DEM section starts with its layout number (u32), the rotation flag (u8) and the parcel count (u64),
    // then the parcel columns, each a u64 length and the values: a first column of 2^39 doubles (4 TiB)
    // must be refused from the bytes the section holds, never allocated.
    std::string& dem = sectionNamed(lengths, "dem").payload;
    const std::uint64_t absurd = std::uint64_t{1} << 39;
    ASSERT_GT(dem.size(), 20u);
    std::memcpy(dem.data() + 13, &absurd, 8);
    expectRefusedAs("absurd_length", serialise(lengths), {"section 'dem' could not be restored: checkpoint section holds an array of 549755813888 entries of 8 bytes, but only"});

    Image layout = good;
    std::string& demLayout = sectionNamed(layout, "dem").payload;
    const std::uint32_t otherLayout = 7;
    std::memcpy(demLayout.data(), &otherLayout, 4);
    expectRefusedAs("dem_layout", serialise(layout), {"section 'dem' could not be restored: DEM section layout 7"});

    Image shortDem = good;
    sectionNamed(shortDem, "dem").payload.resize(sectionNamed(shortDem, "dem").payload.size() / 2);
    expectRefusedAs("short_section", serialise(shortDem), {"section 'dem'"});

    Image longDem = good;
    sectionNamed(longDem, "dem").payload += "extra";
    expectRefusedAs("long_section", serialise(longDem), {"section 'dem' holds bytes its reader did not consume"});

    Image timeLoop = good;
    sectionNamed(timeLoop, "time_loop").payload.resize(3);
    expectRefusedAs("time_loop", serialise(timeLoop), {"section 'time_loop' has the wrong size"});

    Image dropped = good;
    dropped.sections.pop_back();
    expectRefusedAs("missing_section", serialise(dropped), {"holds sections [mesh, config, time_loop"});

    // A section count far beyond the file: refused as truncated, not looped over 4 billion times.
    std::string count = serialise(good);
    const std::uint32_t manySections = 0xFFFFFFFFu;
    std::memcpy(count.data() + 12, &manySections, 4);
    const std::uint32_t crc = cgdem::io::Crc32::of(std::string_view(count).substr(0, count.size() - 4));
    std::memcpy(count.data() + count.size() - 4, &crc, 4);
    expectRefusedAs("section_count", count, {"truncated:"});

    // A section length of 2^63: refused as truncated.
    std::string length = serialise(good);
    const std::uint64_t huge = std::uint64_t{1} << 63;
    std::memcpy(length.data() + 16 + 4 + 4, &huge, 8);   // after magic, version, count, name length, "mesh"
    const std::uint32_t crc2 = cgdem::io::Crc32::of(std::string_view(length).substr(0, length.size() - 4));
    std::memcpy(length.data() + length.size() - 4, &crc2, 4);
    expectRefusedAs("section_length", length, {"truncated: section 'mesh' needs 9223372036854775808 bytes"});
}

TEST_F(CheckpointInput, MissingFolderOrHugeFile) {
    const fs::path missing = dir_ / "no_such_checkpoint.bin";
    expectRefused(runCgdem("run " + shellQuote(dir_.string()) + " --quiet --out " + shellQuote((dir_ / "out_missing").string()) +
                           " --restart " + shellQuote(missing.string())),
                  {"error: " + missing.string() + ": cannot open"}, "missing checkpoint");
    expectRefused(runCgdem("run " + shellQuote(dir_.string()) + " --quiet --out " + shellQuote((dir_ / "out_folder").string()) +
                           " --restart " + shellQuote(dir_.string())),
                  {"error: " + dir_.string() + ": is a folder; expected a checkpoint file"}, "checkpoint is a folder");
    // A 3 GiB file (sparse: no disk used) is refused from its first bytes within a 1 GiB address space.
    const fs::path huge = dir_ / "huge.bin";
    { std::ofstream(huge, std::ios::binary) << "CGDEMCKP"; }
    fs::resize_file(huge, std::uintmax_t{3} << 30);
    const Outcome outcome = runCgdem("run " + shellQuote(dir_.string()) + " --quiet --out " +
                                         shellQuote((dir_ / "out_huge").string()) + " --restart " + shellQuote(huge.string()),
                                     {.seconds = 30, .virtualMemoryKiB = 1L << 20});
    expectRefused(outcome, {"error: " + huge.string() + ": checkpoint format version 0, this cgdem reads version " + std::to_string(cgdem::io::kCheckpointVersion)},
                  "3 GiB checkpoint");
    fs::remove(huge);
}
