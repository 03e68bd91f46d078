#include "mesh/MshPrecheck.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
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

        auto endMarker = [&](std::uint64_t dataBegin) {
            inMarker = false;
            while (!marker.empty() && (marker.back() == ' ' || marker.back() == '\t')) marker.pop_back();
            if (marker.rfind("End", 0) == 0) {
                if (open && marker.substr(3) == open->name) {
                    open->dataEnd = markerStart;
                    closed.push_back(*open);
                    open.reset();
                }
            } else if (!open && !marker.empty()) {
                open = Section{marker, dataBegin, 0};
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
                                 section.name, line.substr(0, 80), count, count > 1 ? "s" : ""));
            cursor = next;
        }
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

    std::filesystem::path file_;
    std::string name_;
    std::ifstream in_;
    std::uint64_t size_ = 0;
    bool swapBytes_ = false;
};

} // namespace

MshSummary precheckMsh(const std::filesystem::path& file) { return Prescan(file).run(); }

} // namespace cgdem::mesh
