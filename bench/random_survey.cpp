// random_survey: the random survey of issue 10's goals (not a timing benchmark). Meshes RUNS
// networks of bench/survey_network.h (every cell type and limit, 1 to 4 cells per axis, 1 to
// 10 convex polygons, TolDist 0 to 0.1 h, TolAngle 0 to 15 degrees, near-degenerate
// placements in about half of them), each in a forked child under alarm() and RLIMIT_AS, so
// that a crash, an abort, a hang or a memory blow-up is recorded, not fatal. Outcomes as
// bench/survey_outcome.h defines them; the goal is 0 of every one but ok. Deterministic for a
// seed (apart from time-outs, which depend on the machine). Supersedes random_networks.
//
//   random_survey RUNS SEED [--first R] [--only R] [--timeout S] [--memory-mb M]
//                 [--dump DIR] [--dump-only OUTCOMES] [-v] [--list]
//
//   --first R      survey networks R .. R+RUNS-1 (default 0)
//   --only R       network R alone (RUNS is ignored): the replay of one failure
//   --timeout S    seconds per network (default 60), --memory-mb M address space (default 4096)
//   --dump DIR     for every network that is not ok, DIR/s<SEED>_r<R>.json (the thesis' JSON:
//                  PZGenGrid box, TolDist, TolAngle, each fracture with its limit; replay with
//                  `dfnconvert mesh DIR/s<SEED>_r<R>.json -o out.msh`) and .csv (the polygons,
//                  first row the box; with dfnconvert the limits become --limit's)
//   --dump-only L  dump only these outcomes (comma-separated names, e.g. refused,invalid,error)
//   -v             one line per network that is not ok, with its replay command
//   --list         print each network's description and do not mesh
//
// Exit code: 0 when the survey ran (whatever it found), 2 on a usage error.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "survey_network.h"
#include "survey_outcome.h"

using namespace dfn;
using dfn::survey::Outcome;
using dfn::survey::Result;

namespace {

struct Options {
  int runs = 0, first = 0, only = -1;
  std::uint64_t seed = 0;
  unsigned timeout = 60;
  long memory_mb = 4096;
  std::string dump, dump_only;
  bool verbose = false, list = false;
};

int usage(const char* why) {
  std::fprintf(stderr,
               "random_survey: %s\nusage: random_survey RUNS SEED [--first R] [--only R] [--timeout S] "
               "[--memory-mb M] [--dump DIR] [--dump-only OUTCOMES] [-v] [--list]\n",
               why);
  return 2;
}

bool parse(int argc, char** argv, Options& o) {
  if (argc < 3) return false;
  o.runs = std::atoi(argv[1]);
  o.seed = std::strtoull(argv[2], nullptr, 10);
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    if (a == "-v") o.verbose = true;
    else if (a == "--list") o.list = true;
    else if (a == "--first" && more) o.first = std::atoi(argv[++i]);
    else if (a == "--only" && more) o.only = std::atoi(argv[++i]);
    else if (a == "--timeout" && more) o.timeout = unsigned(std::atoi(argv[++i]));
    else if (a == "--memory-mb" && more) o.memory_mb = std::atol(argv[++i]);
    else if (a == "--dump" && more) o.dump = argv[++i];
    else if (a == "--dump-only" && more) o.dump_only = "," + std::string(argv[++i]) + ",";
    else return false;
  }
  return o.runs >= 0 && o.timeout > 0 && o.memory_mb > 0;
}

