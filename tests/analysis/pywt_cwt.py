#!/usr/bin/env python3
"""PyWavelets' cwt of a signal, the reference of pywt_reference_test.cpp.

usage: pywt_cwt.py SIGNAL OUT B C DT F1,F2,...

SIGNAL holds one sample per line. For each frequency f the scale in samples is
s = C / (f DT), and OUT gets, per line:
  psi <max |pywt's cmorB-C psi - (pi B)^-1/2 exp(2 pi i C u) exp(-u^2/B)| on its own grid>
  freq <k> <the frequency pywt.cwt reports for scale s, Hz>
  pywt <k> <re im of pywt.cwt(x, s, 'cmorB-C') for every sample>
  direct <k> <re im of (1/s) sum_m x[m] conj(psi((m - n)/s)), every sample n>
The direct sum is the transform's definition evaluated term by term in the time domain
(zeros beyond the record), a second and independent reference for the complex values.
"""
import sys

import numpy as np
import pywt


def closed_form_psi(u, b, c):
    return (np.pi * b) ** -0.5 * np.exp(2j * np.pi * c * u) * np.exp(-u * u / b)


def main():
    signal_path, out_path, b, c, dt, freqs = sys.argv[1:7]
    b, c, dt = float(b), float(c), float(dt)
    freqs = [float(f) for f in freqs.split(',')]
    x = np.loadtxt(signal_path, dtype=np.float64)
    name = 'cmor{}-{}'.format(sys.argv[3], sys.argv[4])
    wavelet = pywt.ContinuousWavelet(name)
    lines = []
    psi, grid = wavelet.wavefun(level=12)
    lines.append('psi {:.17g}'.format(np.max(np.abs(psi - closed_form_psi(grid, b, c)))))
    n = x.size
    for k, f in enumerate(freqs):
        s = c / (f * dt)
        coef, reported = pywt.cwt(x, [s], wavelet, sampling_period=dt)
        lines.append('freq {} {:.17g}'.format(k, reported[0]))
        lines.append('pywt {} '.format(k) + ' '.join(
            '{:.17g} {:.17g}'.format(z.real, z.imag) for z in coef[0]))
        half = int(np.ceil(8 * np.sqrt(b) * s))  # the envelope is exp(-64) at the ends
        taps = np.arange(-half, half + 1)
        kernel = np.conj(closed_form_psi(taps / s, b, c)) / s  # kernel[j] multiplies x[n + j - half]
        direct = np.convolve(x, kernel[::-1])[half:half + n]
        lines.append('direct {} '.format(k) + ' '.join(
            '{:.17g} {:.17g}'.format(z.real, z.imag) for z in direct))
    with open(out_path, 'w') as out:
        out.write('\n'.join(lines) + '\n')


if __name__ == '__main__':
    main()
