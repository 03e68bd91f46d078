#include "io/PvdSeries.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>
#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>

#include "io/AtomicFile.hpp"
#include "io/VtkErrorCapture.hpp"
#include "mesh/InputError.hpp"

namespace cgdem::io {

namespace {

std::string escapeXml(std::string_view text) {
    std::string escaped;
    escaped.reserve(text.size());
    for (const char c : text) {
        switch (c) {
        case '&': escaped += "&amp;"; break;
        case '<': escaped += "&lt;"; break;
        case '>': escaped += "&gt;"; break;
        case '"': escaped += "&quot;"; break;
        case '\'': escaped += "&apos;"; break;
        default: escaped += c;
        }
    }
    return escaped;
}

std::filesystem::path absoluteNormal(const std::filesystem::path& path) {
    return std::filesystem::absolute(path).lexically_normal();
}

} // namespace

PvdSeries::PvdSeries(std::filesystem::path pvdPath) : pvdPath_(std::move(pvdPath)) { write(); }

PvdSeries::PvdSeries(std::filesystem::path pvdPath, Loaded) : pvdPath_(std::move(pvdPath)) {}

PvdSeries PvdSeries::load(const std::filesystem::path& pvdPath) {
    const std::string name = pvdPath.string();
    std::error_code status;
    if (!std::filesystem::is_regular_file(pvdPath, status))
        throw InputError(fmt::format("{}: no such file (expected the case.pvd of an earlier run)", name));

    auto parser = vtkSmartPointer<vtkXMLDataParser>::New();
    const auto errors = VtkErrorCapture::attachTo(parser);
    parser->SetFileName(pvdPath.c_str());
    if (parser->Parse() != 1 || parser->GetRootElement() == nullptr)
        throw InputError(fmt::format("{}: not readable as XML: {}", name,
                                     errors->hasError() ? errors->message() : "parse error"));
    vtkXMLDataElement* root = parser->GetRootElement();
    const char* type = root->GetAttribute("type");
    vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
    if (std::string_view(root->GetName()) != "VTKFile" || type == nullptr || std::string_view(type) != "Collection" ||
        collection == nullptr)
        throw InputError(fmt::format("{}: expected <VTKFile type=\"Collection\"> with a <Collection> element", name));

    PvdSeries series(pvdPath, Loaded{});
    const std::filesystem::path folder = absoluteNormal(pvdPath).parent_path();
    for (int k = 0; k < collection->GetNumberOfNestedElements(); ++k) {
        vtkXMLDataElement* dataSet = collection->GetNestedElement(k);
        if (std::string_view(dataSet->GetName()) != "DataSet") continue;
        double time_s = 0.0;
        const char* file = dataSet->GetAttribute("file");
        if (dataSet->GetScalarAttribute("timestep", time_s) != 1 || file == nullptr)
            throw InputError(fmt::format("{}: DataSet {} lacks a numeric 'timestep' or a 'file'", name, k));
        // Older writers name parts only by index.
        const char* partName = dataSet->GetAttribute("name");
        const char* partIndex = dataSet->GetAttribute("part");
        const std::string part = partName ? partName : fmt::format("part{}", partIndex ? partIndex : "0");
        std::filesystem::path filePath(file);
        if (filePath.is_relative()) filePath = folder / filePath;
        if (!series.entries_.empty() && time_s < series.entries_.back().time_s)
            throw InputError(fmt::format("{}: DataSet {} has timestep {} after {}; expected increasing times", name, k,
                                         time_s, series.entries_.back().time_s));
        series.record(time_s, filePath, part);
    }
    return series;
}

int PvdSeries::partIndex(const std::string& part) const {
    const auto found = std::find(parts_.begin(), parts_.end(), part);
    return static_cast<int>(found - parts_.begin());
}

void PvdSeries::add(double time_s, const std::filesystem::path& file, const std::string& part) {
    if (!entries_.empty() && time_s < entries_.back().time_s)
        throw std::invalid_argument(fmt::format("{}: output time {} s is before the last one, {} s", pvdPath_.string(),
                                                time_s, entries_.back().time_s));
    if (part.empty()) throw std::invalid_argument(fmt::format("{}: empty part name for {}", pvdPath_.string(), file.string()));
    record(time_s, file, part);
    write();
}

void PvdSeries::record(double time_s, const std::filesystem::path& file, const std::string& part) {
    const std::filesystem::path folder = absoluteNormal(pvdPath_).parent_path();
    const std::filesystem::path relative = absoluteNormal(file).lexically_relative(folder);
    entries_.push_back({time_s, relative.generic_string(), part});
    if (partIndex(part) == static_cast<int>(parts_.size())) parts_.push_back(part);
}

void PvdSeries::dropAfter(double time_s) {
    std::erase_if(entries_, [time_s](const PvdEntry& entry) { return entry.time_s > time_s; });
    write();
}

void PvdSeries::write() const {
    std::string xml = "<?xml version=\"1.0\"?>\n"
                      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                      "  <Collection>\n";
    for (const PvdEntry& entry : entries_)
        // {} prints the shortest text that reads back to the same double, so times round-trip exactly.
        xml += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"{}\" name=\"{}\" file=\"{}\"/>\n",
                           entry.time_s, partIndex(entry.part), escapeXml(entry.part), escapeXml(entry.file));
    xml += "  </Collection>\n</VTKFile>\n";
    writeFileAtomically(pvdPath_, xml);
}

} // namespace cgdem::io
