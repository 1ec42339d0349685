// dfnconvert's output paths: symbolic links written through, devices and FIFOs written in
// place, "-" for standard output, several outputs together or not at all, no temporary left
// by a signal.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "support/run_dfnconvert.h"

extern char** environ;

namespace fs = std::filesystem;
using namespace dfn::test_cli;

namespace {

const char* kOneFracture = "0.1,0.1,0.5,0.9,0.1,0.5,0.9,0.9,0.5,0.1,0.9,0.5\n";

// Files in `d` whose name holds ".tmp-" (what a temporary is called).
std::vector<std::string> temporaries(const fs::path& d) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(d))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) found.push_back(e.path().string());
  return found;
}

std::string mesh_args(const fs::path& d) {
  write_file(d / "f.csv", kOneFracture);
  return "mesh --box 0,0,0,1,1,1 --cells 2,2,2 --fractures " + q(d / "f.csv");
}

}  // namespace

TEST_CASE("dfnconvert writes through a symbolic link and keeps the link") {
  const fs::path d = scratch("out_symlink");
  write_file(d / "target.msh", "old contents\n");
  fs::create_directory(d / "real");
  fs::create_symlink("target.msh", d / "link.msh");
  fs::create_symlink("real/stats_target.json", d / "stats.json");  // dangling: the target is created
  const Run r = run(mesh_args(d) + " -o " + q(d / "link.msh") + " --stats " + q(d / "stats.json"));
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK(fs::is_symlink(d / "link.msh"));
  CHECK(fs::is_symlink(d / "stats.json"));
  CHECK_THAT(read_file(d / "target.msh"), Catch::StartsWith("$MeshFormat"));
  CHECK_THAT(read_file(d / "real/stats_target.json"), Catch::Contains("\"seconds\""));
  CHECK(run("check " + q(d / "link.msh")).code == 0);
  CHECK(temporaries(d).empty());
  CHECK(temporaries(d / "real").empty());
  // convert and the Exodus writer (which stages a whole file) do the same.
  fs::create_symlink("target.exo", d / "link.exo");
  const Run e = run("convert " + q(d / "target.msh") + " " + q(d / "link.exo"));
  INFO(e.out);
  REQUIRE(e.code == 0);
  CHECK(fs::is_symlink(d / "link.exo"));
  CHECK(fs::is_regular_file(d / "target.exo"));
  CHECK(run("check " + q(d / "link.exo")).code == 0);
}

TEST_CASE("dfnconvert writes devices and FIFOs in place") {
  const fs::path d = scratch("out_device");
  write_file(d / "f.csv", kOneFracture);
  // /dev/null stays a character device, also when the tests run as root.
  for (const std::string fmt : {"msh41", "vtu", "exo"}) {
    const Run r = run(mesh_args(d) + " -o /dev/null --format " + fmt + " --stats /dev/null");
    INFO(fmt << ": " << r.out);
    CHECK(r.code == 0);
    CHECK(fs::is_character_file("/dev/null"));
  }
  // /dev/stdout on a pipe: a link to a link to "pipe:[N]", written in place.
  const Run p = run_shell(std::string(DFNCONVERT) + " " + mesh_args(d) + " -o /dev/stdout --format msh41 2>/dev/null | cat > " +
                          q(d / "from_pipe.msh"));
  CHECK(p.code == 0);
  CHECK(run("check " + q(d / "from_pipe.msh")).code == 0);
  REQUIRE(::mkfifo((d / "pipe.msh").c_str(), 0600) == 0);
  const Run f = run_shell("cat " + q(d / "pipe.msh") + " > " + q(d / "copy.msh") + " & " + DFNCONVERT + " " +
                          mesh_args(d) + " -o " + q(d / "pipe.msh") + "; wait");
  INFO(f.out);
  CHECK(f.code == 0);
  CHECK(fs::is_fifo(d / "pipe.msh"));
  CHECK(run("check " + q(d / "copy.msh")).code == 0);
  CHECK(temporaries(d).empty());
}

