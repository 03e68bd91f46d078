#include "io/Study.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <fcntl.h>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "io/AtomicFile.hpp"
#include "io/SummaryJson.hpp"
#include "mesh/InputError.hpp"

extern char** environ;

namespace cgdem::io {

namespace {

std::string lastComponent(const std::string& key) {
    const auto dot = key.rfind('.');
    return dot == std::string::npos ? key : key.substr(dot + 1);
}

std::string safeName(const std::string& text) {
    std::string out;
    for (const char c : text) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_' || c == '=') ? c : '_';
    for (char& c : out) if (c == '=') c = '-';
    return out;
}

// Starts argv[0] (searched in PATH) with stdout and stderr into files, waits, returns the exit code
// (128 + signal if it was killed by one, 127 if it could not be started).
int spawnAndWait(const std::vector<std::string>& args, const std::filesystem::path& stdoutFile,
                 const std::filesystem::path& stderrFile, const std::vector<std::string>& extraEnvironment = {}) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, stdoutFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, stderrFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::vector<std::string> environment;
    for (char** e = environ; *e; ++e) environment.emplace_back(*e);
    environment.insert(environment.end(), extraEnvironment.begin(), extraEnvironment.end());
    std::vector<char*> envp;
    for (auto& e : environment) envp.push_back(e.data());
    envp.push_back(nullptr);
    pid_t child = 0;
    const int started = posix_spawnp(&child, argv[0], &actions, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    if (started != 0) return 127;
    int status = 0;
    while (waitpid(child, &status, 0) < 0)
        if (errno != EINTR) return 127;
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
    return 127;
}

std::string lastLine(const std::filesystem::path& file) {
    std::ifstream in(file);
    std::string line, last;
    while (std::getline(in, line))
        if (!line.empty()) last = line;
    return last;
}

std::optional<double> number(const SummaryJson& s, const std::vector<std::string>& keys) {
    const nlohmann::json* node = &s.document();
    for (const auto& k : keys) {
        if (!node->is_object() || !node->contains(k)) return std::nullopt;
        node = &node->at(k);
    }
    if (!node->is_number()) return std::nullopt;
    return node->get<double>();
}

double relativeError(double value, double reference) {
    return reference != 0.0 ? std::abs(value - reference) / std::abs(reference) : std::abs(value - reference);
}

// sqrt(mean over the reference slices of (eps - eps_ref)^2), the variant's profile interpolated linearly.
std::optional<double> profileDifference(const SummaryJson& variant, const SummaryJson& reference) {
    auto read = [](const SummaryJson& s, const char* key) -> std::optional<std::vector<double>> {
        if (!s.contains(std::string("voidage_profile.") + key)) return std::nullopt;
        const auto& a = s.at(std::string("voidage_profile.") + key);
        if (!a.is_array()) return std::nullopt;
        std::vector<double> v;
        for (const auto& x : a) {
            if (!x.is_number()) return std::nullopt;
            v.push_back(x.get<double>());
        }
        return v;
    };
    const auto z = read(variant, "z_m"), eps = read(variant, "voidage"), zRef = read(reference, "z_m"), epsRef = read(reference, "voidage");
    if (!z || !eps || !zRef || !epsRef || z->empty() || z->size() != eps->size() || zRef->size() != epsRef->size() || zRef->empty())
        return std::nullopt;
    double sum = 0.0;
    for (std::size_t k = 0; k < zRef->size(); ++k) {
        const double at = (*zRef)[k];
        double value;
        if (at <= z->front()) value = eps->front();
        else if (at >= z->back()) value = eps->back();
        else {
            std::size_t j = 1;
            while ((*z)[j] < at) ++j;
            const double w = (at - (*z)[j - 1]) / ((*z)[j] - (*z)[j - 1]);
            value = (1.0 - w) * (*eps)[j - 1] + w * (*eps)[j];
        }
        sum += (value - (*epsRef)[k]) * (value - (*epsRef)[k]);
    }
    return std::sqrt(sum / static_cast<double>(zRef->size()));
}

std::string csvField(const std::string& text) {
    if (text.find_first_of(",\"\n") == std::string::npos) return text;
    std::string quoted = "\"";
    for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
    return quoted + "\"";
}

std::string formatOptional(const std::optional<double>& value, const char* format = "{:.6g}") {
    return value ? fmt::format(fmt::runtime(format), *value) : std::string();
}

// Draws each error column of study.csv against wall time. Written next to the tables so it can be re-run.
constexpr const char* kPlotScript = R"PY(# Plots each error column of a cgdem study.csv against wall time (written by `cgdem study`).
import csv, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

table, image = sys.argv[1], sys.argv[2]
with open(table, newline="") as f:
    rows = [r for r in csv.DictReader(f) if r["status"] == "ok"]
errors = [c for c in (rows[0].keys() if rows else []) if c.endswith("_rel") or c.endswith("_l2")]
fig, ax = plt.subplots(figsize=(7, 4.5))
for column in errors:
    points = [(float(r["wall_time_s"]), float(r[column]), r["variant"]) for r in rows if r[column] != ""]
    if not points:
        continue
    points.sort()
    ax.plot([p[0] for p in points], [p[1] for p in points], "o-", label=column)
for r in rows:
    ax.annotate(r["variant"], (float(r["wall_time_s"]), 0.0), textcoords="offset points", xytext=(0, -14),
                fontsize=7, ha="center", rotation=20)
ax.set_xlabel("wall time [s]")
ax.set_ylabel("error against the reference (relative; voidage profile: L2)")
ax.set_title("what accuracy costs in time")
ax.grid(True, alpha=0.3)
if errors:
    ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(image, dpi=120)
)PY";

} // namespace

