#include "mesh/GmshReader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <new>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include <fmt/format.h>
#include <gmsh.h>

#include "mesh/ChildProcess.hpp"
#include "mesh/InputError.hpp"
#include "mesh/MshPrecheck.hpp"
#include "mesh/RawMeshBytes.hpp"

namespace cgdem::mesh {
namespace {

// gmsh element type numbers (gmsh reference manual, "MSH file format", elm-type).
constexpr int gmshTriangle = 2;
constexpr int gmshQuadrangle = 3;
constexpr int gmshTetrahedron = 4;
constexpr int gmshHexahedron = 5;
constexpr int gmshPrism = 6;
constexpr int gmshPyramid = 7;

const std::string sizeParameter = "Parameters/size";
const std::string hexahedraParameter = "Parameters/hexahedra";

// One gmsh session per read: no configuration files (results must not depend on the user's gmshrc),
// nothing on the terminal, errors thrown (General.AbortOnError = 2, the API default, set explicitly).
class GmshSession {
public:
    GmshSession() {
        gmsh::initialize(0, nullptr, false);
        gmsh::option::setNumber("General.Terminal", 0);
        gmsh::option::setNumber("General.AbortOnError", 2);
        gmsh::logger::start();
        gmsh::onelab::clear();
    }
    ~GmshSession() {
        try {
            gmsh::logger::stop();
            gmsh::finalize();
        } catch (...) {
        }
    }
    GmshSession(const GmshSession&) = delete;
    GmshSession& operator=(const GmshSession&) = delete;
};

class Reader {
public:
    Reader(const std::filesystem::path& file, const GmshOptions& options)
        : file_(file), name_(file.string()), options_(options) {}

