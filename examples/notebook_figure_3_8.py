"""Figure 3.8 of the thesis from Python: the maximum-eigenvalue locus of the 240-waypoint
iteration matrix over k_l, k_f = 1, T_iter = 2.4 s (docs/python.md).

    PYTHONPATH=build/python /usr/bin/python3 examples/notebook_figure_3_8.py [figure_3_8.png]
"""
import sys

import matplotlib.pyplot as plt
import numpy as np

import oilc

locus = oilc.locus(waypoints=240, t_iter=2.4, kf=1.0, over="kl", from_=-1.2, to=2.2, steps=341)
z = locus.max_eigenvalue  # the eigenvalue of largest modulus at each k_l, complex

fig, ax = plt.subplots(figsize=(5, 5))
circle = np.exp(1j * np.linspace(0, 2 * np.pi, 400))
ax.plot(circle.real, circle.imag, "k:", lw=0.8, label="unit circle")
points = ax.scatter(z.real, z.imag, c=locus.parameters, s=6, cmap="viridis")
fig.colorbar(points, label="$k_l$")
for c in locus.crossings:
    ax.plot(c["eigenvalue"].real, c["eigenvalue"].imag, "rx")
    print(f"the locus {'leaves' if c['leaving'] else 'enters'} the unit circle at k_l = {c['parameter']:.6f}")
ax.set(xlabel="Re", ylabel="Im", aspect="equal",
       title="Maximum-eigenvalue locus, n = 240, $k_f$ = 1, $T_{iter}$ = 2.4 s")
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "figure_3_8.png", dpi=120)
