#include "mesh/MshPrecheck.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <string_view>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "mesh/InputError.hpp"

namespace cgdem::mesh {
namespace {

// One $Name ... $EndName section: its data runs from dataBegin (after the $Name line) to dataEnd (the
// start of the $EndName line).
struct Section {
    std::string name;
    std::uint64_t dataBegin = 0;
    std::uint64_t dataEnd = 0;
    std::uint64_t dataLine = 0;   // 1-based line number of the first data line
    std::uint64_t span() const { return dataEnd - dataBegin; }
};

// Smallest encodings, which bound how many entities a section of a given byte size can hold (gmsh
// reference manual, "MSH file format"): an ASCII node is at least "t x y z\n" (8 bytes) in 2.2 and a tag
// line plus a coordinate line (2 + 6) in 4.1; binary nodes are an int or size_t tag and three doubles.
// An ASCII element is at least "t type ntags node\n" (2.2, 9 bytes) or "t node\n" (4.1, 4 bytes); a binary
// one at least two ints (2.2) or two size_t (4.1).
struct MinimumBytes {
    std::uint64_t node;
    std::uint64_t element;
};
MinimumBytes minimumBytes(bool version4, bool binary) {
    if (binary) return version4 ? MinimumBytes{32, 16} : MinimumBytes{28, 8};
    return version4 ? MinimumBytes{8, 4} : MinimumBytes{8, 8};
}
constexpr std::uint64_t minimumBytesPerEntity = 8;      // $Entities: "t x y z 0\n" or 36 binary bytes
constexpr std::uint64_t minimumBytesPerPhysicalName = 7; // '2 1 ""\n'
constexpr std::uint64_t indexLimit = std::numeric_limits<std::int32_t>::max();

class Prescan {
public:
    explicit Prescan(const std::filesystem::path& file) : file_(file), name_(file.string()) {}

    MshSummary run() {
        std::error_code error;
        if (!std::filesystem::is_regular_file(file_, error)) fail("no such mesh file");
        size_ = std::filesystem::file_size(file_, error);
        if (error) fail(fmt::format("cannot read the file size: {}", error.message()));
        if (size_ == 0) fail("empty file; expected a gmsh .msh mesh");
        in_.open(file_, std::ios::binary);
        if (!in_) fail("cannot open the file for reading");

        checkStartsWithMeshFormat();
        const std::vector<Section> sections = scanSections();
        const Section& format = require(sections, "MeshFormat");
        MshSummary summary = readFormat(format);
        // Sections gmsh parses (and sizes from their own counts) but a cgdem case never needs: refused before
        // their data is judged.
        for (const Section& section : sections)
            for (const char* unchecked : {"PartitionedEntities", "Periodic", "GhostElements", "Parametrizations",
                                          "NodeData", "ElementData", "ElementNodeData", "InterpolationScheme"})
                if (section.name == unchecked)
                    fail(fmt::format("${} section: cgdem reads unpartitioned meshes without periodic links or data "
                                     "(expected $MeshFormat, $PhysicalNames, $Entities, $Nodes, $Elements)", section.name));
        checkStrayMarkers(summary.binary);
        const bool version4 = summary.version == "4.1";
        const MinimumBytes minimum = minimumBytes(version4, summary.binary);

        const Section& nodes = require(sections, "Nodes");
        const std::vector<std::uint64_t> nodeHeader = readCounts(nodes, version4 ? 4 : 1, summary.binary && version4);
        summary.nodes = version4 ? nodeHeader[1] : nodeHeader[0];
        checkCount(nodes, "nodes", summary.nodes, minimum.node);
        if (version4) checkCount(nodes, "entity blocks", nodeHeader[0], minimum.node);

        const Section& elements = require(sections, "Elements");
        const std::vector<std::uint64_t> elementHeader =
            readCounts(elements, version4 ? 4 : 1, summary.binary && version4);
        summary.elements = version4 ? elementHeader[1] : elementHeader[0];
        checkCount(elements, "elements", summary.elements, minimum.element);
        if (version4) checkCount(elements, "entity blocks", elementHeader[0], minimum.element);
        for (const Section& section : sections) {
            if (section.name == "Entities" && version4) {
                const auto counts = readCounts(section, 4, summary.binary);
                std::uint64_t total = 0;
                for (std::uint64_t count : counts) {
                    checkCount(section, "entities", count, minimumBytesPerEntity);
                    total += count;
                }
                checkCount(section, "entities", total, minimumBytesPerEntity);
            } else if (section.name == "PhysicalNames") {
                checkCount(section, "physical names", readCounts(section, 1, false)[0], minimumBytesPerPhysicalName);
            }
        }
        if (!version4 && !summary.binary) checkAscii22(nodes, elements);
        if (!version4 && summary.binary) checkBinary22(nodes, elements);
        for (const Section& section : sections) {
            if (section.name == "Entities" && version4) checkEntities41(section, summary.binary);
        }
        if (version4) checkBlocks41(nodes, elements, summary.binary);   // after $Entities, as in the file
        return summary;
    }

private:
    [[noreturn]] void fail(const std::string& what) const { throw InputError(fmt::format("{}: {}", name_, what)); }