    RawMesh read() {
        std::string extension = file_.extension().string();
        std::transform(extension.begin(), extension.end(), extension.begin(),
                       [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
        if (options_.elements != "auto" && options_.elements != "tet" && options_.elements != "hex")
            fail(fmt::format("unknown mesh elements \"{}\"; valid: auto, tet, hex", options_.elements));
        if (!(options_.size >= 0.0) || !std::isfinite(options_.size))
            fail(fmt::format("mesh size {} is not a non-negative length in metres", options_.size));
        std::error_code error;
        if (std::filesystem::is_directory(file_, error)) fail("is a folder; expected a .msh or .geo mesh file");
        if (!std::filesystem::is_regular_file(file_, error)) fail("no such mesh file");

        if (extension == ".msh") {
            precheckMsh(file_);
        } else if (extension != ".geo") {
            fail(fmt::format("unsupported mesh file extension \"{}\"; expected .msh or .geo", extension));
        }

        const bool isMsh = extension == ".msh";
        const std::uint64_t budget = defaultChildMemoryBudget();
        const ChildOutcome outcome = runInChildProcess(
            [&] {
                try {
                    return encodeRawMesh(readInThisProcess(isMsh));
                } catch (const std::bad_alloc&) {
                    fail(fmt::format("gmsh ran out of memory {} the file (it may use {:.1f} GiB, half of this "
                                     "machine's memory, or less under ulimit -v): a corrupt count, or a mesh too "
                                     "large for this machine",
                                     isMsh ? "reading" : "meshing", static_cast<double>(budget) / (1 << 30)));
                }
            },
            budget);
        switch (outcome.kind) {
        case ChildOutcome::Kind::Value: return decodeRawMesh(outcome.payload);
        case ChildOutcome::Kind::InputError: throw InputError(outcome.payload);
        case ChildOutcome::Kind::Failure: throw std::runtime_error(fmt::format("{}: {}", name_, outcome.payload));
        case ChildOutcome::Kind::Died: break;
        }
        if (outcome.death.rfind("signal 9 ", 0) == 0)
            fail(fmt::format("gmsh was killed ({}, most likely by the system's out-of-memory killer) while {} the "
                             "file: a corrupt count, or a mesh too large for this machine",
                             outcome.death, isMsh ? "reading" : "meshing"));
        if (isMsh)
            fail(fmt::format("gmsh stopped with {} while reading the file: it is corrupt in a way cgdem's pre-check "
                             "does not detect; re-export it from gmsh (File > Export, version 4.1)", outcome.death));
        fail(fmt::format("gmsh stopped with {} while meshing the geometry; run `gmsh -3 {}` to see where it fails",
                         outcome.death, name_));
    }

private:
    // gmsh itself, in the child process of read().
    RawMesh readInThisProcess(bool isMsh) {
        const GmshSession session;
        if (options_.threads > 0) setOption("General.NumThreads", options_.threads);
        if (isMsh) {
            call("read the mesh", [&] { gmsh::open(name_); });
        } else {
            meshGeometry();
        }
        RawMesh mesh = extract();
        if (options_.elements == "tet") {
            for (Index cell = 0; cell < mesh.nCells(); ++cell)
                if (mesh.cellTypes[cell] != CellType::Tetra)
                    fail(fmt::format("elements = \"tet\" was asked for, but element {} is a {} (the .geo extrudes "
                                     "in layers or recombines, and does not declare {})",
                                     mesh.cellTags[cell], cellTypeName(mesh.cellTypes[cell]), hexahedraParameter));
        }
        if (options_.elements == "hex" &&
            std::find(mesh.cellTypes.begin(), mesh.cellTypes.end(), CellType::Hexa) == mesh.cellTypes.end())
            fail(fmt::format("elements = \"hex\" was asked for, but gmsh made no hexahedra (its 3-D recombination "
                             "left {} cells without one); declare {} in the .geo and mesh it structured or "
                             "extruded in layers",
                             mesh.nCells(), hexahedraParameter));
        return mesh;
    }

    [[noreturn]] void fail(const std::string& what) const { throw InputError(fmt::format("{}: {}", name_, what)); }

    // gmsh 4.8 reports errors by throwing (a std::string from its message layer, or a std::exception) and
    // records the last one; both paths become an InputError naming the file.
    template <class Call>
    void call(const char* step, Call&& gmshCall) {
        std::string message;
        try {
            gmshCall();
        } catch (const std::string& thrown) {
            message = thrown;
        } catch (const std::bad_alloc&) {
            throw;   // read() names the memory budget
        } catch (const std::exception& thrown) {
            message = thrown.what();
        } catch (...) {
            message = "unknown gmsh failure";
        }
        std::string last;
        gmsh::logger::getLastError(last);
        if (message.empty()) message = last;
        if (!message.empty()) fail(fmt::format("gmsh could not {}: {}", step, message));
    }

    void setOption(const std::string& option, double value) {
        call("set an option", [&] { gmsh::option::setNumber(option, value); });
    }

    bool declares(const std::string& parameter) {
        std::vector<std::string> names;
        gmsh::onelab::getNames(names);
        return std::find(names.begin(), names.end(), parameter) != names.end();
    }

    void meshGeometry() {
        // Parse once to learn which parameters the .geo declares, then set ours and parse again: a
        // DefineNumber takes the ONELAB value when one has been set (as with gmsh -setnumber).
        call("parse the geometry", [&] { gmsh::open(name_); });
        const bool declaresSize = declares(sizeParameter);
        const bool declaresHexahedra = declares(hexahedraParameter);
        bool reparse = false;
        if (options_.size > 0.0 && declaresSize) {
            gmsh::onelab::setNumber(sizeParameter, {options_.size});
            reparse = true;
        }
        if (options_.elements != "auto" && declaresHexahedra) {
            gmsh::onelab::setNumber(hexahedraParameter, {options_.elements == "hex" ? 1.0 : 0.0});
            reparse = true;
        }
        if (reparse) {
            call("parse the geometry", [&] {
                gmsh::clear();
                gmsh::open(name_);
            });
        }
        if (options_.size > 0.0 && !declaresSize) setOption("Mesh.MeshSizeMax", options_.size);
        if (options_.elements == "hex" && !declaresHexahedra) {
            setOption("Mesh.RecombineAll", 1);
            setOption("Mesh.Recombine3DAll", 1);
        } else if (options_.elements == "tet" && !declaresHexahedra) {
            setOption("Mesh.RecombineAll", 0);
            setOption("Mesh.Recombine3DAll", 0);
            call("remove the meshing constraints", [] { gmsh::model::mesh::removeConstraints(); });
        }
        // gmsh 4.8's 3-D recombination prints straight to stdout past General.Terminal: the child process
        // has its stdout on /dev/null, which keeps `cgdem mesh --json` clean.
        call("mesh the geometry", [] { gmsh::model::mesh::generate(3); });
    }

    static std::string elementName(int type) {
        std::string name;
        int dim = 0, order = 0, numNodes = 0, numPrimaryNodes = 0;
        std::vector<double> localCoords;
        try {
            gmsh::model::mesh::getElementProperties(type, name, dim, order, numNodes, localCoords, numPrimaryNodes);
        } catch (...) {
            return "unknown element";
        }
        return fmt::format("{}, {} nodes", name, numNodes);
    }

    RawMesh extract() {
        RawMesh mesh;
        mesh.source = name_;

        std::vector<std::size_t> nodeTags;
        std::vector<double> coordinates;
        std::vector<double> parametric;
        call("list the nodes",
             [&] { gmsh::model::mesh::getNodes(nodeTags, coordinates, parametric, -1, -1, false, false); });
        std::unordered_map<std::size_t, Index> nodeIndex;
        nodeIndex.reserve(nodeTags.size());
        for (std::size_t node = 0; node < nodeTags.size(); ++node) {
            const double* xyz = &coordinates[3 * node];
            if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
                fail(fmt::format("node {} has a non-finite coordinate ({}, {}, {})", nodeTags[node], xyz[0], xyz[1],
                                 xyz[2]));
            nodeIndex.emplace(nodeTags[node], static_cast<Index>(node));
        }

        std::vector<int> types;
        std::vector<std::vector<std::size_t>> elementTags;
        std::vector<std::vector<std::size_t>> elementNodes;
        call("list the volume elements", [&] { gmsh::model::mesh::getElements(types, elementTags, elementNodes, 3); });
        std::size_t volumeElements = 0;
        for (const auto& tags : elementTags) volumeElements += tags.size();
        if (volumeElements == 0) fail("2-D mesh: no volume elements (tetrahedra, hexahedra, prisms or pyramids)");

        // Cells in gmsh node indices first; points are compacted once all cells are known.
        std::vector<Index> compact(nodeTags.size(), -1);
        for (std::size_t block = 0; block < types.size(); ++block) {
            CellType cellType{};
            switch (types[block]) {
            case gmshTetrahedron: cellType = CellType::Tetra; break;
            case gmshHexahedron: cellType = CellType::Hexa; break;
            case gmshPrism: cellType = CellType::Prism; break;
            case gmshPyramid: cellType = CellType::Pyramid; break;
            default:
                fail(fmt::format("element {} is a {} (gmsh type {}); supported volume elements are linear "
                                 "tetrahedra (4), hexahedra (5), prisms (6) and pyramids (7)",
                                 elementTags[block].empty() ? 0 : elementTags[block].front(),
                                 elementName(types[block]), types[block]));
            }
            const std::size_t perCell = static_cast<std::size_t>(nodesPerCell(cellType));
            Index points[8];
            for (std::size_t cell = 0; cell < elementTags[block].size(); ++cell) {
                for (std::size_t corner = 0; corner < perCell; ++corner) {
                    const std::size_t tag = elementNodes[block][cell * perCell + corner];
                    const auto found = nodeIndex.find(tag);
                    if (found == nodeIndex.end())
                        fail(fmt::format("element {} references node {}, which is not defined",
                                         elementTags[block][cell], tag));
                    points[corner] = found->second;
                    compact[static_cast<std::size_t>(found->second)] = 0;
                }
                mesh.addCell(cellType, points, static_cast<std::int64_t>(elementTags[block][cell]));
            }
        }
        if (volumeElements > static_cast<std::size_t>(std::numeric_limits<Index>::max()))
            fail(fmt::format("{} volume elements exceed the solver's index range", volumeElements));

        Index next = 0;
        for (std::size_t node = 0; node < nodeTags.size(); ++node) {
            if (compact[node] < 0) continue;
            compact[node] = next++;
            const double* xyz = &coordinates[3 * node];
            mesh.points.emplace_back(xyz[0], xyz[1], xyz[2]);
            mesh.pointTags.push_back(static_cast<std::int64_t>(nodeTags[node]));
        }
        for (Index& point : mesh.cellPoints) point = compact[static_cast<std::size_t>(point)];

        readSurfaceGroups(mesh, nodeIndex, compact);
        return mesh;
    }

    void readSurfaceGroups(RawMesh& mesh, const std::unordered_map<std::size_t, Index>& nodeIndex,
                           const std::vector<Index>& compact) {
        gmsh::vectorpair groups;
        call("list the physical surface groups", [&] { gmsh::model::getPhysicalGroups(groups, 2); });
        for (const auto& [dim, tag] : groups) {
            SurfaceGroup group;
            group.tag = tag;
            call("read a physical group name", [&, dim = dim, tag = tag] { gmsh::model::getPhysicalName(dim, tag, group.name); });
            if (group.name.empty()) group.name = fmt::format("group{}", tag);
            std::vector<int> entities;
            call("list a physical group's surfaces",
                 [&, dim = dim, tag = tag] { gmsh::model::getEntitiesForPhysicalGroup(dim, tag, entities); });
            for (const int entity : entities) {
                std::vector<int> types;
                std::vector<std::vector<std::size_t>> elementTags;
                std::vector<std::vector<std::size_t>> elementNodes;
                call("list surface elements",
                     [&] { gmsh::model::mesh::getElements(types, elementTags, elementNodes, 2, entity); });
                for (std::size_t block = 0; block < types.size(); ++block) {
                    if (types[block] != gmshTriangle && types[block] != gmshQuadrangle)
                        fail(fmt::format("surface element {} of group \"{}\" is a {} (gmsh type {}); supported "
                                         "surface elements are linear triangles (2) and quadrangles (3)",
                                         elementTags[block].empty() ? 0 : elementTags[block].front(), group.name,
                                         elementName(types[block]), types[block]));
                    const std::size_t perFace = types[block] == gmshTriangle ? 3 : 4;
                    for (std::size_t face = 0; face < elementTags[block].size(); ++face) {
                        for (std::size_t corner = 0; corner < perFace; ++corner) {
                            const std::size_t node = elementNodes[block][face * perFace + corner];
                            const auto found = nodeIndex.find(node);
                            if (found == nodeIndex.end())
                                fail(fmt::format("surface element {} of group \"{}\" references node {}, which is "
                                                 "not defined",
                                                 elementTags[block][face], group.name, node));
                            const Index point = compact[static_cast<std::size_t>(found->second)];
                            if (point < 0)
                                fail(fmt::format("surface element {} of group \"{}\" uses node {}, which no volume "
                                                 "element uses",
                                                 elementTags[block][face], group.name, node));
                            group.facePoints.push_back(point);
                        }
                        group.facePointOffsets.push_back(static_cast<Index>(group.facePoints.size()));
                        group.elementTags.push_back(static_cast<std::int64_t>(elementTags[block][face]));
                    }
                }
            }
            mesh.surfaceGroups.push_back(std::move(group));
        }
    }

    std::filesystem::path file_;
    std::string name_;
    GmshOptions options_;
};

} // namespace

RawMesh readGmsh(const std::filesystem::path& file, const GmshOptions& options) {
    return Reader(file, options).read();
}

} // namespace cgdem::mesh
