// Output that cannot be written: an output folder that cannot be
// created, a file in it that cannot be replaced, and a write that runs out of room each stop the command
// with exit 1 and one stderr line naming the path and the operating system's reason; the checkpoints of
// an earlier run in the same folder survive and still restart. Tests run as root, which permission bits
// do not stop, so unwritable paths are made from paths below a regular file and from /proc.
#include <sys/mount.h>

#include <cerrno>
#include <cstring>

#include "CliRun.hpp"

using namespace cgdem::inputtest;

namespace {

const std::string kCase = R"([mesh]
file = "mesh.msh"

[boundary.walls]
type = "wall"

[particles]
density = 2500
diameter = 0.02
count = 40
count_of = "parcels"
fill = "box [0.05,0.05,0.05] [0.3,0.3,0.3]"

[time]
end = 0.004

[output]
vtk_interval = 0.002
checkpoint_interval = 0.002
)";

std::string quoted(const fs::path& path) { return shellQuote(path.string()); }

fs::path caseWithFile(const std::string& name) {
    const fs::path dir = makeCase("output_" + name, kCase);
    write(dir / "somefile", "a regular file, not a folder\n");
    return dir;
}

} // namespace

TEST(OutputFolder, BelowARegularFile) {
    const fs::path dir = caseWithFile("below_file");
    const fs::path out = dir / "somefile" / "out";
    const std::string reason = std::strerror(ENOTDIR);
    expectRefused(runCgdem("run " + quoted(dir) + " --quiet --out " + quoted(out)),
                  {"error: " + out.string() + ": cannot create the output folder", reason}, "run");
    expectRefused(runCgdem("mesh " + quoted(dir) + " --out " + quoted(out)),
                  {"error: " + out.string() + ": cannot create the output folder", reason}, "mesh");
    expectRefused(runCgdem("study " + quoted(dir) + " --vary particles.friction=0.1,0.2 --end 0.002 --out " + quoted(out)),
                  {"error: " + out.string() + ": cannot create the study folder", reason}, "study");
}

TEST(OutputFolder, IsARegularFile) {
    const fs::path dir = caseWithFile("is_file");
    const fs::path out = dir / "somefile";
    expectRefused(runCgdem("run " + quoted(dir) + " --quiet --out " + quoted(out)), {"error: " + out.string() + ": "}, "run");
    EXPECT_EQ(readWholeFile(out), "a regular file, not a folder\n");
}

TEST(OutputFolder, InsideProc) {
    const fs::path dir = caseWithFile("proc");
    const fs::path out = "/proc/cgdem_out_test";
    expectRefused(runCgdem("run " + quoted(dir) + " --quiet --out " + quoted(out)),
                  {"error: " + out.string() + ": cannot create the output folder"}, "/proc");
}

TEST(OutputFiles, FolderWhereTheLogGoes) {
    const fs::path dir = caseWithFile("log_folder");
    const fs::path out = dir / "out";
    fs::create_directories(out / "log.txt");
    expectRefused(runCgdem("run " + quoted(dir) + " --quiet --out " + quoted(out)),
                  {"error: " + (out / "log.txt").string() + ": "}, "log.txt is a folder");
}

TEST(OutputFiles, FolderWhereTheSeriesGoes) {
    const fs::path dir = caseWithFile("pvd_folder");
    const fs::path out = dir / "out";
    fs::create_directories(out / "case.pvd" / "x");
    expectRefused(runCgdem("run " + quoted(dir) + " --quiet --out " + quoted(out)),
                  {"error: " + (out / "case.pvd").string() + ": ", std::strerror(EISDIR)}, "case.pvd is a folder");
}