    void checkStartsWithMeshFormat() {
        std::array<char, 64> head{};
        in_.read(head.data(), head.size());
        const std::string_view text(head.data(), static_cast<std::size_t>(in_.gcount()));
        const std::size_t first = text.find_first_not_of(" \t\r\n");
        if (first == std::string_view::npos || text.substr(first).rfind("$MeshFormat", 0) != 0)
            fail("not a gmsh .msh file: it does not start with $MeshFormat");
        in_.clear();
    }

    // Finds the $Name / $EndName pairs in one pass over fixed-size chunks. A '$' starts a marker only at the
    // beginning of a line; inside an open section other markers are ignored, because binary data can
    // contain a newline followed by '$'.
    std::vector<Section> scanSections() {
        constexpr std::size_t chunkBytes = std::size_t{1} << 20;
        constexpr std::size_t longestMarker = 64;
        std::vector<char> buffer(chunkBytes);
        std::vector<Section> closed;
        std::optional<Section> open;
        std::string marker;
        bool inMarker = false;
        bool atLineStart = true;
        std::uint64_t markerStart = 0;

        std::uint64_t newlines = 0;   // before the character being looked at
        auto endMarker = [&](std::uint64_t dataBegin) {
            inMarker = false;
            while (!marker.empty() && (marker.back() == ' ' || marker.back() == '\t')) marker.pop_back();
            if (open && marker == "End" + open->name) {
                open->dataEnd = markerStart;
                closed.push_back(*open);
                open.reset();
            } else if (open) {
                strays_.push_back({marker, open->name, newlines + 1});
            } else if (!marker.empty() && marker.rfind("End", 0) != 0) {
                // gmsh recognises a section by the prefix of its marker ("$Nodes2" is $Nodes to it).
                for (const char* known : {"MeshFormat", "PhysicalNames", "Entities", "PartitionedEntities", "Nodes",
                                          "Elements", "Periodic", "GhostElements", "Parametrizations", "NodeData",
                                          "ElementData", "ElementNodeData", "InterpolationScheme"})
                    if (marker != known && marker.rfind(known, 0) == 0)
                        failAt(newlines + 1, fmt::format("section marker ${} is not ${}, but gmsh would read it as that",
                                                         marker.substr(0, 40), known));
                open = Section{marker, dataBegin, 0, newlines + 2};
            }
        };

        in_.seekg(0);
        std::uint64_t offset = 0;
        while (in_) {
            in_.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
            const std::streamsize got = in_.gcount();
            if (got <= 0) break;
            for (std::streamsize i = 0; i < got; ++i) {
                const char ch = buffer[static_cast<std::size_t>(i)];
                if (inMarker) {
                    if (ch == '\n') endMarker(offset + static_cast<std::uint64_t>(i) + 1);
                    else if (ch == '\r') {
                    } else if (marker.size() > longestMarker || static_cast<unsigned char>(ch) < 0x20 ||
                               static_cast<unsigned char>(ch) > 0x7e)
                        inMarker = false;   // not a section marker: binary data
                    else marker += ch;
                } else if (atLineStart && ch == '$') {
                    inMarker = true;
                    marker.clear();
                    markerStart = offset + static_cast<std::uint64_t>(i);
                }
                atLineStart = ch == '\n';
                if (atLineStart) ++newlines;
            }
            offset += static_cast<std::uint64_t>(got);
        }
        if (inMarker) endMarker(offset);
        if (open)
            fail(fmt::format("truncated file: the ${} section has no $End{} (the file ends inside it)", open->name,
                             open->name));
        in_.clear();
        return closed;
    }

    // gmsh does not pair a section with its $End marker: it takes the next line that starts with '$' and
    // matches a section name, wherever it is (a "$Elements" line inside $MeshFormat made it read elements
    // from there and allocate 13 GB: found by tests/fuzz/fuzz_msh). Such a line can only be data where the
    // data is binary: the nodes, elements and entities of a binary file.
    void checkStrayMarkers(bool binary) const {
        for (const StrayMarker& stray : strays_) {
            const bool binaryData = binary && (stray.section == "Nodes" || stray.section == "Elements" ||
                                               stray.section == "Entities" || stray.section == "PartitionedEntities");
            if (!binaryData)
                failAt(stray.line, fmt::format("line \"${}\" inside the ${} section, before its $End{}: a section "
                                               "marker where data is expected (a corrupt or cut file)",
                                               printable(stray.marker.substr(0, 40)), stray.section, stray.section));
        }
    }

