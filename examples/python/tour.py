#!/usr/bin/env python3
"""The README's short tour in Python (docs/python.md), with matplotlib figures.

    PYTHONPATH=build/python python3 examples/python/tour.py out/python

Writes its figures (PNG) into the folder given (default out/python) and prints what the
commands of the tour print. Needs Debian's python3-numpy and python3-matplotlib.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import liftvib  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLES = os.path.dirname(HERE)
out = sys.argv[1] if len(sys.argv) > 1 else os.path.join("out", "python")
os.makedirs(out, exist_ok=True)


def save(fig, name):
    path = os.path.join(out, name)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print("wrote", path)


# liftvib check examples/passenger-1to1.yaml: loading validates (liftvib.Error otherwise)
passenger = liftvib.load(os.path.join(EXAMPLES, "passenger-1to1.yaml"))
print("loaded", passenger.name)

# liftvib modes --car-rope 6.6 (the default rig): 0, 9.2499, 23.611, 246.21 ... Hz
lab = liftvib.default()
modes = liftvib.modes(lab, car_rope=6.6)
print("DPM at car rope 6.6 m:", ", ".join("%.5g" % m["frequency_hz"] for m in modes), "Hz")
print("mode 2 at the bodies:", modes[1]["shape"])

# liftvib modes --counterweight-rope 2 --model lpm --lpm-masses 1: the thesis's 5-DOF LPM
lpm = liftvib.modes(lab, counterweight_rope=2, model="lpm", lpm_masses=1)
print("5-DOF LPM:", ", ".join("%.5g" % m["frequency_hz"] for m in lpm), "Hz")

# liftvib modes --car-rope 6.6 --model fe --lpm-masses 200 --fmax 1000
fe = liftvib.modes(lab, car_rope=6.6, model="fe", lpm_masses=200, count=None, fmax=1000)
print("FE, 200 elements per span: %d modes up to 1000 Hz" % len(fe))

# liftvib sweep --by counterweight-rope --from 0.1 --to 8.5 --model dpm,lpm,fe
#     --lpm-masses 4 --plot out/sweep.png
sw = liftvib.sweep(lab, by="counterweight-rope", from_=0.1, to=8.5,
                   models=("dpm", "lpm", "fe"), lpm_masses=4)
fig, ax = plt.subplots(figsize=(8, 5))
for model, style in (("dpm", "-"), ("lpm", "--"), ("fe", ":")):
    for k in (2, 3):  # the two lowest elastic modes
        ax.plot(sw["counterweight_rope"], sw["%s_f%d" % (model, k)], style,
                label="%s mode %d" % (model.upper(), k))
ax.set(xlabel="counterweight rope (m)", ylabel="natural frequency (Hz)",
       title="Laboratory rig: natural frequencies over the travel")
ax.legend()
save(fig, "sweep.png")

# liftvib sweep examples/passenger-1to1.yaml --count 8 --plot out/passenger.png
ps = liftvib.sweep(passenger, count=8, models=("dpm",))
fig, ax = plt.subplots(figsize=(8, 5))
for k in range(2, 9):
    ax.plot(ps["car_rope"], ps["dpm_f%d" % k], label="mode %d" % k)
ax.set(xlabel="car rope (m)", ylabel="natural frequency (Hz)", title=passenger.name)
ax.legend(ncol=2)
save(fig, "passenger.png")

# liftvib resonance examples/passenger-1to1.yaml --plot out/campbell.png
res_cols, res = liftvib.resonance(passenger)
fig, ax = plt.subplots(figsize=(8, 5))
for k in range(2, 9):  # the natural frequencies of the sweep above
    ax.plot(ps["car_rope"], ps["dpm_f%d" % k], color="0.6", lw=0.8)
cross = res_cols["crossing"] == 1
ax.plot(res_cols["car_rope"][cross], res_cols["natural_hz"][cross], "ro", label="crossing")
ax.plot(res_cols["car_rope"][~cross], res_cols["natural_hz"][~cross], "o", mfc="none",
        color="C1", label="near approach (margin %g %%)" % (100 * res["margin"]))
ax.set(xlabel="car rope (m)", ylabel="frequency (Hz)", ylim=(0, res["fmax_hz"]),
       title="Resonances of the travel: %d" % len(res["resonances"]))
ax.legend()
save(fig, "campbell.png")

# liftvib simulate --json -: the default lab travel with the 5-DOF LPM
cols, summary = liftvib.simulate(lab)
print("travel %.3f s, car acceleration at constant speed %.4f m/s^2 rms, ride %.4f m/s^2 "
      "max pk-pk" % (summary["travel_time"], summary["car_acceleration_rms"],
                     summary["ride"]["vibration_max_pk_pk"]))
fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(9, 6))
a1.plot(cols["t"], cols["v_ref"], label="reference")
a1.plot(cols["t"], cols["v_car"], label="car")
a1.set(ylabel="speed (m/s)", title="Default travel, 5-DOF LPM")
a1.legend()
a2.plot(cols["t"], cols["a_car"], lw=0.5)
a2.set(xlabel="time (s)", ylabel="car acceleration (m/s²)")
save(fig, "travel.png")

# liftvib psd / spectrogram / ride of the simulated car acceleration
p, info = liftvib.psd(cols, "a_car", fmax=200)
fig, ax = plt.subplots(figsize=(8, 4.5))
ax.plot(p["f"], p["psd_db"])
ax.set(xlabel="frequency (Hz)", ylabel="PSD (dB re 1 (m/s²)²/Hz)",
       title="Car acceleration, Welch, segment %d" % info["segment"])
save(fig, "psd.png")

sp, sinfo = liftvib.spectrogram(cols, "a_car", fmax=64)
nt, nf = sinfo["n_times"], sinfo["n_frequencies"]
fig, ax = plt.subplots(figsize=(9, 4.5))
db = sp["psd_db"].reshape(nt, nf).T
mesh = ax.pcolormesh(sp["t"][::nf], sp["f"][:nf], db, vmin=db.max() - 80, shading="nearest")
fig.colorbar(mesh, label="dB re 1 (m/s²)²/Hz")
ax.set(xlabel="time (s)", ylabel="frequency (Hz)", title="Car acceleration, Burg spectrogram")
save(fig, "spectrogram.png")

r, ride = liftvib.ride(cols)
print("ride (ISO 18738-1): vibration %.4f m/s^2 max pk-pk, A95 %.4f; jerk %.3f m/s^3" %
      (ride["vibration_max_pk_pk"], ride["vibration_a95_pk_pk"], ride["jerk_max"]))
fig, ax = plt.subplots(figsize=(9, 3.5))
ax.plot(r["t"], r["weighted"], lw=0.5)
ax.set(xlabel="time (s)", ylabel="Wk-weighted (m/s²)", title="Ride quality: weighted vibration")
save(fig, "ride.png")
print("mean of the low-passed acceleration: %.3g m/s^2" % np.mean(r["acc_lp"]))
