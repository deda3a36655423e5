# A contour's start and end (/cell/trajectory/events, latched: the last event).
# (A string constant takes the rest of its line as its value: the comments stand above them.)
string STARTED = started
# the last reference is at rest on the end point
string DONE = done
# the bridge halted or faulted while it ran
string ABORTED = aborted
string event
uint32 contour_id
string name
uint64 cycle                # the reference cycle it concerns (started: start_cycle; done: last)
uint64 start_cycle
string message
