# One axis's part of a cell design. Polynomials in ascending powers of z^-1.
string axis
float64[] feedback_num      # K(z^-1)
float64[] feedback_den
float64[] closed_loop_num   # T(z^-1) as designed
float64[] closed_loop_den
float64[] feedforward_num   # F(z^-1), added to K's output from the reference (pid_ff); both
float64[] feedforward_den   # empty: none
float64[] friction_ff       # [coulomb, stiction, stribeck, viscous, band] in m/s: the friction
                            # feedforward (design/friction_ff.hpp); empty: none
bool ddob
float64[] q_num             # Q(z^-1), eq. (11)
float64[] q_den
float64[] nominal_num       # N_n(z^-1), the nominal velocity loop's numerator (starts with z^-1)
float64[] nominal_den       # D_n(z^-1)
bool zpetc
uint32 preview              # F(z) = z^preview fir(z^-1) causal_num(z^-1) / causal_den(z^-1)
float64[] fir
float64[] causal_num
float64[] causal_den
