// `furrowsim features`: the numbers a diagnosis compares recordings by, as JSON — each
// recording's features and each condition's over its repeats — for a user who wants to see
// what is scored, and for scripts that pair passes (scripts/concealed_effect.py) without a
// copy of the feature code. docs/diagnosis.md#features.
#pragma once

#include "diagnosis/features.h"
#include "io/recording.h"

#include <nlohmann/json.hpp>

#include <vector>

namespace furrow::diagnosis {

/// The features' settings as JSON (the travel regions and profile half widths in mm, the
/// windows and batches), as diagnosis.json's `features` and this document's `settings`.
nlohmann::ordered_json feature_settings_json(const FeatureSettings& s);

/// `settings` (the features' travel regions, mm), `recordings` (per recording: source, id,
/// kind, condition, repeat and its recording_features) and `conditions` (combine_recordings
/// over all of them: per condition, the mean over its repeats). RecordingError from
/// recording_features for a recording the settings cannot read.
nlohmann::ordered_json features_document(const std::vector<io::Recording>& recs,
                                         const FeatureSettings& settings);

}  // namespace furrow::diagnosis