    const Section& require(const std::vector<Section>& sections, const std::string& name) const {
        for (const Section& section : sections)
            if (section.name == name) return section;
        fail(fmt::format("no ${} section; expected a complete gmsh mesh (truncated or not a mesh file?)", name));
    }

    std::string readBytes(std::uint64_t begin, std::uint64_t count) {
        std::string bytes(static_cast<std::size_t>(count), '\0');
        in_.seekg(static_cast<std::streamoff>(begin));
        in_.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        bytes.resize(static_cast<std::size_t>(std::max<std::streamsize>(in_.gcount(), 0)));
        in_.clear();
        return bytes;
    }

    // The first line of a section, bounded so that a section without newlines cannot make it large.
    std::string firstLine(const Section& section) {
        constexpr std::uint64_t longestHeader = 512;
        std::string text = readBytes(section.dataBegin, std::min(section.span(), longestHeader));
        const std::size_t end = text.find('\n');
        if (end != std::string::npos) text.resize(end);
        return text;
    }

    MshSummary readFormat(const Section& format) {
        std::istringstream line(firstLine(format));
        std::string version;
        int fileType = -1;
        int dataSize = 0;
        if (!(line >> version >> fileType >> dataSize))
            fail("malformed $MeshFormat header; expected \"version file-type data-size\"");
        double number = 0.0;
        const auto [end, error] = std::from_chars(version.data(), version.data() + version.size(), number);
        MshSummary summary;
        if (error == std::errc{} && end == version.data() + version.size() && std::abs(number - 2.2) < 1e-9)
            summary.version = "2.2";
        else if (error == std::errc{} && end == version.data() + version.size() && std::abs(number - 4.1) < 1e-9)
            summary.version = "4.1";
        else fail(fmt::format("unsupported .msh version {}; expected 2.2 or 4.1", version));
        if (fileType != 0 && fileType != 1)
            fail(fmt::format("$MeshFormat file type {}; expected 0 (ASCII) or 1 (binary)", fileType));
        if (dataSize != 8) fail(fmt::format("$MeshFormat data size {}; expected 8 (double precision)", dataSize));
        summary.binary = fileType == 1;
        if (summary.binary) {
            // The header line is followed by the integer 1 written in binary, which tells the byte order.
            const std::string text = readBytes(format.dataBegin, std::min<std::uint64_t>(format.span(), 512));
            const std::size_t newline = text.find('\n');
            std::int32_t one = 0;
            if (newline == std::string::npos || text.size() < newline + 1 + sizeof(one))
                fail("binary $MeshFormat without its byte-order integer");
            std::memcpy(&one, text.data() + newline + 1, sizeof(one));
            if (one == 1) swapBytes_ = false;
            else if (static_cast<std::int32_t>(__builtin_bswap32(static_cast<std::uint32_t>(one))) == 1) swapBytes_ = true;
            else fail(fmt::format("binary $MeshFormat byte-order integer is {}; expected 1", one));
        }
        return summary;
    }

    // The counts at the start of a section: an ASCII line, or size_t values in 4.1 binary files.
    std::vector<std::uint64_t> readCounts(const Section& section, std::size_t count, bool binarySizeT) {
        std::vector<std::uint64_t> values(count, 0);
        if (binarySizeT) {
            const std::string bytes = readBytes(section.dataBegin, std::min<std::uint64_t>(section.span(), 8 * count));
            if (bytes.size() < 8 * count)
                fail(fmt::format("${} header is cut short: {} bytes; expected {} counts", section.name, bytes.size(),
                                 count));
            for (std::size_t i = 0; i < count; ++i) {
                std::memcpy(&values[i], bytes.data() + 8 * i, 8);
                if (swapBytes_) values[i] = __builtin_bswap64(values[i]);
            }
            return values;
        }
        const std::string line = firstLine(section);
        const char* cursor = line.data();
        const char* const end = line.data() + line.size();
        for (std::size_t i = 0; i < count; ++i) {
            while (cursor < end && (*cursor == ' ' || *cursor == '\t' || *cursor == '\r')) ++cursor;
            const auto [next, error] = std::from_chars(cursor, end, values[i]);
            if (error != std::errc{})
                fail(fmt::format("${} header \"{}\" is malformed; expected {} non-negative integer count{}",
                                 section.name, printable(line.substr(0, 80)), count, count > 1 ? "s" : ""));
            cursor = next;
        }
        // gmsh reads a header with fgets into a 256-byte buffer and then takes binary data from where that
        // stopped: anything after the counts would shift its reading from the offsets checked here.
        while (cursor < end && (*cursor == ' ' || *cursor == '\t' || *cursor == '\r')) ++cursor;
        if (cursor != end || line.size() > 200)
            fail(fmt::format("${} header \"{}\" has more than its {} count{} on the line", section.name,
                             printable(line.substr(0, 80)), count, count > 1 ? "s" : ""));
        return values;
    }