StudyAxis parseVary(const std::string& text) {
    const auto eq = text.find('=');
    StudyAxis axis;
    if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
        throw InputError(fmt::format("--vary '{}': expected KEY=V1,V2,... (e.g. coarse_graining.scale_factor=2,3,4)", text));
    axis.key = text.substr(0, eq);
    std::string rest = text.substr(eq + 1);
    std::size_t start = 0;
    while (true) {
        const auto comma = rest.find(',', start);
        const std::string value = rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (value.empty()) throw InputError(fmt::format("--vary '{}': empty value in the list", text));
        axis.values.push_back(value);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return axis;
}

std::vector<StudyVariant> studyVariants(const std::vector<StudyAxis>& axes) {
    if (axes.empty()) throw InputError("--vary: at least one KEY=V1,V2,... is needed");
    std::set<std::string> keys;
    for (const auto& axis : axes) {
        if (axis.values.empty()) throw InputError(fmt::format("--vary {}: no values", axis.key));
        if (!keys.insert(axis.key).second) throw InputError(fmt::format("--vary {}: the key is varied twice", axis.key));
    }
    std::vector<StudyVariant> variants(1);
    for (const auto& axis : axes) {
        std::vector<StudyVariant> next;
        for (const auto& base : variants)
            for (const auto& value : axis.values) {
                StudyVariant v = base;
                v.settings.emplace_back(axis.key, value);
                next.push_back(std::move(v));
            }
        variants = std::move(next);
    }
    for (auto& v : variants) {
        std::vector<std::string> parts;
        for (const auto& [key, value] : v.settings) parts.push_back(lastComponent(key) + "=" + value);
        v.label = fmt::format("{}", fmt::join(parts, " "));
        v.folder = safeName(fmt::format("{}", fmt::join(parts, "_")));
    }
    return variants;
}

VariantRunner childProcessRunner(const StudyOptions& options) {
    return [options](const StudyVariant& variant, const std::filesystem::path& outDir) {
        std::vector<std::string> args{options.executable.string(), "run", options.casePath.string()};
        for (const auto& o : options.overrides) args.insert(args.end(), {"--set", o});
        for (const auto& [key, value] : variant.settings) args.insert(args.end(), {"--set", key + "=" + value});
        args.insert(args.end(), {"--out", outDir.string(), "--quiet"});
        if (options.endTime) args.insert(args.end(), {"--end", fmt::format("{}", *options.endTime)});
        if (options.threads > 0) args.insert(args.end(), {"--threads", std::to_string(options.threads)});
        VariantOutcome outcome;
        const auto start = std::chrono::steady_clock::now();
        outcome.exitCode = spawnAndWait(args, outDir / "stdout.txt", outDir / "stderr.txt");
        outcome.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (outcome.exitCode != 0) {
            outcome.message = lastLine(outDir / "stderr.txt");
            if (outcome.message.empty())
                outcome.message = outcome.exitCode > 128 ? fmt::format("killed by signal {}", outcome.exitCode - 128)
                                                          : fmt::format("exit code {}", outcome.exitCode);
        }
        return outcome;
    };
}

StudyResult runStudy(const StudyOptions& options, const VariantRunner& givenRunner) {
    std::vector<StudyVariant> variants = studyVariants(options.axes);
    std::size_t referenceIndex = 0;
    // A reference run is row 0, read and not run: a variant without settings or folder.
    std::optional<SummaryJson> referenceRunSummary;
    if (options.referenceRun) {
        if (options.reference)
            throw InputError("--reference and --reference-run exclude each other: give the reference variant or a finished run's folder");
        referenceRunSummary = SummaryJson::read(*options.referenceRun / "summary.json");
        StudyVariant run;
        run.label = fmt::format("run {}", options.referenceRun->generic_string());
        variants.insert(variants.begin(), run);
    } else if (options.reference) {
        bool found = false;
        for (std::size_t k = 0; k < variants.size() && !found; ++k) {
            const bool byValue = options.axes.size() == 1 && variants[k].settings[0].second == *options.reference;
            if (byValue || variants[k].label == *options.reference) referenceIndex = k, found = true;
        }
        if (!found) {
            std::vector<std::string> labels;
            for (const auto& v : variants) labels.push_back(v.label);
            throw InputError(fmt::format("--reference '{}': not one of the variants ({})", *options.reference, fmt::join(labels, "; ")));
        }
    }
    StudyResult result;
    std::filesystem::path caseName = std::filesystem::absolute(options.casePath).lexically_normal();
    if (caseName.extension() == ".toml") caseName = caseName.parent_path();
    if (!caseName.has_filename()) caseName = caseName.parent_path();
    result.outDir = options.outDir.empty() ? std::filesystem::path("out") / ("study_" + caseName.filename().string()) : options.outDir;
    createOutputFolder(result.outDir, "study folder");
    const VariantRunner runner = givenRunner ? givenRunner : childProcessRunner(options);

    struct Row {
        VariantOutcome outcome;
        std::optional<SummaryJson> summary;
    };
    std::vector<Row> rows;
    if (referenceRunSummary) {
        Row row;
        if (auto wall = number(*referenceRunSummary, {"wall_time_s"})) row.outcome.wallSeconds = *wall;
        row.summary = std::move(referenceRunSummary);
        rows.push_back(std::move(row));
    }
    for (std::size_t k = rows.size(); k < variants.size(); ++k) {
        const auto dir = result.outDir / variants[k].folder;
        createOutputFolder(dir, "variant folder");
        if (!options.quiet) std::cout << fmt::format("[{}/{}] {} ...", k + 1, variants.size(), variants[k].label) << std::flush;
        Row row;
        row.outcome = runner(variants[k], dir);
        if (row.outcome.exitCode == 0) {
            try {
                row.summary = SummaryJson::read(dir / "summary.json");
            } catch (const InputError& error) {
                row.outcome.exitCode = 1;
                row.outcome.message = error.what();
            }
        }
        if (row.outcome.exitCode != 0) ++result.failedVariants;
        if (!options.quiet)
            std::cout << (row.outcome.exitCode == 0 ? fmt::format(" {:.2f} s\n", row.outcome.wallSeconds)
                                                    : fmt::format(" failed: {}\n", row.outcome.message));
        rows.push_back(std::move(row));
    }

    // The error columns are those the reference has.
    const std::optional<SummaryJson>& ref = rows[referenceIndex].summary;
    struct Quantity {
        std::string column;
        std::function<std::optional<double>(const SummaryJson&)> value;
    };
    std::vector<Quantity> quantities;
    if (ref) {
        auto scalar = [&](std::string column, std::vector<std::string> keys) {
            if (number(*ref, keys)) quantities.push_back({std::move(column), [keys](const SummaryJson& s) { return number(s, keys); }});
        };
        scalar("h_mean_rel", {"bed", "mean_height_m"});
        scalar("h_rms_rel", {"bed", "rms_height_m"});
        if (ref->document().contains("pressure") && ref->document().at("pressure").is_object())
            for (const auto& [name, entry] : ref->document().at("pressure").items()) {
                scalar(name + "_mean_rel", {"pressure", name, "mean_pa"});
                scalar(name + "_std_rel", {"pressure", name, "std_pa"});
            }
    }
    const bool profile = ref && profileDifference(*ref, *ref).has_value();
    auto wallOf = [](const Row& r) {
        if (r.summary) if (auto w = number(*r.summary, {"wall_time_s"})) return *w;
        return r.outcome.wallSeconds;
    };

    std::vector<std::string> header{"variant", "status", "parcels", "dt_dem_s", "wall_time_s", "speed_up"};
    for (const auto& q : quantities) header.push_back(q.column);
    if (profile) header.push_back("voidage_l2");
    std::vector<std::vector<std::string>> table;
    for (std::size_t k = 0; k < rows.size(); ++k) {
        const Row& r = rows[k];
        std::vector<std::string> cells{variants[k].label + (k == referenceIndex ? " (reference)" : ""),
                                       r.outcome.exitCode == 0 ? "ok" : fmt::format("failed (exit {}): {}", r.outcome.exitCode, r.outcome.message)};
        if (r.summary) {
            cells.push_back(formatOptional(number(*r.summary, {"parcels"}), "{:.0f}"));
            cells.push_back(formatOptional(number(*r.summary, {"time", "dt_dem_s"})));
            cells.push_back(fmt::format("{:.4g}", wallOf(r)));
            cells.push_back(ref ? fmt::format("{:.4g}", wallOf(rows[referenceIndex]) / wallOf(r)) : "");
            for (const auto& q : quantities) {
                const auto v = q.value(*r.summary), w = q.value(*ref);
                cells.push_back(v && w ? fmt::format("{:.6g}", relativeError(*v, *w)) : "");
            }
            if (profile) cells.push_back(formatOptional(profileDifference(*r.summary, *ref)));
        } else {
            cells.resize(header.size());
        }
        table.push_back(std::move(cells));
    }
    // The label's "(reference)" marker stays out of the csv, which says it in its own column instead.
    std::string csv = fmt::format("{},reference\n", fmt::join(header, ","));
    std::string md = fmt::format("# Study of {}\n\nReference: {}. Errors are relative to the reference "
                                 "(|x - x_ref| / |x_ref|); voidage_l2 is the RMS difference of the axial voidage "
                                 "profiles; speed_up = reference wall time / wall time.\n\n",
                                 options.casePath.string(), variants[referenceIndex].label);
    md += "| " + fmt::format("{}", fmt::join(header, " | ")) + " |\n|" ;
    for (std::size_t c = 0; c < header.size(); ++c) md += c < 2 ? " --- |" : " ---: |";
    md += "\n";
    for (std::size_t k = 0; k < table.size(); ++k) {
        std::vector<std::string> cells = table[k];
        std::string label = variants[k].label;
        std::vector<std::string> csvCells{csvField(label)};
        for (std::size_t c = 1; c < cells.size(); ++c) csvCells.push_back(csvField(cells[c]));
        csv += fmt::format("{},{}\n", fmt::join(csvCells, ","), k == referenceIndex ? "yes" : "no");
        for (auto& cell : cells) for (char& ch : cell) if (ch == '|') ch = '/';
        md += "| " + fmt::format("{}", fmt::join(cells, " | ")) + " |\n";
    }
    writeFileAtomically(result.outDir / "study.csv", csv);

    // The plot.
    writeFileAtomically(result.outDir / "plot_study.py", kPlotScript);
    // Debian's interpreter first: python3-matplotlib is installed for it, not for a pyenv or venv python3
    // that may come first in PATH.
    const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    const int plotted = spawnAndWait({python, (result.outDir / "plot_study.py").string(), (result.outDir / "study.csv").string(),
                                      (result.outDir / "study.png").string()},
                                     result.outDir / "plot.log", result.outDir / "plot.log.err", {"MPLBACKEND=Agg"});
    result.plotWritten = plotted == 0 && std::filesystem::exists(result.outDir / "study.png");
    if (!result.plotWritten) {
        const std::string why = lastLine(result.outDir / "plot.log.err");
        result.plotMessage = plotted == 127 ? "python3 not found" : (why.empty() ? fmt::format("exit code {}", plotted) : why);
        md += fmt::format("\nNo plot: {} (install python3-matplotlib; then run `python3 plot_study.py study.csv study.png`).\n",
                          result.plotMessage);
    } else {
        md += "\n![error against wall time](study.png)\n";
    }
    if (result.failedVariants > 0) md += fmt::format("\n{} of {} variants failed; see their stderr.txt.\n", result.failedVariants, variants.size());
    writeFileAtomically(result.outDir / "study.md", md);
    return result;
}

} // namespace cgdem::io
