// SPDX-License-Identifier: MIT
// The eye's pixel size in the match: among an eye's nearest bank crops, prefer those rendered
// from an eye about as many pixels wide at the sensor as the query.
//
// A bank rendered with the capture model's eye size (synth/capture.h, e.g. `--capture webcam`:
// 12-48 px between the corners, log-uniform) holds each level of sensor resolution, and each row
// records its own (BankRecord::sensor_eye_px). The tracker knows the query's exactly: the distance
// between its eye corners in the frame. With `max_ratio` R the rows whose sensor eye is within a
// factor R of the query's (either way) are kept in order of distance, and when fewer than k are,
// the rest fill up in order: a bank level chosen per eye, without a bank per level. Measured on
// rendered truth and the clips in docs/results/eye-size-match.md.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <vector>

#include "core/bank.h"
#include "core/status.h"
#include "tracker/search/knn.h"

namespace gazebank::tracker {

struct EyeSizeMatchOptions {
  double max_ratio = 0;  // 0: off; otherwise > 1
  int candidates = 200;  // nearest neighbours the compatible ones are chosen from
  bool enabled() const { return max_ratio > 0; }
  Status Check() const;
  nlohmann::json ToJson() const;  // {"max_ratio", "candidates"}
};

// How many of the bank's rows record a sensor eye size (0: the bank cannot be matched by size).
uint64_t RowsWithEyeSize(const Bank& bank);
// Refuses a bank none of whose rows record an eye size, saying how to make one that does.
Status CheckBankHasEyeSizes(const Bank& bank);

// Whether row `record`'s sensor eye is within a factor `max_ratio` of `query_eye_px` (a row
// without a size never is).
bool EyeSizeCompatible(const BankRecord& record, double query_eye_px, double max_ratio);

}  // namespace gazebank::tracker
