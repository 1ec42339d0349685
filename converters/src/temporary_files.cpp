#include "dfnkit/io/temporary_files.h"

#include <atomic>
#include <csignal>
#include <cstring>

#include <unistd.h>

namespace dfn::io {

namespace {

constexpr int kSlots = 32;
constexpr std::size_t kPathBytes = 4096;

// A slot is free (0), being filled (1) or holds a path to remove (2); the handler reads only
// slots in state 2, so a signal during registration never sees half a path.
struct Slot {
  std::atomic<int> state{0};
  char path[kPathBytes];
};
Slot g_slots[kSlots];
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free state");

extern "C" void remove_temporaries_and_die(int sig) {
  for (Slot& s : g_slots)  // bounded: kSlots
    if (s.state.load() == 2) ::unlink(s.path);
  // SA_RESETHAND restored the default action and SA_NODEFER lets it act now: the process
  // ends as the signal would have ended it.
  ::raise(sig);
}

}  // namespace

int register_temporary(const std::string& path) {
  if (path.size() >= kPathBytes) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!g_slots[i].state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
    g_slots[i].state.store(2);
    return i;
  }
  return -1;
}

void unregister_temporary(int handle) {
  if (handle >= 0 && handle < kSlots) g_slots[handle].state.store(0);
}

void remove_temporaries_on_signals() {
  static std::atomic<bool> installed{false};
  if (installed.exchange(true)) return;
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    struct sigaction sa {};
    sa.sa_handler = remove_temporaries_and_die;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND | SA_NODEFER;
    ::sigaction(sig, &sa, nullptr);
  }
}

}  // namespace dfn::io
