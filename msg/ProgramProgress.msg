# A running contour's progress (/cell/trajectory/progress): every 100 reference cycles (0.1 s of the
# machine's time) while it runs, and at its end.
uint32 contour_id
string name
uint32 line              # a program's line in execution (0: not a program)
string file              # ... of this file: "" the program's, or a subroutine's (o<name> call)
uint32 segment           # the segment in execution, from 0 (segments: all done)
uint32 segments
float64 done             # [0, 1] of the path's length
float64 elapsed          # [s] of the machine's time since the start
float64 time_left        # [s] estimated at 100 % feed, without pauses
bool paused              # held by an M0 or M1 until trajectory/resume
uint64 cycle             # the reference cycle
