// The registry of candidate missing mechanisms: each a real, switchable part of the furrow
// scenario with one physical parameter, a plausible range, its value in the base model and
// the signature it is expected to leave. The diagnosis computes each one's actual signature
// by simulation (diagnosis/ranking.h); the text here is what the report prints beside it.
// docs/diagnosis.md#mechanisms lists them with their physics.
#pragma once

#include "scenarios/furrow_config.h"

#include <string>
#include <vector>

namespace furrow::diagnosis {

/// One scenario key a mechanism sets: value = offset + slope × θ. `material` keys go into the
/// scenario's materials_set list (a key of the material-set file), the others are `--set`
/// keys of the scenario.
struct MechanismKey {
  std::string key;
  bool material = false;
  double offset = 0.0;  ///< key's unit
  double slope = 1.0;   ///< key's unit per parameter unit
};

/// A scenario key a mechanism sets to a fixed value when it is on (θ ≠ base), e.g. the
/// frequency of a speed fluctuation; at θ = base it keeps the base scenario's value.
struct FixedKey {
  std::string key;
  /// the base scenario's value, as --set text; "" for a key the base does not read: "key="
  /// then, which the diagnosis' run table leaves unset (scenarios::enumerate_cases), so
  /// base runs keep their identity in a store of runs
  std::string base_value;
  std::string active_value;  ///< the mechanism's, as --set text
};

struct Mechanism {
  std::string id;         ///< e.g. "clay_steel_adhesion"
  std::string title;      ///< e.g. "clay–steel adhesion (JKR soil–tool)"
  std::string parameter;  ///< e.g. "surface energy clay–steel"
  std::string unit;       ///< the parameter's unit, e.g. "J/m²"
  double base = 0.0;      ///< θ in the base scenario (the model as given)
  double lo = 0.0;        ///< plausible range of θ
  double hi = 0.0;
  double probe = 0.0;    ///< θ of the signature run
  std::string expected;  ///< the signature it is expected to leave, in words
  std::vector<MechanismKey> keys;
  std::vector<FixedKey> fixed;
  /// What this base makes the mechanism do beyond its physics, in words ("" for nothing),
  /// e.g. clay–steel adhesion when the bin's walls share the opener's material: its key then
  /// glues the soil to the floor and end wall too. The progress, report and JSON print it.
  std::string caveat{};
};

/// The registry for a base furrow scenario: base values read from it, material keys
/// indexed into its material set (pairs of its particle and opener materials). Mechanisms
/// the base cannot express (no bonds: no bond strength) are left out. A base whose bin walls
/// are of the opener's material gets clay–steel adhesion with a caveat (a field has no
/// walls; models/materials/clay_study.yaml's bin_steel is the walls' own).
std::vector<Mechanism> standard_mechanisms(const scenarios::FurrowConfig& base);

/// The mechanism `id` in `mech`; std::invalid_argument "<what>: '<id>' is not in the registry
/// (<every id>)" when there is none.
Mechanism& find_mechanism(std::vector<Mechanism>& mech, const std::string& id,
                          const std::string& what);

/// Moves probes: each `id=value` sets that mechanism's probe θ (its parameter's unit), e.g.
/// to the magnitude a user suspects, since a signature measured at one θ is extrapolated
/// linearly to another. `considered`: the ids of --mechanisms (empty: all). Each id at most
/// once. std::invalid_argument, naming `--probe`, the entry, the value and what is allowed,
/// for text without '=', an id not in `mech` or not considered, a repeated id, a value that is
/// not a decimal number, outside [lo, hi], or within 0.1 % of the range of the base value.
void set_probes(std::vector<Mechanism>& mech, const std::vector<std::string>& probes,
                const std::vector<std::string>& considered = {});

/// The far probe θ of a second probe level (`--probe-levels 2`, parameter unit): halfway from
/// the probe to the end of the range on its side (hi for a probe above the base, lo below). A
/// rule for every mechanism, not a value per mechanism: the near probes sit low in the range,
/// where a threshold mechanism may not act yet (docs/diagnosis.md, the twelfth look).
double far_probe(const Mechanism& m);

/// Every setting of m at θ, base or not, so that runs differing only in θ set the same keys
/// ("key=" with nothing after it: left unset, FixedKey::base_value):
/// scenario keys as "key=value" in `scenario`, material-set keys as "key=value" in
/// `material` (to be appended to the scenario's materials_set list).
void mechanism_settings(const Mechanism& m, double theta, std::vector<std::string>& scenario,
                        std::vector<std::string>& material);

}  // namespace furrow::diagnosis
