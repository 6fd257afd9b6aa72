// SIGINT / SIGTERM for `run` and `batch`: the first one asks the sessions to stop reading
// frames (the frames in flight finish, each session writes a summary marked interrupted and
// the command exits 128 + signal); a second one terminates at once (docs/guarantees.md).
#pragma once

namespace gazeflow {

// Installs the handlers (once per process) and ignores SIGXFSZ, so that a file-size limit
// is a write error naming the file instead of killing the process.
void install_interrupt_handlers();
// The signal received (SIGINT or SIGTERM), 0 while none was.
int interrupt_signal();
// "SIGINT" / "SIGTERM" / "signal N".
const char* interrupt_signal_name(int signo);

}  // namespace gazeflow
