// What the process does about signals and child processes, whatever the command: the part of a
// run that belongs to the process, not to the libraries (lib/ neither catches signals, nor
// starts processes, nor exits). runProcess is the one place this program starts a process.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lightlab::app {

// Installed first thing in main. SIGINT, SIGTERM and SIGHUP (Ctrl-C, a cancelled or timed-out
// CI job, a closed terminal) remove the temporaries this process was writing — the
// ".NAME.tmpPID.EXT" files of image/atomic_file.h, found in the current directory, beside
// every path on the command line, and up to two levels below every directory on it — then end
// the process by the same signal at its default action (the exit status a shell reports,
// 128 + N). The previous file under the target name is never touched. SIGXFSZ is ignored: a
// write over `ulimit -f` then fails with EFBIG and is reported with the file's name.
void installSignalCleanup(int argc, char** argv);

// Where a child's stdout or stderr goes.
enum class ChildStream {
  Inherit,  // this process's own
  Null,     // /dev/null
  Capture,  // a pipe read by this process: ChildResult::out / err, or ChildOptions::onStderr
  File,     // the file ChildOptions::outFile / errFile (created or truncated)
  Stdout,   // stderr only: wherever stdout goes (2>&1)
};

struct ChildOptions {
  // The program and its arguments, passed as they are: no shell, no quoting. A program name
  // without '/' is searched in PATH.
  std::vector<std::string> argv;
  std::vector<std::pair<std::string, std::string>> env;  // set in the child, over this process's
  std::string cwd;                                       // "": this process's
  ChildStream out = ChildStream::Inherit, err = ChildStream::Inherit;
  std::string outFile, errFile;
  // err = Capture: called with the child's stderr as it comes, which then is not kept in
  // ChildResult::err.
  std::function<void(std::string_view)> onStderr;
  // > 0: the child is killed (SIGKILL) when it has run this many seconds, and
  // ChildResult::timedOut says so. Every GL child has one: a GL driver can spin forever
  // (GL_FEEDBACK on zink, docs/zink.md).
  double timeoutSeconds = 0;
};

struct ChildResult {
  bool started = false;
  std::string startError;  // why it could not be started (ENOENT: the program is not there)
  bool notFound = false;   // the program does not exist (not in PATH)
  int exitCode = -1;       // -1: it did not exit normally
  int signal = 0;          // the signal that ended it, 0 for none
  std::string out, err;    // what it wrote, for ChildStream::Capture
  bool timedOut = false;   // killed after ChildOptions::timeoutSeconds
  double timeoutSeconds = 0;
  bool ok() const { return started && exitCode == 0; }
  // "exit status N", "signal N", "no result in N s: killed" (or why it did not start).
  std::string status() const;
};

// Starts the child, waits for it and returns how it ended. While it runs, a terminating signal
// that reaches this process (installSignalCleanup's handler) is passed on to it first, so that
// a SIGTERM sent to this process alone (a CI runner, `timeout`) does not leave the child
// running on its own.
ChildResult runProcess(const ChildOptions& options);

// The command line as a POSIX shell would read it back (words quoted where needed): for
// showing a command on a page, never for running one (runProcess takes argv).
std::string commandLine(const std::vector<std::string>& argv);

}  // namespace lightlab::app