    void checkCount(const Section& section, const char* what, std::uint64_t count, std::uint64_t bytesEach) const {
        if (count > indexLimit)
            fail(fmt::format("${} declares {} {}, more than the {} the solver can index", section.name, count, what,
                             indexLimit));
        if (count > section.span() / bytesEach)
            fail(fmt::format("${} declares {} {}, but the section holds only {} bytes (at least {} per entry): the "
                             "file is truncated or corrupt",
                             section.name, count, what, section.span(), bytesEach));
    }


    // Lines of one section's data, read in bounded pieces; the line number follows along.
    class Lines {
    public:
        Lines(Prescan& scan, const Section& section) : scan_(scan), at_(section.dataBegin), end_(section.dataEnd),
                                                         line_(section.dataLine - 1) {}
        bool next(std::string& text) {
            text.clear();
            if (at_ >= end_) return false;
            constexpr std::uint64_t longest = 1 << 16;
            for (;;) {
                if (buffer_.empty()) buffer_ = scan_.readBytes(at_, std::min<std::uint64_t>(end_ - at_, 1 << 16));
                if (buffer_.empty()) {   // a read error: end the section here
                    at_ = end_;
                    break;
                }
                const std::size_t newline = buffer_.find('\n');
                const std::size_t take = newline == std::string::npos ? buffer_.size() : newline + 1;
                text.append(buffer_, 0, newline == std::string::npos ? take : newline);
                buffer_.erase(0, take);
                at_ += take;
                if (text.size() > longest) scan_.fail(fmt::format("line {} is longer than {} bytes; not a gmsh mesh line", line_ + 1, longest));
                if (newline != std::string::npos || at_ >= end_) break;
            }
            ++line_;
            if (!text.empty() && text.back() == '\r') text.pop_back();
            return true;
        }
        std::uint64_t line() const { return line_; }

    private:
        Prescan& scan_;
        std::uint64_t at_, end_, line_;
        std::string buffer_;
    };

    static std::vector<std::string_view> fields(std::string_view text) {
        std::vector<std::string_view> out;
        std::size_t at = 0;
        while (at < text.size()) {
            while (at < text.size() && (text[at] == ' ' || text[at] == '\t')) ++at;
            std::size_t end = at;
            while (end < text.size() && text[end] != ' ' && text[end] != '\t') ++end;
            if (end > at) out.push_back(text.substr(at, end - at));
            at = end;
        }
        return out;
    }
    template <class T>
    static bool parse(std::string_view text, T& value) {
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        return error == std::errc{} && end == text.data() + text.size();
    }

    // Nodes per element for the gmsh element types (reference manual, "MSH file format version 2",
    // elm-type); 0 for a type this table does not know (gmsh then judges the line).
    static constexpr int elementNodeCounts[] = {0, 2, 3, 4, 4, 8, 6, 5, 3, 6, 9, 10, 27, 18, 14, 1, 8, 20, 15, 13};
    static int nodesOfType(int type) {
        return type >= 1 && type < static_cast<int>(std::size(elementNodeCounts)) ? elementNodeCounts[type] : 0;
    }

