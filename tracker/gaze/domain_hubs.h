// SPDX-License-Identifier: MIT
// Hubs of the query domain: bank rows that the eyes a tracker will see fall near whatever their
// gaze, found with a sample of such eyes that carries no labels.
//
// `--hub-k` (tracker/search/hubness.h) scales each row by its distance to its own bank neighbours;
// on real webcam eyes that promotes the rendered cloud's outliers, which are what real eyes are
// already near (docs/results/landmarks-and-neighbours.md, "Hub correction, tried"). Here a row's
// scale is instead its mean distance to its K nearest eyes of a sample of the query domain (e.g.
// MPIIGaze's real eyes, never the clips measured): a row that many domain eyes sit close to has a
// small scale and is pushed back, as the cross-domain similarity local scaling of word-translation
// retrieval does (Conneau et al., ICLR 2018). The same re-ranking as --hub-k then applies
// (HubCorrectedIndex): distance over the square root of the row's scale, on the `pool` nearest
// candidates.
#pragma once

#include <filesystem>
#include <vector>

#include "core/bank.h"
#include "core/eye_crop.h"
#include "core/status.h"
#include "tracker/gaze/gaze.h"
#include "tracker/search/hubness.h"

namespace gazebank::tracker {

// The domain sample: a folder of rendered samples (image + UnityEyes JSON, aligned by their own
// corners; labels unused) or of aligned eye crops in `crop_geometry` (MPIIGaze's normalised eyes
// are `mpiigaze`), warped by their corner positions into the bank's geometry and taken both as
// they are and mirrored (which side an image shows is not known). Prepared for the bank's match
// descriptor. Unreadable files are skipped and counted in `*skipped`.
StatusOr<std::vector<PreparedEye>> LoadDomainEyes(const std::filesystem::path& dir,
                                                  const Bank& bank,
                                                  const CropGeometry& crop_geometry,
                                                  size_t* skipped = nullptr);

// Per bank row: the mean distance from the row to its k nearest domain eyes. Exact and
// deterministic whatever the thread count; k >= 1 and at most the number of eyes.
StatusOr<LocalScales> ComputeDomainScales(const Bank& bank, const std::vector<PreparedEye>& domain,
                                          int k, int threads = 0);

}  // namespace gazebank::tracker