// Runs evaluate() in a child: its result comes back as one line through a pipe; a child
// that dies instead is classified by its signal.
Result run_forked(const survey::Network& net, const Options& o) {
  int fd[2];
  if (pipe(fd) != 0) {
    std::perror("pipe");
    std::exit(3);
  }
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("fork");
    std::exit(3);
  }
  if (pid == 0) {
    close(fd[0]);
    const rlim_t bytes = rlim_t(o.memory_mb) << 20;
    const rlimit lim{bytes, bytes};
    setrlimit(RLIMIT_AS, &lim);
    alarm(o.timeout);
    const std::string line = survey::evaluate(net).to_line() + "\n";
    std::size_t done = 0;
    while (done < line.size()) {  // bounded: each write makes progress or fails
      const ssize_t w = write(fd[1], line.data() + done, line.size() - done);
      if (w <= 0) _exit(4);
      done += std::size_t(w);
    }
    _exit(0);
  }
  close(fd[1]);
  std::string text;
  char buf[4096];
  for (;;) {  // until the child closes the pipe (it exits, or is killed by its alarm)
    const ssize_t n = read(fd[0], buf, sizeof buf);
    if (n > 0) text.append(buf, std::size_t(n));
    else if (n == 0 || errno != EINTR) break;
  }
  close(fd[0]);
  int status = 0;
  rusage ru{};
  while (wait4(pid, &status, 0, &ru) < 0 && errno == EINTR) {
  }
  Result r;
  const bool parsed = Result::from_line(text, r);
  r.peak_rss_kb = ru.ru_maxrss;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && parsed) return r;
  r = Result{};
  r.peak_rss_kb = ru.ru_maxrss;
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    r.outcome = sig == SIGALRM ? Outcome::Timeout : Outcome::Crash;
    r.message = sig == SIGALRM ? "no result after " + std::to_string(o.timeout) + " s"
                               : std::string("killed by signal ") + strsignal(sig);
  } else {
    r.outcome = Outcome::Crash;
    r.message = "exit code " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + " without a result";
  }
  return r;
}

const char* json_limit(FractureLimit l) {
  return l == FractureLimit::Recovered ? "Erecovered" : l == FractureLimit::Extended ? "Eextended" : "Etruncated";
}

const char* mmesh_type(CellType t) {
  switch (t) {
    case CellType::Tetrahedron: return "ETetrahedral";
    case CellType::Prism: return "EPrismatic";
    case CellType::Pyramid: return "EPyramidal";
    default: return "EHexahedral";
  }
}

// DIR/s<seed>_r<run>.json (exact replay with dfnconvert) and .csv (polygons, box first).
void dump(const survey::Network& net, const std::string& dir) {
  const std::string base = dir + "/s" + std::to_string(net.seed) + "_r" + std::to_string(net.run);
  const auto& b = net.box;
  char line[256];
  std::ofstream js(base + ".json");
  js << "{\n  \"PZGenGrid\": {\n";
  std::snprintf(line, sizeof line, "    \"minX\": [%.17g, %.17g, %.17g],\n    \"maxX\": [%.17g, %.17g, %.17g],\n",
                b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z);
  js << line << "    \"MMeshType\": \"" << mmesh_type(b.type) << "\",\n";
  js << "    \"Nels\": [" << b.cells[0] << ", " << b.cells[1] << ", " << b.cells[2] << "]\n  },\n";
  std::snprintf(line, sizeof line, "  \"TolDist\": %.17g,\n  \"TolAngle\": %.17g,\n", net.tol_dist, net.tol_angle);
  js << line << "  \"Fractures\": [\n";
  std::ofstream csv(base + ".csv");
  std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", b.min.x, b.min.y, b.min.z, b.max.x,
                b.max.y, b.max.z);
  csv << line;
  const auto& list = net.fractures.fractures;
  for (std::size_t k = 0; k < list.size(); ++k) {
    js << "    {\"Index\": " << list[k].index << ", \"Limit\": \"" << json_limit(list[k].limit) << "\", \"Nodes\": [";
    for (std::size_t j = 0; j < list[k].corners.size(); ++j) {
      const auto& p = list[k].corners[j];
      std::snprintf(line, sizeof line, "%s[%.17g, %.17g, %.17g]", j ? ", " : "", p.x, p.y, p.z);
      js << line;
      std::snprintf(line, sizeof line, "%s%.17g,%.17g,%.17g", j ? "," : "", p.x, p.y, p.z);
      csv << line;
    }
    js << "]}" << (k + 1 < list.size() ? "," : "") << "\n";
    csv << "\n";
  }
  js << "  ]\n}\n";
}

struct Tally {
  std::array<std::size_t, survey::kOutcomeCount> count{};
  std::size_t skipped = 0, empty = 0, partial = 0, empty_truncated = 0, with_holes_any = 0;
  std::size_t gamma_below_0p01 = 0, over_1pc_below_0p1 = 0, meshed = 0;
  std::vector<double> below;
  long peak_rss_kb = 0;
  double seconds = 0, worst_seconds = 0;

