# The DYNA 1007 X and Y axes driven through LinuxCNC HAL (drive bridge backend "hal", see
# hal/README.md): everything as in dyna1007.yaml, but HAL's servo thread applies a command computed
# from feedback(k) in period k + 1, one sample more than the velocity loops' own delay. The
# designer designs (and checks Lemma 3.1 and the margins) on z^-1·V, so the designs stay exact.
base: dyna1007.yaml
transport_delay: 1   # [samples]
