#!/usr/bin/python3
"""Independent numpy reference of the field's metrics (issue 32), for field_metrics_test.cpp.

Written from the public definitions, not from rpr's C++:
  - map-free benchmark (nianticlabs/map-free-reloc, benchmark/mapfree.py aggregate_results,
    metrics.py, reprojection.py, utils.py): world-to-camera estimates converted to
    camera-to-world with quaternion algebra, trans_err = |t_est - t_gt| of the camera centres,
    rot_err = 2 asin |vec(q_est q_gt^-1)| (the benchmark's 'sin' variant), VCRE on the
    get_grid_multipleheight grid with clipped projections, per-scene medians averaged,
    precisions over estimated + missing, the precision_recall average precision over confidence;
  - pose AUC (SuperGlue / LoFTR pose_auc), errors max(arccos direction angle, arccos rotation
    angle), without the essential-matrix fold.

usage: field_metrics_reference.py INPUT.json OUTPUT.json
"""
import json
import sys

import numpy as np


def qmult(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
                     w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def qinverse(q):
    q = np.asarray(q, dtype=np.float64)
    return np.array([q[0], -q[1], -q[2], -q[3]]) / np.dot(q, q)


def rotate_vector(v, q):
    q = np.asarray(q, dtype=np.float64) / np.linalg.norm(q)
    return qmult(qmult(q, np.r_[0.0, v]), qinverse(q))[1:]


def quat2mat(q):
    w, x, y, z = np.asarray(q, dtype=np.float64) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def world2cam_to_cam2world(q, t):
    qinv = qinverse(q)
    return qinv, -rotate_vector(np.asarray(t, dtype=np.float64), qinv)


def grid():
    x = (np.arange(0, 7) - 3.0) * 0.3
    y = (np.arange(0, 4) - 1.5) * 0.3
    z = np.arange(0, 7).astype(float) * 0.3 + 1.8
    xx, yy, zz = np.meshgrid(x, y, z)
    return np.stack([xx.ravel(), yy.ravel(), zz.ravel(), np.ones(xx.size)], axis=-1)


EYE = grid()


def project(pts, K, W, H):
    uv_h = (K @ pts[:, :3].T).T
    uv = uv_h[:, :2] / uv_h[:, -1:]
    uv[:, 0] = np.clip(uv[:, 0], 0, W)
    uv[:, 1] = np.clip(uv[:, 1], 0, H)
    return uv


def vcre(q_est, t_est, q_gt, t_gt, K, W, H):
    uv_gt = project(EYE, K, W, H)
    est = np.eye(4)
    est[:3, :3] = quat2mat(q_est)
    est[:3, 3] = t_est
    gt = np.eye(4)
    gt[:3, :3] = quat2mat(q_gt)
    gt[:3, 3] = t_gt
    residual = (np.linalg.inv(est) @ gt @ EYE.T).T
    uv_pred = project(residual, K, W, H)
    return float(np.linalg.norm(uv_gt - uv_pred, axis=1).mean())


def rot_err_sin(q_est, q_gt):
    q1 = np.asarray(q_gt, dtype=np.float64) / np.linalg.norm(q_gt)
    q2 = np.asarray(q_est, dtype=np.float64) / np.linalg.norm(q_est)
    s = qmult(q1, qinverse(q2))
    return float(np.degrees(2.0 * np.arcsin(min(1.0, np.linalg.norm(s[1:])))))


def average_precision(confidence, tp, failures):
    if len(confidence) == 0:
        return 0.0
    inliers = np.asarray(confidence, dtype=np.float64)
    order = np.argsort(inliers)[::-1]
    inliers = inliers[order]
    tp = np.asarray(tp).reshape(-1)[order]
    threshold_idxs = np.r_[np.where(np.diff(inliers))[0], inliers.size - 1]
    n = inliers.shape[0]
    rec = np.arange(n, dtype=np.float64) + 1
    cum_tp = np.cumsum(tp)
    prec = cum_tp[threshold_idxs] / rec[threshold_idxs]
    rec = rec[threshold_idxs] / (float(n) + float(failures))
    last = rec.searchsorted(rec[-1])
    sl = slice(last, None, -1)
    prec = np.r_[prec[sl], 1]
    rec = np.r_[rec[sl], 0]
    return float(np.abs(np.sum(np.diff(rec) * np.array(prec)[:-1])))


def none_if_nan(x):
    return None if x is None or not np.isfinite(x) else float(x)


_ERRORS = {}  # a query's errors by its JSON text: cases (thresholds) repeat the same queries


def query_errors(q):
    """(translation error, rotation error, VCRE) of one estimated query."""
    key = json.dumps(q, sort_keys=True)
    if key in _ERRORS:
        return _ERRORS[key]
    q_gt, t_gt = np.array(q["true_q_c2w"]), np.array(q["true_c"])
    if "est_q_w2c" in q:
        q_est, t_est = world2cam_to_cam2world(np.array(q["est_q_w2c"]),
                                              np.array(q["est_t_w2c"]))
    else:
        q_est, t_est = np.array(q["est_q_c2w"]), np.array(q["est_c"])
    fx, fy, cx, cy, W, H = q["K"]
    K = np.array([[fx, 0, cx], [0, fy, cy], [0, 0, 1]], dtype=np.float64)
    te = float(np.linalg.norm(t_est - t_gt))
    re = rot_err_sin(q_est, q_gt)
    ve = vcre(q_est, t_est, q_gt, t_gt, K, W, H)
    _ERRORS[key] = (te, re, ve)
    return _ERRORS[key]


def mapfree(case):
    scenes = case["scenes"]
    per_scene = [{"t": [], "r": [], "v": []} for _ in range(scenes)]
    t_all, r_all, v_all, conf = [], [], [], []
    failures = 0
    for q in case["queries"]:
        if not q["estimated"]:
            failures += 1
            continue
        te, re, ve = query_errors(q)
        s = per_scene[q["scene"]]
        s["t"].append(te)
        s["r"].append(re)
        s["v"].append(ve)
        t_all.append(te)
        r_all.append(re)
        v_all.append(ve)
        conf.append(q["confidence"])
    total = len(t_all) + failures
    out = {}
    for key, k in (("avg_median_t", "t"), ("avg_median_r", "r"), ("median_vcre_px", "v")):
        medians = [np.median(s[k]) for s in per_scene if len(s[k]) > 0]
        out[key] = none_if_nan(np.mean(medians)) if medians else None
    t_all, r_all, v_all = np.array(t_all), np.array(r_all), np.array(v_all)
    pose_ok = (t_all < 0.25) & (r_all < 5.0)
    vcre_ok = v_all < 90.0
    out["precision_25cm_5deg"] = float(np.sum(pose_ok) / total)
    out["precision_vcre_90px"] = float(np.sum(vcre_ok) / total)
    has_conf = all(c is not None for c in conf)
    out["auc_25cm_5deg"] = average_precision(conf, pose_ok, failures) if has_conf else None
    out["auc_vcre_90px"] = average_precision(conf, vcre_ok, failures) if has_conf else None
    out["frames_estimated"] = float(len(t_all) / total)
    return out


def angle_error_vec(v1, v2):
    n = np.linalg.norm(v1) * np.linalg.norm(v2)
    return np.rad2deg(np.arccos(np.clip(np.dot(v1, v2) / n, -1.0, 1.0)))


def angle_error_mat(R1, R2):
    cos = np.clip((np.trace(np.dot(R1.T, R2)) - 1) / 2, -1.0, 1.0)
    return np.rad2deg(np.abs(np.arccos(cos)))


def pose_auc(errors, thresholds):
    errors = np.sort(np.asarray(errors, dtype=np.float64))
    recall = (np.arange(len(errors)) + 1) / len(errors)
    errors = np.r_[0.0, errors]
    recall = np.r_[0.0, recall]
    aucs = []
    for t in thresholds:
        last_index = np.searchsorted(errors, t)
        r = np.r_[recall[:last_index], recall[last_index - 1]]
        e = np.r_[errors[:last_index], t]
        aucs.append(float(np.trapz(r, x=e) / t))
    return aucs


def pose_auc_case(case):
    eps = case["epsilon"]
    errors = []
    for p in case["pairs"]:
        t_true = np.array(p["t_true"])
        if np.linalg.norm(t_true) < eps:
            continue
        if p["missing"]:
            errors.append(np.inf)
            continue
        t_est = np.array(p["t_est"])
        e_t = angle_error_vec(t_est, t_true) if np.linalg.norm(t_est) >= eps else 180.0
        e_r = angle_error_mat(quat2mat(p["q_est"]), quat2mat(p["q_true"]))
        errors.append(max(e_t, e_r))
    if not errors:
        return [None, None, None]
    return pose_auc(errors, [5.0, 10.0, 20.0])


def main():
    with open(sys.argv[1]) as f:
        cases = json.load(f)
    out = {"mapfree": {c["name"]: mapfree(c) for c in cases["mapfree"]},
           "pose_auc": {c["name"]: pose_auc_case(c) for c in cases["pose_auc"]}}
    with open(sys.argv[2], "w") as f:
        json.dump(out, f)


if __name__ == "__main__":
    main()
