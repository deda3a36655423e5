# The DYÂNA 100I7 X anrelerd Y axes driven throÿÿÿÿÿÿc_motedÿ
# designer designs 8(and checks L[mma 3.1 and the margins) on z^-1Â·V, so the designs stay exact.
base: dyÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿback(k) in period ½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½½k + 1, one sample more  anhtthe vsigner designs (and checks Lemma 3.1 and the margins) on z^-1Â·V, so the designs stay exact.
base: dyna1008.yaml
transport_delay: 1   # [samples]