// A file-size limit makes write() fail with EFBIG part-way through a file: the same path through the code
// as a full disk (ENOSPC), reachable without root or a small file system.
TEST(DiskFull, FileSizeLimitStopsTheRunAndKeepsTheLastGoodCheckpoint) {
    const fs::path dir = caseWithFile("file_limit");
    const fs::path out = dir / "out";
    const Outcome first = runCgdem("run " + quoted(dir) + " --quiet --out " + quoted(out));
    ASSERT_EQ(first.exitCode, 0) << first.err;
    const std::string a = readWholeFile(out / "checkpoint_a.bin"), b = readWholeFile(out / "checkpoint_b.bin");
    ASSERT_GT(a.size(), 8u * 1024u) << "the limit below must be smaller than a checkpoint";
    // The restart from b writes its first checkpoint into a: that write must fail and leave a as it was.
    const Outcome full = runCgdem("run " + quoted(dir) + " --quiet --end 0.008 --out " + quoted(out) + " --restart " +
                                      quoted(out / "checkpoint_b.bin"),
                                  {.fileSizeKiB = 8});
    expectRefused(full, {"error: " + out.string() + "/", std::strerror(EFBIG)}, "file-size limit");
    EXPECT_EQ(readWholeFile(out / "checkpoint_a.bin"), a);
    EXPECT_EQ(readWholeFile(out / "checkpoint_b.bin"), b);
    for (const auto& entry : fs::directory_iterator(out))
        EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << "left behind: " << entry.path();
    // Both still restart.
    for (const char* name : {"checkpoint_a.bin", "checkpoint_b.bin"}) {
        const fs::path again = dir / (std::string("again_") + name);
        fs::remove_all(again);
        const Outcome restart = runCgdem("run " + quoted(dir) + " --quiet --end 0.006 --out " + quoted(again) + " --restart " +
                                         quoted(out / name));
        EXPECT_EQ(restart.exitCode, 0) << name << ": " << restart.err;
    }
}

// A real full disk: a 96 KiB tmpfs mounted in a private mount namespace (unshare -m) of the shell that
// runs cgdem, so nothing outside the test sees it. Needs root (CI and the developers' machines run as
// root); the test fails rather than skips where it cannot mount. In a root entered with chroot, "/" is no
// mount point and unshare cannot make it private ("cannot change root filesystem propagation"); there the
// namespace keeps the propagation it inherits and the shell unmounts the tmpfs itself when cgdem ends.
TEST(DiskFull, FullFileSystemStopsTheRunNamingTheFile) {
    const fs::path dir = caseWithFile("tmpfs");
    const fs::path mountPoint = dir / "small_fs", copy = dir / "copy";
    fs::create_directories(mountPoint);
    fs::remove_all(copy);
    // The run writes into the small file system; the shell copies what is left to `copy` before the
    // namespace (and with it the mount) goes away.
    const std::string prefix = "mount -t tmpfs -o size=96k cgdem_test " + quoted(mountPoint) + " || exit 99; ";
    const bool privateNamespace = std::system("unshare -m /bin/true 2>/dev/null") == 0;
    const std::string unmount = privateNamespace ? "" : "; umount " + quoted(mountPoint);
    const std::string after = "; code=$?; cp -r " + quoted(mountPoint) + " " + quoted(copy) + unmount + "; exit $code";
    const std::string script = "ulimit -v 4194304; " + prefix + "timeout -s KILL 60 " + shellQuote(CGDEM_BINARY) + " run " +
                               quoted(dir) + " --quiet --end 0.02 --out " + quoted(mountPoint / "out") + " 2>" +
                               quoted(dir / "stderr.txt") + after;
    const std::string unshare = privateNamespace ? "unshare -m" : "unshare -m --propagation unchanged";
    const int status = std::system((unshare + " /bin/sh -c " + shellQuote(script)).c_str());
    ASSERT_TRUE(WIFEXITED(status));
    ASSERT_NE(WEXITSTATUS(status), 99) << "could not mount a tmpfs (not root?)";
    Outcome outcome;
    outcome.exitCode = WEXITSTATUS(status);
    outcome.signalled = outcome.exitCode > 128;
    outcome.err = readWholeFile(dir / "stderr.txt");
    expectRefused(outcome, {"error: " + (mountPoint / "out").string() + "/", std::strerror(ENOSPC)}, "full tmpfs");
    // Whatever checkpoint the run wrote before the disk filled up is complete: it restarts.
    int restarted = 0;
    for (const char* name : {"checkpoint_a.bin", "checkpoint_b.bin"}) {
        if (!fs::exists(copy / "out" / name)) continue;
        const Outcome restart = runCgdem("run " + quoted(dir) + " --quiet --end 0.03 --out " + quoted(dir / (std::string("r_") + name)) +
                                         " --restart " + quoted(copy / "out" / name));
        EXPECT_EQ(restart.exitCode, 0) << name << ": " << restart.err;
        ++restarted;
    }
    EXPECT_GT(restarted, 0) << "the small file system held no checkpoint; make it larger";
}
