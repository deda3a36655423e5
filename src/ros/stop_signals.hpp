// SIGINT and SIGTERM while a drive bridge runs: its drives are stopped first, then the signal does
// what it did before (roscpp's SIGINT handler: an orderly shutdown; SIGTERM, whose default would
// end the process at once with the last commands on the drives: an orderly shutdown too).
//
// Passing the signal on at once would not do: ros::shutdown() holds roscpp's publication lock while
// it unregisters every topic with the master (tens to hundreds of ms), so a cycle thread publishing
// then waits, writes no command, and a real backend's watchdog trips before the bridge's
// destructor stops the drives in order. So the handler only notes the signal (and passes it on at
// once when no cycle thread runs); every cycle thread sees it within a cycle, stops its drives and
// leaves, and the last one to leave passes the signal on. Async-signal-safe: atomics only.
#pragma once

namespace pmfbc_motion {

class StopSignals {
 public:
  // Takes SIGINT and SIGTERM for the process (once; the handlers found are kept to pass on).
  static void install();
  // A signal has come: a cycle thread stops its drives and leaves.
  static bool requested();
  // A cycle thread starts, and (its drives stopped) ends: the last to end after a signal passes it
  // on.
  static void enter();
  static void leave();
};

}  // namespace pmfbc_motion
