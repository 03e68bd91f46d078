#include "io/Study.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <thread>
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
// `whileRunning`, when given, is called about every 0.2 s until the child ends.
int spawnAndWait(const std::vector<std::string>& args, const std::filesystem::path& stdoutFile,
                 const std::filesystem::path& stderrFile, const std::vector<std::string>& extraEnvironment = {},
                 const std::function<void()>& whileRunning = {}) {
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
    for (;;) {
        const pid_t done = waitpid(child, &status, whileRunning ? WNOHANG : 0);
        if (done == child) break;
        if (done < 0 && errno != EINTR) return 127;
        if (done == 0) {
            whileRunning();
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
        }
    }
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
constexpr const char* kPlotScript = R"PY(# Plots the errors of a cgdem study.csv against wall time (written by `cgdem study`): one panel for the
# means (bed height, pressures, the voidage profile's L2 difference), one for the fluctuations (RMS of h,
# std of the pressures); a quantity whose reference is within its noise ("n/a") is left out. Log axes where
# the values span more than a decade; each point is labelled with its variant.
import csv, math, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

table, image = sys.argv[1], sys.argv[2]
with open(table, newline="") as f:
    rows = [r for r in csv.DictReader(f) if r["status"] == "ok"]
columns = [c for c in (rows[0].keys() if rows else []) if c.endswith("_rel") or c.endswith("_l2")]

def number(text):
    try:
        value = float(text)
    except ValueError:
        return None
    return value if math.isfinite(value) else None

def fluctuation(column):
    return column.endswith("_std_rel") or column.endswith("_rms_rel")

fig, panels = plt.subplots(1, 2, figsize=(11, 5.4), sharex=True)
titles = ("means", "fluctuations")
for panel, title in zip(panels, titles):
    chosen = [c for c in columns if fluctuation(c) == (title == "fluctuations")]
    values = []
    for column in chosen:
        points = sorted((number(r["wall_time_s"]), number(r[column]), r["variant"]) for r in rows
                        if number(r["wall_time_s"]) is not None and number(r[column]) is not None)
        points = [p for p in points if p[1] > 0]   # the reference itself has error 0
        if not points:
            continue
        name = column[:-4] if column.endswith("_rel") else column
        panel.plot([p[0] for p in points], [p[1] for p in points], "o-", label=name)
        values += [p[1] for p in points]
    for r in rows:
        wall = number(r["wall_time_s"])
        if wall is not None:
            panel.axvline(wall, color="0.85", lw=0.8, zorder=0)
            panel.annotate(r["variant"] + (" (ref)" if r.get("reference") == "yes" else ""), (wall, 0.0),
                           xycoords=("data", "axes fraction"), xytext=(2, 4), textcoords="offset points",
                           fontsize=7, rotation=90, va="bottom", ha="left", color="0.35")
    if values and max(values) / min(values) > 10:
        panel.set_yscale("log")
    walls = [number(r["wall_time_s"]) for r in rows if number(r["wall_time_s"])]
    if walls and max(walls) / min(walls) > 10:
        panel.set_xscale("log")
    panel.set_title(title)
    panel.set_xlabel("wall time [s]")
    panel.set_ylabel("error relative to the reference" + (" (voidage profile: L2)" if title == "means" else ""))
    panel.grid(True, alpha=0.3)
    if panel.get_legend_handles_labels()[0]:
        panel.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3, frameon=False)
