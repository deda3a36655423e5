# A command of a part program between its moves (/cell/trajectory/program_events), published when
# the reference reaches it. `kind`:
#   spindle, coolant, tool, output, input, override, message, other: what has no machine here;
#     published and logged, nothing moves
#   dwell: G4, the axes at rest for `seconds`
#   pause: M0 (and M1 while ~optional_stop): held at rest until /cell/trajectory/resume
#   optional_pause: M1 while ~optional_stop is false: not held
#   resumed: the pause at `line` ended (trajectory/resume)
#   end: M2, M30 or the end of the file
# (A string constant takes the rest of its line as its value: the comments stand above them.)
string DWELL = dwell
string PAUSE = pause
string OPTIONAL_PAUSE = optional_pause
string RESUMED = resumed
string END = end
uint32 contour_id
uint32 line                 # of the program
string file                 # ... of this file: "" the program's, or a subroutine's (o<name> call)
string kind
string text
float64 seconds             # dwell
uint64 cycle                # the reference cycle it was reached at