  void add(const Result& r) {
    ++count[std::size_t(r.outcome)];
    peak_rss_kb = std::max(peak_rss_kb, r.peak_rss_kb);
    worst_seconds = std::max(worst_seconds, r.seconds);
    seconds += r.seconds;
    const bool meshed_now = r.outcome == Outcome::Ok || r.outcome == Outcome::Holes || r.outcome == Outcome::Dropped ||
                            r.outcome == Outcome::Invalid || r.outcome == Outcome::Degraded;
    if (!meshed_now) return;
    ++meshed;
    skipped += r.skipped_sub_polygons;
    empty += r.empty_fractures;
    partial += r.partial_fractures;
    empty_truncated += r.empty_truncated;
    with_holes_any += (r.skipped_sub_polygons + r.empty_fractures + r.partial_fractures) > 0;
    gamma_below_0p01 += r.gamma_min < 0.01;
    over_1pc_below_0p1 += r.below_0p1 > 0.01;
    below.push_back(r.below_0p1);
  }
};

void print_summary(const Options& o, int networks, const Tally& t) {
  std::printf("random_survey: %d networks, seed %llu", networks, static_cast<unsigned long long>(o.seed));
  if (o.only >= 0) std::printf(", network %d", o.only);
  else if (o.first) std::printf(", networks %d..%d", o.first, o.first + networks - 1);
  std::printf(" (time-out %u s, memory %ld MB)\n", o.timeout, o.memory_mb);
  std::printf("  outcomes:");
  for (int k = 0; k < survey::kOutcomeCount; ++k)
    std::printf(" %s %zu%s", survey::to_string(Outcome(k)), t.count[std::size_t(k)],
                k + 1 < survey::kOutcomeCount ? "," : "\n");
  std::printf("  goal (0 refused, 0 invalid, 0 holes, 0 time-outs, no crash or memory blow-up): %s\n",
              t.count[std::size_t(Outcome::Ok)] + t.count[std::size_t(Outcome::Dropped)] == std::size_t(networks)
                  ? "met"
                  : "NOT met");
  std::printf("  holes in meshed networks (%zu meshed): %zu sub-polygons left out, %zu empty and %zu partial "
              "recovered/extended fractures, in %zu networks; %zu truncated fractures with no surface\n",
              t.meshed, t.skipped, t.empty, t.partial, t.with_holes_any, t.empty_truncated);
  std::vector<double> b = t.below;
  std::sort(b.begin(), b.end());
  const double median = b.empty() ? 0.0 : b[b.size() / 2];
  std::printf("  quality of meshed networks: %zu with gamma min < 0.01, %zu with more than 1%% of tetrahedra "
              "below 0.1 (median share below 0.1: %.2f%%)\n",
              t.gamma_below_0p01, t.over_1pc_below_0p1, 100 * median);
  std::printf("  mesher time: %.1f s in all, %.2f s the longest; peak RSS of a child: %.0f MB\n", t.seconds,
              t.worst_seconds, double(t.peak_rss_kb) / 1024);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o)) return usage("bad arguments");
  std::vector<int> runs;
  if (o.only >= 0) runs.push_back(o.only);
  else
    for (int k = 0; k < o.runs; ++k) runs.push_back(o.first + k);
  Tally tally;
  for (const int run : runs) {
    const survey::Network net = survey::make_network(o.seed, run);
    if (o.list) {
      std::printf("run %d: %s\n", run, survey::describe(net).c_str());
      continue;
    }
    const Result r = run_forked(net, o);
    tally.add(r);
    if (r.outcome == Outcome::Ok) continue;
    const std::string name = "," + std::string(survey::to_string(r.outcome)) + ",";
    if (!o.dump.empty() && (o.dump_only.empty() || o.dump_only.find(name) != std::string::npos)) dump(net, o.dump);
    if (!o.verbose) continue;
    std::string msg = r.message.substr(0, 400);
    std::printf("seed %llu run %d: %s: %s\n    network: %s\n    replay: random_survey 1 %llu --only %d -v\n",
                static_cast<unsigned long long>(o.seed), run, survey::to_string(r.outcome), msg.c_str(),
                survey::describe(net).c_str(), static_cast<unsigned long long>(o.seed), run);
  }
  if (!o.list) print_summary(o, int(runs.size()), tally);
  return 0;
}
