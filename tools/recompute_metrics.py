#!/usr/bin/env python3
"""Recompute the metrics of an `rpr eval` run from its per-pair file, independently (numpy only).

usage: /usr/bin/python3 tools/recompute_metrics.py RUN_DIR [--rtol 1e-7] [--quiet]

Reads RUN_DIR/predictions.npy (one record per pair: anchor, query, score, the true relative pose
tx ty tz qw qx qy qz, and the model's and the naive model's predictions model_* / naive_*) and
RUN_DIR/metrics.json (what rpr eval reported), recomputes every metric of every threshold with
the formulas of SPEC section 6 and compares. Exits 0 when everything agrees, 1 otherwise.
"""
import argparse
import json
import math
import os
import sys

try:
    import numpy as np
except ImportError:
    sys.exit("recompute_metrics.py needs numpy: run it with Debian's /usr/bin/python3 "
             "(package python3-numpy, installed by scripts/install_deps.sh); "
             f"{sys.executable} has no numpy")


def quat_to_matrix(q):
    """Hamilton quaternions (w, x, y, z), shape [N, 4] -> rotation matrices [N, 3, 3]."""
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    m = np.empty((len(q), 3, 3))
    m[:, 0, 0] = 1 - 2 * (y * y + z * z)
    m[:, 0, 1] = 2 * (x * y - w * z)
    m[:, 0, 2] = 2 * (x * z + w * y)
    m[:, 1, 0] = 2 * (x * y + w * z)
    m[:, 1, 1] = 1 - 2 * (x * x + z * z)
    m[:, 1, 2] = 2 * (y * z - w * x)
    m[:, 2, 0] = 2 * (x * z - w * y)
    m[:, 2, 1] = 2 * (y * z + w * x)
    m[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return m


def euler_deg(q):
    """(roll, pitch, yaw) in degrees with R = Rz(yaw) Ry(pitch) Rx(roll) (scipy 'xyz')."""
    r = quat_to_matrix(q)
    pitch = np.arcsin(np.clip(-r[:, 2, 0], -1, 1))
    roll = np.arctan2(r[:, 2, 1], r[:, 2, 2])
    yaw = np.arctan2(r[:, 1, 0], r[:, 0, 0])
    return np.degrees(np.stack([roll, pitch, yaw], axis=1))


def wrap_deg(d):
    """Each component into (-180, 180]."""
    d = np.remainder(d + 180.0, 360.0) - 180.0
    d[d == -180.0] = 180.0
    return d


def rotation_error_deg(q, q_hat):
    """Angle of M = R^T R_hat from the matrix: atan2(|vee(M - M^T)| / 2, (trace(M) - 1) / 2),
    the stable form of acos((trace(M) - 1) / 2) (rpr computes it from quaternions instead)."""
    m = np.einsum("nji,njk->nik", quat_to_matrix(q), quat_to_matrix(q_hat))
    skew = np.stack([m[:, 2, 1] - m[:, 1, 2], m[:, 0, 2] - m[:, 2, 0], m[:, 1, 0] - m[:, 0, 1]], axis=1)
    sin = np.linalg.norm(skew, axis=1) / 2
    cos = (np.trace(m, axis1=1, axis2=2) - 1) / 2
    return np.degrees(np.arctan2(sin, cos))


def normalised(truth, pred, ref, eps, diff):
    """MAPE, MASE, MAPSE (L1, L2) of pred vs truth, naive reference ref (one vector)."""
    e_model = diff(truth, pred)
    e_naive = diff(truth, np.broadcast_to(ref, truth.shape))
    mag = diff(truth, np.zeros_like(truth))
    out = {}
    for p, name in ((1, "l1"), (2, "l2")):
        nm = np.linalg.norm(e_model, ord=p, axis=1)
        nn = np.linalg.norm(e_naive, ord=p, axis=1)
        n = np.linalg.norm(mag, ord=p, axis=1)
        keep = n >= eps
        mape = np.mean(nm[keep] / n[keep]) if keep.any() else math.nan
        naive_mape = np.mean(nn[keep] / n[keep]) if keep.any() else math.nan
        out["mape_" + name] = mape
        out["mase_" + name] = nm.sum() / nn.sum() if nn.sum() > 0 else math.nan
        out["mapse_" + name] = mape / naive_mape if naive_mape > 0 else math.nan
    return out


def mean_rotation(q):
    """Chordal L2 mean: the top eigenvector of sum q q^T (Markley et al. 2007), w >= 0."""
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    values, vectors = np.linalg.eigh(q.T @ q)
    top = vectors[:, np.argmax(values)]
    return -top if top[0] < 0 else top


def within_key(m, d):
    fmt = lambda v: ("%g" % v)
    return "%sm_%sdeg" % (fmt(m), fmt(d)) if m >= 1 else "%scm_%sdeg" % (fmt(m * 100), fmt(d))


def metrics_of(data, prefix, ref_t, ref_q, within, eps):
    t = np.stack([data["tx"], data["ty"], data["tz"]], axis=1)
    q = np.stack([data["qw"], data["qx"], data["qy"], data["qz"]], axis=1)
    t_hat = np.stack([data[prefix + c] for c in ("tx", "ty", "tz")], axis=1)
    q_hat = np.stack([data[prefix + c] for c in ("qw", "qx", "qy", "qz")], axis=1)
    e_t = np.linalg.norm(t - t_hat, axis=1)
    e_r = rotation_error_deg(q, q_hat)
    m = {"median_t": np.median(e_t), "mean_t": np.mean(e_t),
         "median_r": np.median(e_r), "mean_r": np.mean(e_r)}
    for metres, degrees in within:
        m["within_" + within_key(metres, degrees)] = np.mean((e_t <= metres) & (e_r <= degrees))
    for key, value in normalised(t, t_hat, ref_t, eps, lambda a, b: a - b).items():
        m[key.replace("_", "_t_", 1)] = value
    r = euler_deg(q)
    r_hat = euler_deg(q_hat)
    r_ref = euler_deg(ref_q[None, :])[0]
    for key, value in normalised(r, r_hat, r_ref, eps, lambda a, b: wrap_deg(a - b)).items():
        m[key.replace("_", "_r_", 1)] = value
    return m


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir")
    parser.add_argument("--rtol", type=float, default=1e-7)
    parser.add_argument("--atol", type=float, default=1e-9)
    parser.add_argument("--quiet", action="store_true")
    args = parser.parse_args()
    data = np.load(os.path.join(args.run_dir, "predictions.npy"))
    with open(os.path.join(args.run_dir, "metrics.json")) as f:
        reported = json.load(f)
    within = reported["within_thresholds"]
    eps = reported["metric_epsilon"]
    by_reference = reported["mase_reference"]
    mismatches = 0
    compared = 0
    for row in reported["rows"]:
        tau = row["threshold"]
        sel = data[data["score"] >= tau]
        if len(sel) != row["pairs"]:
            print("threshold %g: %d pairs in the file, %d reported" % (tau, len(sel), row["pairs"]))
            mismatches += 1
            continue
        if len(sel) == 0:
            nulls = [k for k, v in row["model"].items() if v is not None and not k.endswith("excluded")]
            if nulls:
                print("threshold %g: no pairs, yet values for %s" % (tau, nulls))
                mismatches += 1
            continue
        truth_t = np.stack([sel["tx"], sel["ty"], sel["tz"]], axis=1)
        truth_q = np.stack([sel["qw"], sel["qx"], sel["qy"], sel["qz"]], axis=1)
        if by_reference == "train":
            ref_t = np.array([sel["naive_tx"][0], sel["naive_ty"][0], sel["naive_tz"][0]])
            ref_q = np.array([sel["naive_qw"][0], sel["naive_qx"][0], sel["naive_qy"][0],
                              sel["naive_qz"][0]])
        else:
            ref_t = truth_t.mean(axis=0)
            ref_q = mean_rotation(truth_q)
        norms = np.linalg.norm(truth_t, axis=1)
        expected = {"subspace_diameter": norms.mean() + 2 * norms.std()}
        got = {"subspace_diameter": row["subspace_diameter"]}
        for which, prefix in (("model", "model_"), ("naive", "naive_")):
            for key, value in metrics_of(sel, prefix, ref_t, ref_q, within, eps).items():
                expected[which + "." + key] = value
                got[which + "." + key] = row[which].get(key)
        for key, value in expected.items():
            compared += 1
            reported_value = got[key]
            if reported_value is None:
                ok = not np.isfinite(value)
            else:
                ok = np.isclose(reported_value, value, rtol=args.rtol, atol=args.atol)
            if not ok:
                mismatches += 1
                print("threshold %g %s: reported %r, recomputed %r" % (tau, key, reported_value, value))
    if not args.quiet:
        print("%d values compared over %d thresholds, %d mismatches" %
              (compared, len(reported["rows"]), mismatches))
    return 1 if mismatches else 0


if __name__ == "__main__":
    sys.exit(main())
