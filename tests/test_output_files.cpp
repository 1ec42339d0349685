// Output files (atomic_file.h, output_target.h, temporary_files.h): through symbolic links,
// in place for devices, "-" for standard output, staged outputs that appear together, and
// temporaries removed when a signal ends the process.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "dfnkit/io/atomic_file.h"
#include "dfnkit/io/output_target.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/io/temporary_files.h"

namespace fs = std::filesystem;
using namespace dfn::io;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(DFNKIT_TEST_SCRATCH) / "output_files" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

std::size_t entries(const fs::path& d) { return std::size_t(std::distance(fs::directory_iterator(d), {})); }

}  // namespace

TEST_CASE("resolve_output: -, links followed, devices and FIFOs in place") {
  const fs::path d = scratch("resolve");
  CHECK(resolve_output("-").kind == OutputKind::Stdout);
  CHECK(resolve_output((d / "new.msh").string()).kind == OutputKind::File);
  fs::create_symlink("sub/target.msh", d / "link.msh");
  fs::create_symlink("link.msh", d / "link2.msh");
  const OutputTarget t = resolve_output((d / "link2.msh").string());
  CHECK(t.kind == OutputKind::File);
  CHECK(fs::path(t.path).lexically_normal() == (d / "sub/target.msh").lexically_normal());
  CHECK(resolve_output("/dev/null").kind == OutputKind::Special);
  REQUIRE(::mkfifo((d / "fifo").c_str(), 0600) == 0);
  CHECK(resolve_output((d / "fifo").string()).kind == OutputKind::Special);
  CHECK_THROWS_AS(resolve_output(d.string()), FileError);
  fs::create_symlink("loop_b", d / "loop_a");
  fs::create_symlink("loop_a", d / "loop_b");
  CHECK_THROWS_WITH(resolve_output((d / "loop_a").string()), Catch::Contains("too many levels of symbolic links"));
}

TEST_CASE("AtomicOutputFile writes through a link, keeps it, and leaves nothing else") {
  const fs::path d = scratch("atomic");
  {
    std::ofstream(d / "target.txt") << "old";
  }
  fs::create_symlink("target.txt", d / "link.txt");
  AtomicOutputFile f((d / "link.txt").string());
  f.stream() << "new";
  f.commit();
  CHECK(fs::is_symlink(d / "link.txt"));
  CHECK(slurp(d / "target.txt") == "new");
  CHECK(entries(d) == 2);
  {
    AtomicOutputFile dev("/dev/null");
    dev.stream() << "into the void";
    dev.commit();
  }
  CHECK(fs::is_character_file("/dev/null"));
  {
    AtomicOutputFile abandoned((d / "abandoned.txt").string());
    abandoned.stream() << "half";
  }
  CHECK(entries(d) == 2);
}

TEST_CASE("StagedOutput: a missing directory fails at construction, nothing appears before commit") {
  const fs::path d = scratch("staged");
  CHECK_THROWS_WITH(StagedOutput((d / "missing/out.json").string()), Catch::Contains("cannot write into its directory"));
  {
    StagedOutput a((d / "a.txt").string()), b((d / "b.txt").string());
    CHECK(entries(d) == 0);  // nothing on disk while the run works (a SIGKILL leaves nothing)
    std::ofstream(a.write_path()) << "A";
    std::ofstream(b.write_path()) << "B";
    CHECK_FALSE(fs::exists(d / "a.txt"));
    a.commit();
    b.commit();
  }
  CHECK(slurp(d / "a.txt") == "A");
  CHECK(slurp(d / "b.txt") == "B");
  {
    StagedOutput c((d / "c.txt").string());
    std::ofstream(c.write_path()) << "C";
  }  // not committed
  CHECK_FALSE(fs::exists(d / "c.txt"));
  CHECK(entries(d) == 2);
  StagedOutput never((d / "never.txt").string());
  CHECK_THROWS_WITH(never.commit(), Catch::Contains("nothing was written"));
  CHECK_FALSE(fs::exists(d / "never.txt"));
  // A writer that needs a file, for a device: staged in TMPDIR and copied there.
  StagedOutput dev("/dev/null", true);
  CHECK(dev.write_path() != "/dev/null");
  std::ofstream(dev.write_path()) << "copied";
  dev.commit();
  CHECK(fs::is_character_file("/dev/null"));
}

TEST_CASE("remove_temporaries_on_signals: a registered temporary is removed and the process dies of the signal") {
  const fs::path d = scratch("signal");
  const std::string tmp = (d / "x.tmp-1").string(), kept = (d / "kept").string();
  for (int sig : {SIGTERM, SIGINT}) {
    std::ofstream(tmp) << "partial";
    std::ofstream(kept) << "not registered";
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      remove_temporaries_on_signals();
      const int h = register_temporary(tmp);
      if (h < 0) ::_exit(10);
      ::raise(sig);
      ::_exit(11);  // not reached
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    CHECK(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == sig);
    CHECK_FALSE(fs::exists(tmp));
    CHECK(fs::exists(kept));
  }
  // Unregistered: left alone.
  std::ofstream(tmp) << "partial";
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    remove_temporaries_on_signals();
    unregister_temporary(register_temporary(tmp));
    ::raise(SIGTERM);
    ::_exit(11);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  CHECK(WTERMSIG(status) == SIGTERM);
  CHECK(fs::exists(tmp));
}