fig.suptitle("what accuracy costs in time")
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
        // The child's stdout is a file: plain progress lines at the interval (io/Progress.hpp).
        args.insert(args.end(), {"--out", outDir.string(), "--progress-interval", fmt::format("{}", options.progressInterval_s)});
        if (options.endTime) args.insert(args.end(), {"--end", fmt::format("{}", *options.endTime)});
        if (options.threads > 0) args.insert(args.end(), {"--threads", std::to_string(options.threads)});
        VariantOutcome outcome;
        const auto start = std::chrono::steady_clock::now();
        // The running variant's latest progress line, as the study's own output, each time a new one appears.
        std::string shown;
        auto showProgress = [&] {
            if (options.quiet || options.progressInterval_s <= 0.0) return;
            std::ifstream in(outDir / "stdout.txt");
            std::string line, latest;
            while (std::getline(in, line))
                if (line.rfind("t ", 0) == 0) latest = line;
            if (latest.empty() || latest == shown) return;
            shown = latest;
            std::cout << fmt::format("\n    {}: {}", variant.label, latest) << std::flush;
        };
        outcome.exitCode = spawnAndWait(args, outDir / "stdout.txt", outDir / "stderr.txt", {}, showProgress);
        showProgress();   // the variant's last line: where it ended
        if (!shown.empty()) std::cout << "\n   " << std::flush;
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
    // Each quantity: its absolute value (column `absolute`, with its unit) and its error against the
    // reference (`column`), unless the reference's magnitude is within its own noise (two standard errors of
    // the quantity's mean in the reference run (summary.json "results"), where a relative error says nothing.
    struct Quantity {
        std::string column, absolute;
        std::function<std::optional<double>(const SummaryJson&)> value, noise;
    };
    std::vector<Quantity> quantities;
    if (ref) {
        auto scalar = [&](std::string column, std::string absolute, std::vector<std::string> keys, std::vector<std::string> noiseKeys) {
            if (number(*ref, keys))
                quantities.push_back({std::move(column), std::move(absolute), [keys](const SummaryJson& s) { return number(s, keys); },
                                      [noiseKeys](const SummaryJson& s) { return number(s, noiseKeys); }});
        };
        const std::vector<std::string> heightNoise{"results", "bed", "height", "standard_error_m"};
        scalar("h_mean_rel", "h_mean_m", {"bed", "mean_height_m"}, heightNoise);
        scalar("h_rms_rel", "h_rms_m", {"bed", "rms_height_m"}, heightNoise);
        if (ref->document().contains("pressure") && ref->document().at("pressure").is_object())
            for (const auto& [name, entry] : ref->document().at("pressure").items()) {
                const bool drop = ref->document().contains("results") && ref->document().at("results").contains("pressure_drops") &&
                                  ref->document().at("results").at("pressure_drops").contains(name);
                const std::vector<std::string> noise{"results", drop ? "pressure_drops" : "pressure_taps", name, "standard_error_pa"};
                scalar(name + "_mean_rel", name + "_mean_pa", {"pressure", name, "mean_pa"}, noise);
                scalar(name + "_std_rel", name + "_std_pa", {"pressure", name, "std_pa"}, noise);
            }
    }
    // A pressure of the reference below 1e-4 of its largest mean pressure (a tap at the outlet's fixed
    // pressure) is solver noise whatever its standard error says.
    double largestPressure = 0.0;
    if (ref && ref->document().contains("pressure") && ref->document().at("pressure").is_object())
        for (const auto& [name, entry] : ref->document().at("pressure").items())
            if (entry.contains("mean_pa") && entry.at("mean_pa").is_number())
                largestPressure = std::max(largestPressure, std::abs(entry.at("mean_pa").get<double>()));
    auto negligible = [&](const Quantity& q) { return q.absolute.ends_with("_pa") ? 1e-4 * largestPressure : 0.0; };
    const bool profile = ref && profileDifference(*ref, *ref).has_value();
    auto wallOf = [](const Row& r) {
        if (r.summary) if (auto w = number(*r.summary, {"wall_time_s"})) return *w;
        return r.outcome.wallSeconds;
    };

    std::vector<std::string> header{"variant", "status", "parcels", "dt_dem_s", "wall_time_s", "speed_up"};
    for (const auto& q : quantities) {
        header.push_back(q.absolute);
        header.push_back(q.column);
    }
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
                const auto v = q.value(*r.summary), w = q.value(*ref), noise = q.noise(*ref);
                cells.push_back(v ? fmt::format("{:.6g}", *v) : "");
                if (!v || !w) cells.push_back("");
                else if ((noise && std::abs(*w) <= 2.0 * *noise) || std::abs(*w) < negligible(q)) cells.push_back("n/a (reference ≈ noise)");
                else cells.push_back(fmt::format("{:.6g}", relativeError(*v, *w)));
            }
            if (profile) cells.push_back(formatOptional(profileDifference(*r.summary, *ref)));
        } else {
            cells.resize(header.size());
        }
        table.push_back(std::move(cells));
    }
    // The label's "(reference)" marker stays out of the csv, which says it in its own column instead.
    std::string csv = fmt::format("{},reference\n", fmt::join(header, ","));
    std::string md = fmt::format("# Study of {}\n\nReference: {}. Each quantity is given as its value (h: bed height "
                                 "[m], pressures [Pa]) and its error relative to the reference (|x - x_ref| / |x_ref|, "
                                 "columns _rel); a relative error is \"n/a\" where the reference's value is within its "
                                 "own noise: within two standard errors of its mean (batch means), or, for a pressure, "
                                 "below 1e-4 of the largest mean pressure. voidage_l2 is the RMS "
                                 "difference of the axial voidage profiles; speed_up = reference wall time / wall "
                                 "time.\n\n",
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