    // gmsh 2.2 ASCII reading stops at the first inconsistency with "Error loading" or "Wrong node index N",
    // which names neither the line nor the element. This pass checks what those messages hide, with the
    // file's line numbers: as many node and element lines as the headers declare, well-formed lines, and
    // elements that name defined nodes. Memory grows with the lines present, not with declared counts.
    void checkAscii22(const Section& nodes, const Section& elements) {
        std::string text;
        std::vector<std::uint64_t> tags;
        {
            Lines lines(*this, nodes);
            std::uint64_t declared = 0;
            if (lines.next(text) && !fields(text).empty()) parse(fields(text)[0], declared);
            while (tags.size() < declared) {
                if (!lines.next(text))
                    failAt(lines.line() + 1, fmt::format("$Nodes declares {} nodes but lists only {} before $EndNodes",
                                                         declared, tags.size()));
                const auto f = fields(text);
                std::uint64_t tag = 0;
                double coordinate = 0.0;
                if (f.size() != 4 || !parse(f[0], tag) || !parse(f[1], coordinate) || !parse(f[2], coordinate) ||
                    !parse(f[3], coordinate))
                    failAt(lines.line(), fmt::format("node line \"{}\" is malformed; expected \"tag x y z\" (node {} of {})",
                                                     text.substr(0, 80), tags.size() + 1, declared));
                tags.push_back(tag);
            }
            while (lines.next(text))
                if (!fields(text).empty())
                    failAt(lines.line(), fmt::format("$Nodes lists more nodes than the {} it declares", declared));
        }
        sortUniqueTags(tags);

        Lines lines(*this, elements);
        std::uint64_t declared = 0, seen = 0;
        if (lines.next(text) && !fields(text).empty()) parse(fields(text)[0], declared);
        while (seen < declared) {
            if (!lines.next(text))
                failAt(lines.line() + 1, fmt::format("$Elements declares {} elements but lists only {} before "
                                                     "$EndElements", declared, seen));
            ++seen;
            const auto f = fields(text);
            std::uint64_t tag = 0, tagCount = 0;
            int type = 0;
            if (f.size() < 3 || !parse(f[0], tag) || !parse(f[1], type) || !parse(f[2], tagCount) || tagCount > f.size())
                failAt(lines.line(), fmt::format("element line \"{}\" is malformed; expected \"tag type tag-count tags... "
                                                 "nodes...\"", text.substr(0, 80)));
            const int expected = nodesOfType(type);
            if (expected == 0) continue;
            const std::size_t first = 3 + static_cast<std::size_t>(tagCount);
            if (f.size() != first + static_cast<std::size_t>(expected))
                failAt(lines.line(), fmt::format("element {} of gmsh type {} lists {} nodes after its {} tags; expected {}",
                                                 tag, type, f.size() < first ? 0 : f.size() - first, tagCount, expected));
            for (std::size_t k = first; k < f.size(); ++k) {
                std::uint64_t node = 0;
                if (!parse(f[k], node) || !std::binary_search(tags.begin(), tags.end(), node))
                    failAt(lines.line(), fmt::format("element {} references node {}, which $Nodes does not define", tag, f[k]));
            }
        }
        while (lines.next(text))
            if (!fields(text).empty())
                failAt(lines.line(), fmt::format("$Elements lists more elements than the {} it declares", declared));
    }



    // Binary values through a 1 MiB window of the file, so a large mesh costs one read per MiB.
    class Window {
    public:
        explicit Window(Prescan& scan) : scan_(scan) {}
        template <class T>
        T at(std::uint64_t offset) {
            if (offset < begin_ || offset + sizeof(T) > begin_ + bytes_.size()) {
                bytes_ = scan_.readBytes(offset, std::uint64_t{1} << 20);
                begin_ = offset;
            }
            T value{};
            if (offset + sizeof(T) <= begin_ + bytes_.size()) std::memcpy(&value, bytes_.data() + (offset - begin_), sizeof(T));
            if (scan_.swapBytes_) {
                if constexpr (sizeof(T) == 4) value = static_cast<T>(__builtin_bswap32(static_cast<std::uint32_t>(value)));
                if constexpr (sizeof(T) == 8) value = static_cast<T>(__builtin_bswap64(static_cast<std::uint64_t>(value)));
            }
            return value;
        }

    private:
        Prescan& scan_;
        std::string bytes_;
        std::uint64_t begin_ = 0;
    };

