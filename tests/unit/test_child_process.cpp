// The child process that isolates gmsh (ChildProcess.hpp) and the RawMesh bytes it hands back: every
// way a child can end comes back to the parent as an outcome, the parent survives a crash, the memory
// budget stops a runaway allocation, and a mesh survives the trip bit for bit.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "mesh/ChildProcess.hpp"
#include "mesh/InputError.hpp"
#include "mesh/RawMeshBytes.hpp"

using namespace cgdem;
using namespace cgdem::mesh;

namespace {

constexpr std::uint64_t budget = std::uint64_t{256} << 20;

// The sanitizers' allocators report an allocation their mmap cannot serve as an error of their own and
// end the process, where the plain allocator throws std::bad_alloc.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool sanitizerAllocator = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool sanitizerAllocator = true;
#else
constexpr bool sanitizerAllocator = false;
#endif
#else
constexpr bool sanitizerAllocator = false;
#endif

RawMesh twoTetrahedra() {
    RawMesh mesh;
    mesh.source = "two.msh";
    mesh.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1.25}};
    mesh.pointTags = {11, 12, 13, 14, 15};
    const Index first[4] = {0, 1, 2, 3}, second[4] = {1, 2, 3, 4};
    mesh.addCell(CellType::Tetra, first, 101);
    mesh.addCell(CellType::Tetra, second, 102);
    SurfaceGroup walls;
    walls.name = "walls";
    walls.tag = 7;
    walls.facePoints = {0, 2, 1, 1, 2, 4};
    walls.facePointOffsets = {0, 3, 6};
    walls.elementTags = {201, 202};
    mesh.surfaceGroups.push_back(walls);
    return mesh;
}

} // namespace

TEST(ChildProcess, ReturnsTheTaskBytesIncludingZeros) {
    const std::string bytes("value\0with\0zeros", 16);
    const ChildOutcome outcome = runInChildProcess([&] { return bytes; }, budget);
    ASSERT_EQ(outcome.kind, ChildOutcome::Kind::Value) << outcome.death;
    EXPECT_EQ(outcome.payload, bytes);
}

TEST(ChildProcess, BringsBackInputErrorsAndOtherExceptionsApart) {
    const ChildOutcome input = runInChildProcess([]() -> std::string { throw InputError("mesh.msh: bad count"); }, budget);
    EXPECT_EQ(input.kind, ChildOutcome::Kind::InputError);
    EXPECT_EQ(input.payload, "mesh.msh: bad count");
    const ChildOutcome other = runInChildProcess([]() -> std::string { throw std::logic_error("broken"); }, budget);
    EXPECT_EQ(other.kind, ChildOutcome::Kind::Failure);
    EXPECT_EQ(other.payload, "broken");
}

TEST(ChildProcess, ACrashingChildLeavesTheParentRunningAndSaysHowItEnded) {
    const ChildOutcome aborted = runInChildProcess([]() -> std::string { std::abort(); }, budget);
    EXPECT_EQ(aborted.kind, ChildOutcome::Kind::Died);
    EXPECT_EQ(aborted.death.rfind("signal 6 ", 0), 0u) << aborted.death;
    const ChildOutcome exited = runInChildProcess([]() -> std::string { std::_Exit(5); }, budget);
    EXPECT_EQ(exited.kind, ChildOutcome::Kind::Died);
    EXPECT_EQ(exited.death, "exit code 5");
}

TEST(ChildProcess, TheMemoryBudgetStopsARunawayAllocation) {
    // Four times the budget, touched: without the limit the child would simply get it.
    const ChildOutcome outcome = runInChildProcess(
        [] {
            std::vector<char> huge(4 * budget, 1);
            return std::string(1, huge.back());
        },
        budget);
    if (sanitizerAllocator) {
        EXPECT_EQ(outcome.kind, ChildOutcome::Kind::Died) << outcome.payload;
    } else {
        EXPECT_EQ(outcome.kind, ChildOutcome::Kind::Failure) << outcome.death;
        EXPECT_NE(outcome.payload.find("bad_alloc"), std::string::npos) << outcome.payload;
    }
    // Within the budget the same kind of allocation goes through.
    const ChildOutcome small = runInChildProcess(
        [] {
            std::vector<char> part(budget / 4, 1);
            return std::string(1, part.back());
        },
        budget);
    EXPECT_EQ(small.kind, ChildOutcome::Kind::Value) << small.death << small.payload;
}

TEST(RawMeshBytes, AMeshSurvivesTheTripExactly) {
    const RawMesh mesh = twoTetrahedra();
    const RawMesh back = decodeRawMesh(encodeRawMesh(mesh));
    EXPECT_EQ(back.source, mesh.source);
    ASSERT_EQ(back.points.size(), mesh.points.size());
    for (std::size_t k = 0; k < mesh.points.size(); ++k) EXPECT_EQ(back.points[k], mesh.points[k]);
    EXPECT_EQ(back.pointTags, mesh.pointTags);
    EXPECT_EQ(back.cellTypes, mesh.cellTypes);
    EXPECT_EQ(back.cellPointOffsets, mesh.cellPointOffsets);
    EXPECT_EQ(back.cellPoints, mesh.cellPoints);
    EXPECT_EQ(back.cellTags, mesh.cellTags);
    ASSERT_EQ(back.surfaceGroups.size(), 1u);
    EXPECT_EQ(back.surfaceGroups[0].name, "walls");
    EXPECT_EQ(back.surfaceGroups[0].tag, 7);
    EXPECT_EQ(back.surfaceGroups[0].facePointOffsets, mesh.surfaceGroups[0].facePointOffsets);
    EXPECT_EQ(back.surfaceGroups[0].facePoints, mesh.surfaceGroups[0].facePoints);
    EXPECT_EQ(back.surfaceGroups[0].elementTags, mesh.surfaceGroups[0].elementTags);
}

TEST(RawMeshBytes, CutOrPaddedBytesAreRefusedNotReadPastTheEnd) {
    const std::string bytes = encodeRawMesh(twoTetrahedra());
    for (std::size_t keep : {std::size_t{0}, std::size_t{7}, bytes.size() / 2, bytes.size() - 1})
        EXPECT_THROW(decodeRawMesh(std::string_view(bytes).substr(0, keep)), std::runtime_error) << keep;
    EXPECT_THROW(decodeRawMesh(bytes + "x"), std::runtime_error);
}
