# Analysis tests: the Morlet transform against closed forms (a tone, a chirp, a spike, two
# tones) and against PyWavelets' cwt (Debian's python3-pywt); `vivfarm wavelet` as a process
# is in tests/cli/.
vivfarm_add_tests("" vivfarm_analysis)
# The interpreter that imports pywt: Debian's own python3 (a python3 earlier on PATH, such as
# a pyenv one, does not see Debian's python3-pywt). pywt_reference_test fails, never skips,
# when it cannot run it.
find_program(VIVFARM_PYWT_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT VIVFARM_PYWT_PYTHON)
  set(VIVFARM_PYWT_PYTHON python3)
endif()
target_compile_definitions(pywt_reference_test PRIVATE VIVFARM_PYWT_PYTHON="${VIVFARM_PYWT_PYTHON}")