    // gmsh 4.1 trusts the count in each entity block header of $Nodes and $Elements and allocates for it
    // (a corrupt block count of 10^9 made gmsh 4.8 ask for 9 GB: found by tests/fuzz/fuzz_msh). The blocks
    // must add up to the section header's total, which checkCount has bounded by the section's bytes, and
    // each block must fit in the bytes that remain.
    void checkBlocks41(const Section& nodes, const Section& elements, bool binary) {
        const std::uint64_t nodeBlocks = readCounts(nodes, 4, binary)[0], nodeTotal = readCounts(nodes, 4, binary)[1];
        const std::uint64_t elementBlocks = readCounts(elements, 4, binary)[0], elementTotal = readCounts(elements, 4, binary)[1];
        auto tooMany = [&](const Section& section, std::uint64_t block, std::uint64_t count, std::uint64_t seen,
                           std::uint64_t total) {
            fail(fmt::format("${} block {} declares {} entries, more than the {} left of the {} its header declares",
                             section.name, block + 1, count, total - seen, total));
        };
        if (binary) {
            Window window(*this);
            std::uint64_t at = nodes.dataBegin + 32, seen = 0;
            std::vector<std::uint64_t> tags;   // grows with the nodes present, which checkCount bounded
            for (std::uint64_t block = 0; block < nodeBlocks; ++block) {
                if (at + 20 > nodes.dataEnd) fail(fmt::format("binary $Nodes ends inside the header of block {}", block + 1));
                const auto dim = window.at<std::int32_t>(at);
                const auto parametric = window.at<std::int32_t>(at + 8);
                const auto count = window.at<std::uint64_t>(at + 12);
                at += 20;
                if (count > nodeTotal - seen) tooMany(nodes, block, count, seen, nodeTotal);
                const std::uint64_t doubles = 3 + (parametric != 0 && dim > 0 ? static_cast<std::uint64_t>(std::min(dim, 3)) : 0);
                const std::uint64_t bytes = count * (8 + 8 * doubles);
                if (bytes > nodes.dataEnd - at)
                    fail(fmt::format("binary $Nodes block {} of {} nodes needs {} bytes, but only {} remain", block + 1,
                                     count, bytes, nodes.dataEnd - at));
                for (std::uint64_t k = 0; k < count; ++k) tags.push_back(window.at<std::uint64_t>(at + 8 * k));
                at += bytes;
                seen += count;
            }
            sortUniqueTags(tags);
            at = elements.dataBegin + 32;
            seen = 0;
            for (std::uint64_t block = 0; block < elementBlocks; ++block) {
                if (at + 20 > elements.dataEnd)
                    fail(fmt::format("binary $Elements ends inside the header of block {}", block + 1));
                const auto type = window.at<std::int32_t>(at + 8);
                const auto count = window.at<std::uint64_t>(at + 12);
                at += 20;
                if (count > elementTotal - seen) tooMany(elements, block, count, seen, elementTotal);
                const int perElement = nodesOfType(type);
                if (perElement == 0) unknownType(type, fmt::format("block {}", block + 1));
                const std::uint64_t bytes = count * 8 * (1 + static_cast<std::uint64_t>(perElement));
                if (bytes > elements.dataEnd - at)
                    fail(fmt::format("binary $Elements block {} of {} elements of gmsh type {} needs {} bytes, but only {} "
                                     "remain", block + 1, count, type, bytes, elements.dataEnd - at));
                // gmsh 4.8 looks binary node tags up without a range check and crashes on an undefined one
                // (found by tests/fuzz/fuzz_msh).
                for (std::uint64_t e = 0; e < count; ++e) {
                    const std::uint64_t element = at + 8 * e * (1 + static_cast<std::uint64_t>(perElement));
                    for (int n = 1; n <= perElement; ++n) {
                        const auto node = window.at<std::uint64_t>(element + 8 * static_cast<std::uint64_t>(n));
                        if (!std::binary_search(tags.begin(), tags.end(), node))
                            fail(fmt::format("element {} references node {}, which $Nodes does not define",
                                             window.at<std::uint64_t>(element), node));
                    }
                }
                at += bytes;
                seen += count;
            }
            return;
        }
        // ASCII: a block header line "dim tag parametric count" (nodes) or "dim tag type count" (elements),
        // then its lines: the node tags one per line and their coordinates, or one "tag nodes..." line per
        // element. The elements must name defined nodes, as many as their type has: gmsh 4.8 keeps a null
        // node for an undefined tag and crashed on it in getElements (found by tests/fuzz/fuzz_msh).
        std::string text;
        std::vector<std::uint64_t> tags;   // grows with the lines present, which checkCount bounded
        for (const Section* section : {&nodes, &elements}) {
            const bool isNodes = section == &nodes;
            const std::uint64_t blocks = isNodes ? nodeBlocks : elementBlocks, total = isNodes ? nodeTotal : elementTotal;
            if (!isNodes) {
                sortUniqueTags(tags);
            }
            Lines lines(*this, *section);
            lines.next(text);   // the section header, read by readCounts
            std::uint64_t seen = 0;
            for (std::uint64_t block = 0; block < blocks; ++block) {
                if (!lines.next(text))
                    failAt(lines.line() + 1, fmt::format("${} ends before block {} of {}", section->name, block + 1, blocks));
                const auto f = fields(text);
                int dim = 0, flag = 0;
                std::uint64_t count = 0;
                if (f.size() != 4 || !parse(f[0], dim) || !parse(f[2], flag) || !parse(f[3], count))
                    failAt(lines.line(), fmt::format("${} block header \"{}\" is malformed; expected four integers",
                                                     section->name, printable(text.substr(0, 80))));
                if (count > total - seen) tooMany(*section, block, count, seen, total);
                const int perElement = isNodes ? 0 : nodesOfType(flag);
                if (!isNodes && perElement == 0)
                    failAt(lines.line(), fmt::format("$Elements block {} has gmsh element type {}, whose node count the "
                                                     "pre-check does not know (it knows types 1 to {}; cgdem's cells are "
                                                     "the linear types 4 to 7 and its faces 2 and 3)",
                                                     block + 1, flag, std::size(elementNodeCounts) - 1));
                const std::uint64_t entries = isNodes ? 2 * count : count;   // node tags, then coordinates
                for (std::uint64_t k = 0; k < entries; ++k) {
                    if (!lines.next(text))
                        failAt(lines.line() + 1, fmt::format("${} ends inside block {} ({} entries declared)",
                                                             section->name, block + 1, count));
                    if (isNodes && k >= count) continue;   // a coordinate line
                    const auto entry = fields(text);
                    std::uint64_t tag = 0;
                    if (isNodes) {
                        if (entry.size() != 1 || !parse(entry[0], tag))
                            failAt(lines.line(), fmt::format("node tag line \"{}\" of $Nodes block {} is malformed; "
                                                             "expected one tag", printable(text.substr(0, 80)), block + 1));
                        tags.push_back(tag);
                        continue;
                    }
                    if (entry.size() != 1 + static_cast<std::size_t>(perElement) || !parse(entry[0], tag))
                        failAt(lines.line(), fmt::format("element line \"{}\" of $Elements block {} is malformed; expected "
                                                         "a tag and the {} nodes of gmsh type {}",
                                                         printable(text.substr(0, 80)), block + 1, perElement, flag));
                    for (std::size_t n = 1; n < entry.size(); ++n) {
                        std::uint64_t node = 0;
                        if (!parse(entry[n], node) || !std::binary_search(tags.begin(), tags.end(), node))
                            failAt(lines.line(), fmt::format("element {} references node {}, which $Nodes does not define",
                                                             tag, printable(std::string(entry[n].substr(0, 40)))));
                    }
                }
                seen += count;
            }
        }
    }