TEST_CASE("dfnconvert: - is standard output for meshes and --stats") {
  const fs::path d = scratch("out_stdout");
  const std::string args = mesh_args(d);
  const Run m = run_shell("cd " + q(d) + " && " + DFNCONVERT + " " + args + " -o - > mesh_from_stdout.msh");
  INFO(m.out);
  REQUIRE(m.code == 0);
  CHECK_THAT(m.out, Catch::Contains("standard output:"));
  CHECK(run("check " + q(d / "mesh_from_stdout.msh")).code == 0);
  const Run s = run_shell("cd " + q(d) + " && " + DFNCONVERT + " " + args + " -o out.vtu --stats - > s.json");
  INFO(s.out);
  REQUIRE(s.code == 0);
  CHECK_THAT(read_file(d / "s.json"), Catch::StartsWith("{") && Catch::Contains("\"seconds\""));
  CHECK_FALSE(fs::exists(d / "-"));
  const Run x = run_shell("cd " + q(d) + " && " + DFNCONVERT + " convert out.vtu - --format exo > out.exo");
  INFO(x.out);
  REQUIRE(x.code == 0);
  CHECK(run("check " + q(d / "out.exo")).code == 0);
  CHECK_FALSE(fs::exists(d / "-"));
  // Two outputs to one place is a usage error, before any work.
  const Run both = run(args + " -o - --stats -");
  CHECK(both.code == 2);
  CHECK_THAT(both.out, Catch::Contains("--stats") && Catch::Contains("same place"));
  const Run same = run(args + " -o " + q(d / "a.json") + " --stats " + q(d / "a.json"));
  CHECK(same.code == 2);
  CHECK_FALSE(fs::exists(d / "a.json"));
}

TEST_CASE("dfnconvert writes no output unless every output can be written") {
  const fs::path d = scratch("out_all_or_nothing");
  const Run r = run(mesh_args(d) + " -o " + q(d / "mesh.msh") + " --stats " + q(d / "no_such_dir/s.json"));
  INFO(r.out);
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Catch::Contains("no_such_dir/s.json: cannot write into its directory"));
  CHECK_FALSE(fs::exists(d / "mesh.msh"));
  CHECK(temporaries(d).empty());
  // The other way round: a missing directory for the mesh writes no --stats.
  const Run m = run(mesh_args(d) + " -o " + q(d / "no_such_dir/m.msh") + " --stats " + q(d / "s.json"));
  CHECK(m.code == 1);
  CHECK_FALSE(fs::exists(d / "s.json"));
  CHECK(temporaries(d).empty());
  // A directory as an output is refused, naming it.
  const Run dir = run(mesh_args(d) + " -o " + q(d));
  CHECK(dir.code == 1);
  CHECK_THAT(dir.out, Catch::Contains("is a directory"));
}

namespace {

// Starts dfnconvert ARGS with DFNKIT_TEST_HOLD_OUTPUT (the writer's test hook: it pauses
// before renaming a temporary), sends `sig` once it pauses, and returns the wait status.
int interrupted_run(const std::vector<std::string>& args, const fs::path& log, int sig) {
  std::vector<std::string> argv_s = {DFNCONVERT};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::setenv("DFNKIT_TEST_HOLD_OUTPUT", "60", 1);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, DFNCONVERT, &fa, nullptr, argv.data(), environ);
  ::unsetenv("DFNKIT_TEST_HOLD_OUTPUT");
  posix_spawn_file_actions_destroy(&fa);
  REQUIRE(rc == 0);
  // Bounded wait for the pause: 3000 x 10 ms.
  bool holding = false;
  for (int i = 0; i < 3000 && !holding; ++i) {
    holding = read_file(log).find("holding ") != std::string::npos;
    if (!holding) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  INFO(read_file(log));
  CHECK(holding);
  ::kill(pid, sig);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

}  // namespace

TEST_CASE("dfnconvert removes its temporaries on SIGTERM and SIGINT and dies of the signal") {
  const fs::path d = scratch("out_signal");
  write_file(d / "f.csv", kOneFracture);
  for (int sig : {SIGTERM, SIGINT}) {
    const std::vector<std::string> args = {"mesh",    "--box", "0,0,0,1,1,1",           "--cells", "2,2,2",
                                           "--fractures", (d / "f.csv").string(), "-o", (d / "m.vtu").string(),
                                           "--stats", (d / "s.json").string()};
    const int status = interrupted_run(args, d.parent_path() / "signal.log", sig);
    CHECK(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == sig);
    CHECK(temporaries(d).empty());
    CHECK_FALSE(fs::exists(d / "m.vtu"));
    CHECK_FALSE(fs::exists(d / "s.json"));
  }
}
