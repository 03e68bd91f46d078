#pragma once
// Checkpoints: everything a restart needs to continue bitwise identically to an uninterrupted run.
//
// Format (version 1, native byte order, which is little-endian on every machine cgdem builds on):
//   "CGDEMCKP"                      8 bytes of magic
//   u32 format version
//   u32 number of sections
//   per section: u32 name length, name, u64 payload length, payload, u32 CRC-32 of the payload
//   u32 CRC-32 of every byte before it
// The first three sections are written by this file: "mesh" (cell and face counts and a 64-bit FNV-1a
// hash of the points, cell-point lists and face addressing), "config" (the physics-relevant resolved config
// as "section.key = value" lines) and "time_loop" (the completed step and the time). Then every
// SimulationState::checkpointSections entry, in registration order.
//
// Reading verifies, in this order: magic, version, the whole-file checksum (a truncated or corrupted file
// fails here), the section layout, the mesh, the config; only then are the subsystems' load hooks run,
// so a refused checkpoint never leaves a half-restored state. Every refusal is an InputError whose
// message starts with the file and says what differs.
#include <cstdint>
#include <filesystem>
#include <string>

#include "engine/graph/SimulationState.hpp"

namespace cgdem::io {

inline constexpr std::uint32_t kCheckpointVersion = 4;

// The physics-relevant config of a case: the resolved config without what may change between a run and
// its restart (the case name, [time] end, the [output] section), as sorted "section.key = value" lines.
std::string physicsFingerprint(const CaseParams& params);

struct MeshFingerprint {
    std::uint64_t cells = 0, faces = 0, hash = 0;
    friend bool operator==(const MeshFingerprint&, const MeshFingerprint&) = default;
};
MeshFingerprint meshFingerprint(const mesh::Mesh& mesh);

// Writes the state's checkpoint to `path` atomically. Throws OutputError.
void writeCheckpoint(const std::filesystem::path& path, const graph::SimulationState& state,
                     const std::string& physicsConfig);

struct CheckpointInfo {
    long step = 0;
    double time = 0.0;
};

// Restores `state` (built from the same config and mesh, not yet stepped) from `path`: step, time and every
// registered section. Throws InputError naming the file on anything that does not match.
CheckpointInfo readCheckpoint(const std::filesystem::path& path, graph::SimulationState& state,
                              const std::string& physicsConfig);

// Names the two alternating checkpoint files of an output folder: a crash while one is written leaves
// the other intact.
std::filesystem::path checkpointPath(const std::filesystem::path& outDir, int slot);

} // namespace cgdem::io