    // $Entities of a 4.1 file (reference manual, "MSH file format"): points "tag x y z nPhysical
    // physicals..."; curves, surfaces and volumes "tag 6 box coordinates nPhysical physicals... nBounding
    // bounding...". gmsh sizes its arrays from nPhysical and nBounding (a corrupt count made it ask for
    // 8 TB: found by tests/fuzz/fuzz_msh), so each count must fit in what the entity's line or bytes hold.
    void checkEntities41(const Section& section, bool binary) {
        const std::vector<std::uint64_t> counts = readCounts(section, 4, binary);
        auto refuse = [&](std::uint64_t entity, const char* what, std::uint64_t count) {
            fail(fmt::format("$Entities entity {} declares {} {}, more than its data holds", entity + 1, count, what));
        };
        if (binary) {
            Window window(*this);
            std::uint64_t at = section.dataBegin + 32, entity = 0;
            for (int dim = 0; dim < 4; ++dim) {
                for (std::uint64_t k = 0; k < counts[static_cast<std::size_t>(dim)]; ++k, ++entity) {
                    at += 4 + 8 * (dim == 0 ? 3 : 6);
                    for (int list = 0; list < (dim == 0 ? 1 : 2); ++list) {
                        if (at + 8 > section.dataEnd) fail(fmt::format("binary $Entities ends inside entity {}", entity + 1));
                        const auto count = window.at<std::uint64_t>(at);
                        at += 8;
                        if (count > (section.dataEnd - at) / 4) refuse(entity, list == 0 ? "physical tags" : "bounding entities", count);
                        at += 4 * count;
                    }
                }
            }
            return;
        }
        Lines lines(*this, section);
        std::string text;
        lines.next(text);
        std::uint64_t entity = 0;
        for (int dim = 0; dim < 4; ++dim) {
            for (std::uint64_t k = 0; k < counts[static_cast<std::size_t>(dim)]; ++k, ++entity) {
                if (!lines.next(text)) failAt(lines.line() + 1, fmt::format("$Entities ends before entity {}", entity + 1));
                const auto f = fields(text);
                std::size_t at = 1 + (dim == 0 ? 3 : 6);
                for (int list = 0; list < (dim == 0 ? 1 : 2); ++list) {
                    std::uint64_t count = 0;
                    if (at >= f.size() || !parse(f[at], count))
                        failAt(lines.line(), fmt::format("$Entities line \"{}\" is malformed", text.substr(0, 80)));
                    if (count > f.size() - at - 1)
                        failAt(lines.line(), fmt::format("$Entities entity {} declares {} {}, but its line lists {}", entity + 1,
                                                         count, list == 0 ? "physical tags" : "bounding entities",
                                                         f.size() - at - 1));
                    at += 1 + static_cast<std::size_t>(count);
                }
            }
        }
    }

