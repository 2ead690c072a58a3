#!/usr/bin/python3
"""fill0.csv: the fill-0 runs of this folder (paper scene, DEM, 30 s or 96 s, statistics from 6 s): the elastic shell's
vibration peak, the shell-impact map's peak and the force sensor's, each with its block standard error and its
full width at half maximum, and the run's cost. Run in the folder holding the run directories."""
import csv, json, os, sys
ROWS = [  # run, what differs from the default
    ("F0-dt2", "default (dt_fraction 0.2, damping 0.02, wall 35 mm, band 100-800 Hz, slice load)"),
    ("F0-dt1", "engine step halved (dt_fraction 0.1)"),
    ("F0-z05", "damping ratio 0.05"), ("F0-z10", "damping ratio 0.10"), ("F0-z20", "damping ratio 0.20"),
    ("F0-h20", "wall 20 mm"), ("F0-h50", "wall 50 mm"),
    ("F0-b200-500", "band 200-500 Hz"), ("F0-b50-200", "band 50-200 Hz"),
    ("F0-uni", "load uniform along the mill (in phase)"),
    ("S0-dt2", "force sensor (outputs.shell_sensor), dt_fraction 0.2"), ("S0-dt1", "force sensor, dt_fraction 0.1"),
    ("F0-E4", "DEM modulus x4 (balls and liner 2.84e8 Pa: contacts half as long)"),
    ("F0-Eq", "DEM modulus / 4 (1.775e7 Pa: contacts twice as long; a sample every step, 3162 Hz)"),
    ("F0-HM", "Hertz-Mindlin with the steel modulus (2e11 Pa; contacts ~0.1 ms); 12 s run, statistics from 4 s"),
    ("F0-s2", "7 s run, statistics from 2 s (the calibration's window)"),
    ("F0-s2b", "7 s run, statistics from 2 s, seed 2"),
    ("F0L-dt2", "96 s run (90 s window), shell model and force sensor, dt_fraction 0.2"),
    ("F0L-dt1", "96 s run (90 s window), shell model and force sensor, dt_fraction 0.1"),
]
w = csv.writer(sys.stdout, lineterminator="\n")
w.writerow(["run", "variant", "theta_peak_vibration_deg", "theta_peak_vibration_se_deg", "theta_peak_vibration_width_deg",
            "vibration_band_rms_m_s2", "theta_peak_shell_deg", "theta_peak_shell_se_deg", "theta_peak_width_deg",
            "theta_peak_sensor_deg", "theta_peak_sensor_se_deg", "theta_peak_sensor_width_deg", "theta_B_median_deg",
            "wall_s_per_simulated_s"])
for run, what in ROWS:
    d = json.load(open(os.path.join(run, "summary.json")))
    assert d.get("partial") is False, run
    def g(k, f="%.2f"):
        v = d.get(k)
        return "" if v is None else f % v
    w.writerow([run, what, g("theta_peak_vibration_deg"), g("theta_peak_vibration_se_deg"), g("theta_peak_vibration_width_deg", "%.1f"),
                g("vibration_band_rms_m_s2", "%.3f"), g("theta_peak_shell_deg"), g("theta_peak_shell_se_deg"), g("theta_peak_width_deg", "%.1f"),
                g("theta_peak_sensor_deg"), g("theta_peak_sensor_se_deg"), g("theta_peak_sensor_width_deg", "%.1f"), g("theta_B_median_deg"),
                g("wall_s_per_simulated_s")])
