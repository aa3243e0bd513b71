// Staged outputs renamed all or none, file identity, the cleanup of
// temporary files on signals, and private folders (core/files.hpp).
#include "core/files.hpp"
#include "proclod/diagnostics.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace {

using namespace proclod;
namespace fs = std::filesystem;
using proclod::test::read_file;

void put(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

std::vector<std::string> names_in(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

TEST(StagedFiles, AFailedRenameMidwayPutsBackWhatTheEarlierOnesReplaced) {
    const fs::path d = proclod::test::fresh_temp_dir("core", "staged_undo");
    put(d / "a.txt", "old a");
    Diagnostics diags;
    StagedFiles staged;
    ASSERT_TRUE(staged.add((d / "a.txt").string(), {"new a"}, diags));
    ASSERT_TRUE(staged.add((d / "b.txt").string(), {"new b"}, diags));
    ASSERT_TRUE(staged.add((d / "c.txt").string(), {"new c"}, diags));
    // c's temporary file vanishes: its rename fails after a and b were renamed.
    for (const std::string& n : names_in(d))
        if (n.rfind("c.txt.tmp.", 0) == 0) fs::remove(d / n);
    EXPECT_FALSE(staged.commit(diags));
    EXPECT_TRUE(diags.has_errors());
    EXPECT_EQ(read_file(d / "a.txt"), "old a");
    EXPECT_EQ(names_in(d), std::vector<std::string>{"a.txt"});  // no b, no temporary file, no backup
    fs::remove_all(d);
}

TEST(StagedFiles, AFolderInATargetsPlaceFailsBeforeAnyRename) {
    const fs::path d = proclod::test::fresh_temp_dir("core", "staged_folder");
    fs::create_directory(d / "f_2.glb");
    Diagnostics diags;
    StagedFiles staged;
    ASSERT_TRUE(staged.add((d / "f_0.glb").string(), {"0"}, diags));
    ASSERT_TRUE(staged.add((d / "f_2.glb").string(), {"2"}, diags));
    EXPECT_FALSE(staged.commit(diags));
    EXPECT_EQ(names_in(d), std::vector<std::string>{"f_2.glb"});
    fs::remove_all(d);
}

TEST(StagedFiles, CommitReplacesEveryTargetAndLeavesNoTemporaryFile) {
    const fs::path d = proclod::test::fresh_temp_dir("core", "staged_ok");
    put(d / "a.txt", "old");
    Diagnostics diags;
    StagedFiles staged;
    ASSERT_TRUE(staged.add((d / "a.txt").string(), {"ne", "w"}, diags));
    ASSERT_TRUE(staged.add((d / "b.txt").string(), {"b"}, diags));
    EXPECT_EQ(staged.targets().size(), 2u);
    ASSERT_TRUE(staged.commit(diags));
    EXPECT_EQ(read_file(d / "a.txt"), "new");
    EXPECT_EQ(names_in(d), (std::vector<std::string>{"a.txt", "b.txt"}));
    fs::remove_all(d);
}

TEST(FileIdentity, SameFileByInodeAndByCanonicalPath) {
    const fs::path d = proclod::test::fresh_temp_dir("core", "identity");
    put(d / "r.cga", "x");
    fs::create_hard_link(d / "r.cga", d / "hard.cga");
    fs::create_symlink(d / "r.cga", d / "soft.cga");
    fs::create_directory(d / "sub");
    EXPECT_TRUE(same_file((d / "r.cga").string(), (d / "hard.cga").string()));
    EXPECT_TRUE(same_file((d / "r.cga").string(), (d / "soft.cga").string()));
    EXPECT_TRUE(same_file((d / "r.cga").string(), (d / "sub" / ".." / "r.cga").string()));
    // Files not written yet: the same by their canonical path.
    EXPECT_TRUE(same_file((d / "new.glb").string(), (d / "sub" / ".." / "." / "new.glb").string()));
    EXPECT_FALSE(same_file((d / "new.glb").string(), (d / "r.cga").string()));
    EXPECT_FALSE(same_file((d / "new.glb").string(), (d / "new2.glb").string()));
    fs::remove_all(d);
}

// A forked child registers files and a private folder, then gets `sig`.
TEST(SignalCleanup, RegisteredFilesAndFoldersAreRemovedAndTheSignalEndsTheProcess) {
    const fs::path d = proclod::test::fresh_temp_dir("core", "signal");
    for (int sig : {SIGTERM, SIGINT}) {
        const fs::path file = d / ("x.glb.tmp.1." + std::to_string(sig));
        const fs::path folder = d / ("private" + std::to_string(sig));
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0) {
            install_cleanup_on_signals();
            put(file, "partial");
            fs::create_directory(folder);
            for (int i = 0; i < 50; ++i) put(folder / ("img" + std::to_string(i) + ".png"), "png");
            register_cleanup_path(file.string());
            register_cleanup_path(folder.string(), true);
            ::raise(sig);
            ::_exit(0);  // not reached: the signal ends the process
        }
        int status = 0;
        ASSERT_EQ(::waitpid(child, &status, 0), child);
        ASSERT_TRUE(WIFSIGNALED(status)) << status;
        EXPECT_EQ(WTERMSIG(status), sig);
        EXPECT_FALSE(fs::exists(file));
        EXPECT_FALSE(fs::exists(folder));
    }
    EXPECT_TRUE(names_in(d).empty());
    fs::remove_all(d);
}

TEST(SignalCleanup, UnregisteredPathsAreLeftAlone) {
    const fs::path d = proclod::test::fresh_temp_dir("core", "signal_keep");
    const fs::path file = d / "kept.glb";
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        install_cleanup_on_signals();
        put(file, "whole");
        unregister_cleanup_path(register_cleanup_path(file.string()));
        ::raise(SIGTERM);
        ::_exit(0);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM);
    EXPECT_EQ(read_file(file), "whole");
    fs::remove_all(d);
}

TEST(PrivateFolder, IsRemovedWithItsFilesAndDeadProcessesFoldersAreSwept) {
    const fs::path tmp = fs::temp_directory_path();
    // A folder of a process that is not running (pid 2^22 + 1 is above Linux's pid_max default).
    const fs::path dead = tmp / "proclod-coretest-4194305-abcdef";
    fs::create_directories(dead);
    put(dead / "left.png", "x");
    std::string path;
    {
        PrivateFolder folder("coretest");
        path = folder.path();
        ASSERT_FALSE(path.empty());
        EXPECT_EQ(fs::path(path).parent_path(), tmp);
        put(fs::path(path) / "a.png", "a");
        EXPECT_FALSE(fs::exists(dead));
    }
    EXPECT_FALSE(fs::exists(path));
}

TEST(StaleTemporaryFiles, ThoseOfDeadWritersGoSooner) {
    const fs::path d = proclod::test::fresh_temp_dir("core", "stale_dead");
    const auto age = [&](const std::string& name, int seconds) {
        put(d / name, "x");
        fs::last_write_time(d / name, fs::file_time_type::clock::now() - std::chrono::seconds(seconds));
    };
    age("out.glb.tmp.4194305.0", kDeadWriterTempSeconds + 5);                             // dead writer: removed
    age("out.glb.tmp." + std::to_string(::getpid()) + ".0", kDeadWriterTempSeconds + 5);  // live: kept
    age("out.glb.tmp.4194305.1", 1);                                                      // too recent: kept
    EXPECT_EQ(remove_stale_temp_files(d.string()), 1);
    EXPECT_FALSE(fs::exists(d / "out.glb.tmp.4194305.0"));
    EXPECT_EQ(names_in(d).size(), 2u);
    fs::remove_all(d);
}

}  // namespace