    // The binary 2.2 counterpart of checkAscii22 (gmsh reference manual, "MSH file format version 2",
    // binary): nodes are an int tag and three doubles; elements come in blocks, each an int header (type,
    // count, tags per element) followed by count elements of one int tag, the tags and the nodes. Blocks must
    // add up to the declared count within the section, and every element node must be defined.
    void checkBinary22(const Section& nodes, const Section& elements) {
        auto dataStart = [&](const Section& section) {
            const std::string header = firstLine(section);
            return section.dataBegin + header.size() + 1;
        };
        // Reads through a 1 MiB window, so a large mesh costs one read per MiB, not one per value.
        std::string window;
        std::uint64_t windowBegin = 0;
        auto int32At = [&](std::uint64_t at) {
            if (at < windowBegin || at + 4 > windowBegin + window.size()) {
                window = readBytes(at, std::uint64_t{1} << 20);
                windowBegin = at;
            }
            std::uint32_t value = 0;
            if (at + 4 <= windowBegin + window.size()) std::memcpy(&value, window.data() + (at - windowBegin), 4);
            if (swapBytes_) value = __builtin_bswap32(value);
            return static_cast<std::int32_t>(value);
        };
        const std::uint64_t declaredNodes = readCounts(nodes, 1, false)[0];
        std::vector<std::int64_t> tags;
        tags.reserve(static_cast<std::size_t>(declaredNodes));   // bounded by checkCount: the bytes are there
        for (std::uint64_t at = dataStart(nodes), k = 0; k < declaredNodes; ++k, at += 28) {
            if (at + 28 > nodes.dataEnd)
                fail(fmt::format("binary $Nodes declares {} nodes, but its data ends after {}", declaredNodes, k));
            tags.push_back(int32At(at));
        }
        sortUniqueTags(tags);

        const std::uint64_t declared = readCounts(elements, 1, false)[0];
        std::uint64_t at = dataStart(elements), seen = 0;
        while (seen < declared) {
            if (at + 12 > elements.dataEnd)
                fail(fmt::format("binary $Elements declares {} elements, but its data ends after {}", declared, seen));
            const std::int32_t type = int32At(at), count = int32At(at + 4), tagCount = int32At(at + 8);
            at += 12;
            const int perElement = nodesOfType(type);
            if (perElement == 0) unknownType(type, fmt::format("block after element {}", seen));
            if (count <= 0 || tagCount < 0 || static_cast<std::uint64_t>(count) > declared - seen)
                fail(fmt::format("binary $Elements block of {} elements of gmsh type {} with {} tags each does not fit the "
                                 "{} elements declared ({} already read)", count, type, tagCount, declared, seen));
            const std::uint64_t ints = 1 + static_cast<std::uint64_t>(tagCount) + static_cast<std::uint64_t>(perElement);
            if (static_cast<std::uint64_t>(count) * ints * 4 > elements.dataEnd - at)
                fail(fmt::format("binary $Elements block of {} elements of gmsh type {} needs {} bytes, but only {} "
                                 "remain before $EndElements", count, type, static_cast<std::uint64_t>(count) * ints * 4,
                                 elements.dataEnd - at));
            for (std::int32_t e = 0; e < count; ++e, at += ints * 4) {
                for (int n = 0; n < perElement; ++n) {
                    const std::int32_t node = int32At(at + 4 * (1 + static_cast<std::uint64_t>(tagCount) + n));
                    if (!std::binary_search(tags.begin(), tags.end(), node))
                        fail(fmt::format("element {} references node {}, which $Nodes does not define", int32At(at), node));
                }
            }
            seen += static_cast<std::uint64_t>(count);
        }
    }

    // Sorts the node tags for binary_search and refuses a tag defined twice.
    template <class Tag>
    void sortUniqueTags(std::vector<Tag>& tags) const {
        std::sort(tags.begin(), tags.end());
        if (const auto twice = std::adjacent_find(tags.begin(), tags.end()); twice != tags.end())
            fail(fmt::format("$Nodes defines node {} twice", *twice));
    }

    // A binary element block's type fixes its byte length: one this table does not know cannot be stepped
    // over, and gmsh 4.8 allocated for the corrupt sizes behind it (found by tests/fuzz/fuzz_msh).
    [[noreturn]] void unknownType(int type, const std::string& where) const {
        fail(fmt::format("binary $Elements {} has gmsh element type {}, whose size the pre-check does not know (it "
                         "knows types 1 to {}; cgdem's cells are the linear types 4 to 7 and its faces 2 and 3)",
                         where, type, std::size(elementNodeCounts) - 1));
    }

    // Text from a corrupt header, with bytes outside printable ASCII shown as '?'.
    static std::string printable(std::string text) {
        for (char& ch : text)
            if (static_cast<unsigned char>(ch) < 0x20 || static_cast<unsigned char>(ch) > 0x7e) ch = '?';
        return text;
    }

    [[noreturn]] void failAt(std::uint64_t line, const std::string& what) const {
        throw InputError(fmt::format("{}:{}: {}", name_, line, what));
    }

    struct StrayMarker {
        std::string marker, section;
        std::uint64_t line;
    };
    std::vector<StrayMarker> strays_;   // '$' lines inside a section that are not its end
    std::filesystem::path file_;
    std::string name_;
    std::ifstream in_;
    std::uint64_t size_ = 0;
    bool swapBytes_ = false;
};

} // namespace

MshSummary precheckMsh(const std::filesystem::path& file) { return Prescan(file).run(); }

} // namespace cgdem::mesh
