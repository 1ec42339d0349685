#pragma once
/// \file temporary_files.h
/// Temporary output files that a signal must not leave behind. Writers register each
/// temporary while it exists; a program that calls remove_temporaries_on_signals() then
/// removes every registered one on SIGINT, SIGTERM, SIGHUP or SIGPIPE and dies of the signal
/// as it would have (same exit status for the shell).

#include <string>

namespace dfn::io {

/// Registers `path` for removal on a fatal signal; returns the handle for
/// unregister_temporary, or -1 when it could not be registered (more than 32 at once, or a
/// path longer than 4095 bytes): such a file is still removed on exceptions, not on signals.
int register_temporary(const std::string& path);

/// Forgets a registration (after the file was renamed or removed). -1 is ignored.
void unregister_temporary(int handle);

/// Installs the handlers (once; later calls do nothing). Signals that were ignored when the
/// program started (nohup) stay ignored. The handler only calls unlink and raise, which are
/// async-signal-safe.
void remove_temporaries_on_signals();

}  // namespace dfn::io
