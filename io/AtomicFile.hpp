#pragma once
// Atomic file output: every file cgdem writes appears under its final name either complete or not at all,
// so ParaView, a post-processing script or a restart never reads a half-written file (and a crash or a
// full disk mid-write leaves the previous version in place). The recipe is the POSIX one: write a temp
// file in the same folder (rename is only atomic within one file system), flush and fsync it, rename it
// onto the final name, then fsync the folder so the rename itself survives a power loss.
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string_view>

namespace cgdem::io {

// Output could not be written (unwritable or missing folder, disk full, I/O error). The message starts
// with the final path and ends with the operating system's reason (strerror) where there is one.
class OutputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Creates `folder` and its parents if missing; throws OutputError "<folder>: cannot create the <what>:
// <reason>" when it cannot (a path below a regular file, a read-only or full file system).
void createOutputFolder(const std::filesystem::path& folder, std::string_view what = "output folder");

// Writes `contents` to `path` atomically. Throws OutputError on any failure, leaving no temp file.
void writeFileAtomically(const std::filesystem::path& path, std::string_view contents);

// For writers that insist on opening a file by name (VTK): `writeTemp` is called with a temp path in the
// same folder (already created, empty) and must write the whole file there, throwing on failure. The temp
// file is then fsynced and renamed onto `path`. If `writeTemp` throws, the temp file is removed and the
// exception propagates unchanged; `path` is untouched.
void writeFileAtomicallyWith(const std::filesystem::path& path,
                             const std::function<void(const std::filesystem::path& tempPath)>& writeTemp);

} // namespace cgdem::io
