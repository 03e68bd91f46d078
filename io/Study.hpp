#pragma once
// `cgdem study`: what accuracy costs in time. Runs every combination of the --vary values (the cartesian
// product, first key slowest) as its own `cgdem run` child process with all threads, one after the other,
// then compares each variant's summary.json with the reference variant's:
//   study.csv / study.md — one row per variant: status, parcels, dt_dem, wall time, speed-up over the
//     reference (t_ref / t), and errors against the reference: relative errors of the mean bed height and
//     its RMS (Jurtz Eqs. 8-9), of each pressure tap's and drop's mean and standard deviation, and the
//     voidage-profile L2 difference sqrt(sum_k (eps_k - eps_ref,k)^2 / n) over the reference's slices
//     (the variant's profile interpolated linearly onto them). A relative error uses |x - x_ref| / |x_ref|,
//     or |x - x_ref| where the reference value is 0.
//   study.png — each error against wall time (matplotlib under /usr/bin/python3, else python3 from PATH,
//     with MPLBACKEND=Agg; the script is kept as plot_study.py); if python3 or
//     matplotlib is missing the study still writes the tables and study.md says why there is no plot.
// A variant that fails (bad input, instability, crash, signal) is a row with its exit status and the last
// line of its error output; the study goes on. Each variant's output folder is DIR/<variant>, its
// stderr in DIR/<variant>/stderr.txt.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace cgdem::io {

struct StudyAxis {
    std::string key;                   // dotted config key, as for --set
    std::vector<std::string> values;   // as typed; the TOML value text
};

// Parses "KEY=V1,V2,..." (InputError "--vary 'TEXT': expected KEY=V1,V2,..." otherwise).
StudyAxis parseVary(const std::string& text);

struct StudyVariant {
    std::vector<std::pair<std::string, std::string>> settings;   // key, value: one per axis
    std::string label;    // "scale_factor=2 dt=1e-5" (last key components)
    std::string folder;   // file-name-safe label
};

// The cartesian product of the axes, first axis slowest. Throws InputError on an empty axis or a key
// varied twice.
std::vector<StudyVariant> studyVariants(const std::vector<StudyAxis>& axes);

// How one variant ended.
struct VariantOutcome {
    int exitCode = 0;          // 0 = finished; >128 = ended by signal exitCode - 128
    std::string message;       // last line of its error output when it failed
    double wallSeconds = 0.0;  // measured around the child
};

// Runs one variant, writing its output into `outDir`. The default runner starts a child process.
using VariantRunner = std::function<VariantOutcome(const StudyVariant&, const std::filesystem::path& outDir)>;

struct StudyOptions {
    std::filesystem::path casePath;       // CASE as given to cgdem
    std::vector<StudyAxis> axes;
    std::vector<std::string> overrides;   // --set applied to every variant (before the varied keys)
    std::optional<std::string> reference; // a value of the single axis, or a variant label; default: first
    // A finished run's folder (its summary.json) as the reference instead of a variant: an expensive
    // finest run is made once and every later study compares against it. Excludes `reference`.
    std::optional<std::filesystem::path> referenceRun;
    std::optional<double> endTime;        // --end for every variant
    std::filesystem::path outDir;         // default out/study_<case folder name>
    int threads = 0;                      // passed as --threads when > 0
    std::filesystem::path executable = "/proc/self/exe";
    bool quiet = false;                   // no per-variant lines on stdout
    double progressInterval_s = 30.0;     // the running variant's progress line every this many wall s; 0: none
};

// The runner that starts `executable run CASE --set ... --out DIR --progress-interval S` (stdout and
// stderr into the variant's folder) and waits for it, printing the variant's latest progress line on stdout
// every progressInterval_s unless quiet.
VariantRunner childProcessRunner(const StudyOptions& options);

struct StudyResult {
    std::filesystem::path outDir;
    int failedVariants = 0;
    bool plotWritten = false;
    std::string plotMessage;   // why there is no plot
};

// Runs the study. Throws InputError for bad options (unknown reference, a reference run without a readable
// summary.json); a failed variant is not an error.
StudyResult runStudy(const StudyOptions& options, const VariantRunner& runner = {});

} // namespace cgdem::io
