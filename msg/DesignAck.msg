# A block's answer to a design on /cell/design (/cell/<axis>/<block>/design_ack, latched). In lockstep the cycle master does
# not start a design's switch cycle before every block has accepted it.
uint32 design_id   # 0: none yet (the block's first answer, at its start)
string axis
string block       # zpetc, pmfbc or ddob
bool accepted
string reason      # why not, when rejected
