#include "workers.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <thread>
#include <vector>

namespace mofa::cli {

const char kWorldUsage[] =
    "  --nproc N               N local worker processes, each on its shard of every batch (one\n"
    "                          thread each unless --threads); gradients all-reduced through Gloo\n"
    "  --rank R --world-size W --master HOST:PORT   one worker of a run on several machines\n"
    "                          (rank 0 serves the TCPStore at HOST:PORT); --store FILE instead of\n"
    "                          --master for a FileStore on a shared filesystem\n"
    "  --timeout S (120)       seconds to wait for the other workers, at start and in every step\n";

bool parse_world_args(Args& args, WorldArgs* out, std::string* error) {
  long nproc = 1, rank = 0, world = 1;
  double timeout = 120.0;
  if (!args.get_int("nproc", 1, &nproc) || !args.get_int("rank", 0, &rank) ||
      !args.get_int("world-size", 1, &world) || !args.get_double("timeout", 120.0, &timeout)) {
    *error = args.error();
    return false;
  }
  auto bad = [&](const std::string& message) { return *error = message, false; };
  if (nproc < 1 || nproc > 64) return bad("--nproc takes 1 to 64");
  if (!(timeout > 0)) return bad("--timeout takes a positive number of seconds");
  const bool joined = args.has("rank") || args.has("world-size") || args.has("master") || args.has("store");
  if (joined && args.has("nproc"))
    return bad("--nproc starts its own workers; it excludes --rank/--world-size");
  if (joined) {
    if (!args.has("rank") || !args.has("world-size")) return bad("give --rank R and --world-size W together");
    if (world < 1 || world > 1000) return bad("--world-size takes 1 to 1000");
    if (rank < 0 || rank >= world) return bad("--rank must be in [0, --world-size)");
    if (args.has("master") == args.has("store")) return bad("give --master HOST:PORT or --store FILE");
  }
  out->nproc = static_cast<int>(nproc);
  out->world.rank = static_cast<int>(rank);
  out->world.world = static_cast<int>(world);
  out->world.timeout_s = timeout;
  out->world.store_file = args.get("store");
  if (args.has("master") &&
      !parse_master(args.get("master"), &out->world.master_host, &out->world.master_port)) {
    return bad("--master takes HOST:PORT (a port in 1..65535), not '" + args.get("master") + "'");
  }
  return true;
}

namespace {

volatile sig_atomic_t g_group = 0;  // the workers' process group

void forward(int sig) {
  if (g_group > 0) ::kill(-g_group, sig);
}

std::string how_it_ended(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return "was killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
  }
  return "exited with status " + std::to_string(WEXITSTATUS(status));
}

// Everything but --nproc N / --nproc=N.
Argv without_nproc(const Argv& args) {
  Argv out;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--nproc") {
      ++i;
    } else if (args[i].rfind("--nproc=", 0) != 0) {
      out.push_back(args[i]);
    }
  }
  return out;
}

}  // namespace

int launch_workers(const Argv& command, const Argv& args, int nproc, const std::string& store_dir) {
  const std::string name = "mofa " + command[0];
  const std::string store = store_dir + "/.rendezvous-" + std::to_string(::getpid());
  std::error_code ec;
  std::filesystem::remove(store, ec);
  Argv base = {"mofa"};
  base.insert(base.end(), command.begin(), command.end());
  const Argv rest = without_nproc(args);
  base.insert(base.end(), rest.begin(), rest.end());

  // The workers get a process group of their own, so a terminal's Ctrl+C
  // reaches them once, through us, and they stop together.
  struct sigaction sa {};
  sa.sa_handler = forward;
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int {
  }, old_term{};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  std::fflush(nullptr);

  const pid_t parent = ::getpid();
  std::vector<pid_t> pids;
  for (int r = 0; r < nproc; ++r) {
    Argv a = base;
    a.insert(a.end(), {"--rank", std::to_string(r), "--world-size", std::to_string(nproc), "--store", store});
    std::vector<char*> cargs;
    for (std::string& s : a) cargs.push_back(s.data());
    cargs.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) {
      std::fprintf(stderr, "%s: cannot start worker %d: %s\n", name.c_str(), r, std::strerror(errno));
      forward(SIGKILL);
      break;
    }
    if (pid == 0) {
      ::setpgid(0, r == 0 ? 0 : pids[0]);
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // the launcher gone: stop too
      if (::getppid() != parent) ::_exit(1);
      signal(SIGINT, SIG_DFL);
      signal(SIGTERM, SIG_DFL);
      ::execv("/proc/self/exe", cargs.data());
      std::fprintf(stderr, "%s: cannot run worker %d: %s\n", name.c_str(), r, std::strerror(errno));
      ::_exit(127);
    }
    ::setpgid(pid, r == 0 ? pid : pids[0]);  // also here: whichever runs first
    pids.push_back(pid);
    if (r == 0) g_group = pid;
  }
  std::printf("%s: %d workers, pids", name.c_str(), nproc);
  for (pid_t p : pids) std::printf(" %d", static_cast<int>(p));
  std::printf("\n");
  std::fflush(stdout);

  // Reap. After the first failure, a moment for the others to show how
  // they ended (a killed worker's peers fail right after it: the killed one
  // is the cause), then stop the rest: SIGTERM, SIGKILL 10 s later.
  using clock = std::chrono::steady_clock;
  std::vector<int> status(pids.size(), 0);
  std::vector<bool> done(pids.size(), false);
  size_t left = pids.size();
  int cause = -1;
  bool stopping = false;
  clock::time_point failed_at{}, kill_at{};
  auto failed = [&](size_t r) { return done[r] && !(WIFEXITED(status[r]) && WEXITSTATUS(status[r]) == 0); };
  auto prefer_killed = [&] {
    for (size_t r = 0; r < pids.size(); ++r) {
      if (failed(r) && WIFSIGNALED(status[r])) cause = static_cast<int>(r);
    }
  };
  while (left > 0) {
    int st = 0;
    const pid_t pid = ::waitpid(-g_group, &st, WNOHANG);
    if (pid > 0) {
      for (size_t r = 0; r < pids.size(); ++r) {
        if (pids[r] != pid) continue;
        done[r] = true, status[r] = st, --left;
        if (failed(r) && cause < 0) cause = static_cast<int>(r), failed_at = clock::now();
      }
      continue;
    }
    if (pid < 0 && errno != EINTR) break;  // no children left
    if (cause >= 0 && !stopping && clock::now() > failed_at + std::chrono::milliseconds(500)) {
      prefer_killed();
      std::fprintf(stderr, "%s: worker rank %d (pid %d) %s; stopping the other workers\n", name.c_str(),
                   cause, static_cast<int>(pids[cause]), how_it_ended(status[cause]).c_str());
      forward(SIGTERM);
      stopping = true;
      kill_at = clock::now() + std::chrono::seconds(10);
    }
    if (stopping && clock::now() > kill_at) forward(SIGKILL);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (cause >= 0 && !stopping) prefer_killed();  // all ended within the moment
  g_group = 0;
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  std::filesystem::remove(store, ec);

  if (cause < 0) return kExitOk;
  std::fprintf(stderr, "%s: the run failed: worker rank %d (pid %d) %s", name.c_str(), cause,
               static_cast<int>(pids[cause]), how_it_ended(status[cause]).c_str());
  for (size_t r = 0; r < pids.size(); ++r) {
    if (static_cast<int>(r) != cause && done[r])
      std::fprintf(stderr, "; rank %zu %s", r, how_it_ended(status[r]).c_str());
  }
  std::fprintf(stderr, "\n");
  return kExitError;
}

}  // namespace mofa::cli
