#pragma once
// Per-pair prediction files of `rpr eval`, so that anyone can recompute the metrics:
//   predictions.npy: numpy.load(path) gives a 1-D structured array with the dtype
//     [('anchor','<u4'), ('query','<u4'), ('score','<f8'),
//      ('tx','<f8'), ('ty','<f8'), ('tz','<f8'), ('qw','<f8'), ('qx','<f8'), ('qy','<f8'),
//      ('qz','<f8'),
//      ('model_tx','<f8'), ... ('model_qz','<f8'), ('naive_tx','<f8'), ... ('naive_qz','<f8')]
//   where (t, q) is the true anchor_from_query and model_* / naive_* the predictions of the model
//   and of the naive model (translation in metres, Hamilton quaternion (w, x, y, z), unit norm,
//   w >= 0); anchor and query index the pair set's anchor and query frame lists.
//   predictions.csv: the same columns plus anchor_name and query_name after query, with 10
//     significant digits (the .npy holds the exact doubles).
// The metrics are computed from exactly these (double) values, so a recomputation from the file
// reproduces them (tools/recompute_metrics.py does it with numpy).

#include <string>
#include <vector>

#include "metrics/sweep.h"

namespace rpr {

// Writes the .npy atomically; throws InputError on I/O failure.
void write_predictions_npy(const std::string& path, const std::vector<PairPrediction>& predictions);

// Reads a file written by write_predictions_npy; throws InputError naming the file for a missing
// file, another dtype or a truncated array.
std::vector<PairPrediction> read_predictions_npy(const std::string& path);

// Writes the CSV atomically. anchor_names / query_names give the frame names of the indices.
void write_predictions_csv(const std::string& path, const std::vector<PairPrediction>& predictions,
                           const std::vector<std::string>& anchor_names,
                           const std::vector<std::string>& query_names);

// A pose as stored in these files: translation and the canonical (w >= 0) unit quaternion, so
// that what is written and what is evaluated are the same numbers.
Rigid3 canonical_pose(const Rigid3& pose);

}  // namespace rpr
