#pragma once
// A cheap pre-scan of a gmsh .msh file before gmsh reads it. gmsh trusts the counts in the section
// headers: a truncated or corrupt file can make it allocate for 10^15 nodes or fail late with a message
// that does not name the file. The scan reads the file once in fixed-size chunks (no allocation that
// grows with the declared counts) and refuses, with an InputError naming the file and the section:
//   - an empty file, or one that does not start with $MeshFormat;
//   - a version other than 2.2 or 4.1, a file type other than 0 (ASCII) / 1 (binary), a data size other
//     than 8;
//   - a section opened but never closed ($Nodes without $EndNodes: the file is truncated);
//   - no $Nodes or no $Elements section;
//   - counts in the $Nodes, $Elements, $Entities or $PhysicalNames headers that cannot fit in the bytes
//     the section occupies (each node or element needs a minimum number of bytes in either encoding),
//     or that exceed the 31-bit index range of the solver, or a header line with more than its counts;
//   - what gmsh would read differently from this scan: a '$' line inside a text section (gmsh takes the
//     next matching marker wherever it is), a marker that only starts with a section name ("$Nodes2");
//   - entity blocks and elements that do not add up, elements naming undefined nodes or of a type whose
//     size is unknown (binary blocks cannot be stepped over then), duplicate node tags;
//   - sections a cgdem mesh never needs (partitions, periodic links, data).
// gmsh then reads the file in a child process (GmshReader.hpp), so what this scan misses ends there.
#include <cstdint>
#include <filesystem>
#include <string>

namespace cgdem::mesh {

struct MshSummary {
    std::string version;          // "2.2" or "4.1"
    bool binary = false;
    std::uint64_t nodes = 0;      // as declared in the $Nodes header
    std::uint64_t elements = 0;   // as declared in the $Elements header (all dimensions)
};

MshSummary precheckMsh(const std::filesystem::path& file);

} // namespace cgdem::mesh
