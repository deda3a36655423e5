# A contour's start and end (/cell/trajectory/events, latched: the last event).
string STARTED = started
string DONE = done          # the last reference is at rest on the end point
string ABORTED = aborted    # the bridge halted or faulted while it ran
string event
uint32 contour_id
string name
uint64 cycle                # the reference cycle it concerns (started: start_cycle; done: last)
uint64 start_cycle
string message
